// The byte order and float format of the three C3D processor types (84
// Intel: little-endian IEEE; 85 DEC: little-endian integers, VAX F floats;
// 86 MIPS/SGI: big-endian IEEE), and the constants the C3D reader and writer
// share.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/mocap/formats/c3d.h"

namespace motion::c3d {

inline constexpr std::size_t kBlockBytes = 512;
inline constexpr unsigned char kMagic = 0x50;

enum ParameterType : int { kChar = -1, kByte = 1, kInt16 = 2, kFloat32 = 4 };

// The byte order and float format of a processor type.
class Codec {
 public:
  explicit Codec(C3dProcessor processor) : processor_(processor) {}

  uint16_t u16(const unsigned char* p) const {
    if (processor_ == C3dProcessor::kMips) return static_cast<uint16_t>((p[0] << 8) | p[1]);
    return static_cast<uint16_t>(p[0] | (p[1] << 8));
  }
  int16_t i16(const unsigned char* p) const { return static_cast<int16_t>(u16(p)); }

  float f32(const unsigned char* p) const {
    switch (processor_) {
      case C3dProcessor::kIntel:
        return std::bit_cast<float>(static_cast<uint32_t>(p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24)));
      case C3dProcessor::kMips:
        return std::bit_cast<float>(static_cast<uint32_t>((uint32_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3]));
      case C3dProcessor::kDec:
        break;
    }
    // VAX F: two little-endian 16-bit words, the one with sign and exponent
    // first; value (1 + f / 2^23) 2^(e - 129), e = 0 is zero (or, negative,
    // a reserved operand).
    const uint32_t bits = p[2] | (p[3] << 8) | (p[0] << 16) | (uint32_t{p[1]} << 24);
    const int exponent = static_cast<int>((bits >> 23) & 0xff);
    const bool negative = (bits >> 31) != 0;
    if (exponent == 0) return negative ? std::numeric_limits<float>::quiet_NaN() : 0.0f;
    const double fraction = 1.0 + static_cast<double>(bits & 0x7fffff) / 8388608.0;
    const double value = std::ldexp(fraction, exponent - 129);
    return static_cast<float>(negative ? -value : value);
  }

  void put_u16(std::string& out, uint16_t v) const {
    const auto hi = static_cast<char>(v >> 8);
    const auto lo = static_cast<char>(v & 0xff);
    if (processor_ == C3dProcessor::kMips) {
      out += hi;
      out += lo;
    } else {
      out += lo;
      out += hi;
    }
  }
  void put_i16(std::string& out, int16_t v) const { put_u16(out, static_cast<uint16_t>(v)); }

  void put_f32(std::string& out, float v) const {
    uint32_t bits = std::bit_cast<uint32_t>(v);
    if (processor_ == C3dProcessor::kDec) bits = to_vax(v);
    const unsigned char b[4] = {static_cast<unsigned char>(bits), static_cast<unsigned char>(bits >> 8),
                                static_cast<unsigned char>(bits >> 16), static_cast<unsigned char>(bits >> 24)};
    switch (processor_) {
      case C3dProcessor::kIntel:
        out.append(
            {static_cast<char>(b[0]), static_cast<char>(b[1]), static_cast<char>(b[2]), static_cast<char>(b[3])});
        return;
      case C3dProcessor::kMips:
        out.append(
            {static_cast<char>(b[3]), static_cast<char>(b[2]), static_cast<char>(b[1]), static_cast<char>(b[0])});
        return;
      case C3dProcessor::kDec:
        break;
    }
    out.append({static_cast<char>(b[2]), static_cast<char>(b[3]), static_cast<char>(b[0]), static_cast<char>(b[1])});
  }

 private:
  // A finite float as VAX F bits in IEEE field order (sign, 8-bit exponent
  // biased by 128 for a mantissa in [0.5, 1), 23 fraction bits); values below
  // the VAX range become 0, values above it throw.
  static uint32_t to_vax(float v) {
    if (v == 0.0f) return 0;
    int e = 0;
    const double m = std::frexp(static_cast<double>(std::fabs(v)), &e);  // |v| = m 2^e, m in [0.5, 1)
    const int exponent = e + 128;
    if (exponent < 1) return 0;
    if (exponent > 255)
      throw std::invalid_argument("C3D writer: value " + std::to_string(v) + " exceeds the DEC float range");
    const auto fraction = static_cast<uint32_t>(std::ldexp(m - 0.5, 24));
    return (v < 0 ? 0x80000000u : 0u) | (static_cast<uint32_t>(exponent) << 23) | (fraction & 0x7fffff);
  }

  C3dProcessor processor_;
};

}  // namespace motion::c3d
