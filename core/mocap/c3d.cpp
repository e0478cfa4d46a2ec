#include "core/mocap/c3d.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/mocap/mocap_file.h"
#include "core/mocap/reader_limits.h"
#include "core/mocap/subject_prefix.h"
#include "core/mocap/trial_check.h"

namespace motion {
namespace {

constexpr std::size_t kBlockBytes = 512;
constexpr unsigned char kMagic = 0x50;
constexpr uint16_t kLastFrameSaturated = 65535;
constexpr int kPointGroupId = 1;
constexpr int kAnalogGroupId = 2;

// Header fields: byte offsets of 16-bit word n (1-based) are 2 (n - 1).
constexpr std::size_t kHeaderPointCount = 2;       // word 2
constexpr std::size_t kHeaderAnalogWords = 4;      // word 3: analog samples per frame, all channels
constexpr std::size_t kHeaderFirstFrame = 6;       // word 4
constexpr std::size_t kHeaderLastFrame = 8;        // word 5
constexpr std::size_t kHeaderScale = 12;           // words 7-8 (float)
constexpr std::size_t kHeaderDataStart = 16;       // word 9
constexpr std::size_t kHeaderRate = 20;            // words 11-12 (float)
constexpr std::size_t kHeaderEventLabelKey = 298;  // word 150: 12345 = 4-character event labels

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

// A float read from a file as the shortest decimal that gives it back
// (119.88f -> 119.88, not 119.87999725...).
double decimal_value(float f) {
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, f);
  double value = f;
  std::from_chars(buffer, written.ptr, value);
  return value;
}

struct Parameter {
  int group_id = 0;
  std::string name;  // upper case
  int type = 0;      // ParameterType
  std::vector<int> dimensions;
  std::size_t offset = 0;       // of the item (its name-length byte)
  std::size_t data_offset = 0;  // of the data
  std::size_t data_bytes = 0;

  int64_t elements() const {
    int64_t n = 1;
    for (const int d : dimensions) n *= d;
    return n;
  }
};

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return out;
}

std::string trimmed(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\0' || c == '\t'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return std::string(s);
}

class C3dParser {
 public:
  C3dParser(std::string_view bytes, const std::string& source)
      : bytes_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()), source_(source) {}

  Trial parse() {
    read_header();
    read_parameters();
    Trial trial;
    trial.frame_rate_hz = point_rate();
    trial.marker_names = point_labels();
    trial.frames = frame_count();
    read_data(trial);
    return trial;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw MocapFormatError(source_, -1, static_cast<int64_t>(offset), what);
  }

  // Bytes [offset, offset + count) must be in the file; the error is at the
  // first byte missing (the end of the file).
  void need(std::size_t offset, std::size_t count, const std::string& what) const {
    if (offset > size_ || count > size_ - offset) {
      fail(size_, "truncated file: " + what + " needs bytes " + std::to_string(offset) + " to " +
                      std::to_string(offset + count) + ", the file has " + std::to_string(size_));
    }
  }

  void read_header() {
    if (static_cast<int64_t>(size_) > kMaxMocapFileBytes) {
      fail(0, "the input has " + std::to_string(size_) + " bytes, more than the " + std::to_string(kMaxMocapFileBytes) +
                  " a trial file may have");
    }
    need(0, kBlockBytes, "the 512-byte header");
    if (bytes_[1] != kMagic) {
      fail(1, "not a C3D file: byte 1 is " + std::to_string(bytes_[1]) + ", a C3D file has 80 (0x50) there");
    }
    const std::size_t parameter_block = bytes_[0];
    if (parameter_block < 2) {
      fail(0, "the parameter section pointer is block " + std::to_string(parameter_block) +
                  " (the header is block 1, so it must be >= 2)");
    }
    parameters_offset_ = (parameter_block - 1) * kBlockBytes;
    need(parameters_offset_, 4, "the parameter section header (block " + std::to_string(parameter_block) + ")");
    const unsigned char processor = bytes_[parameters_offset_ + 3];
    if (processor < 84 || processor > 86) {
      fail(parameters_offset_ + 3,
           "unknown processor type " + std::to_string(processor) + " (84 Intel, 85 DEC and 86 MIPS are defined)");
    }
    codec_.emplace(static_cast<C3dProcessor>(processor));
    const std::size_t blocks = bytes_[parameters_offset_ + 2];
    if (blocks == 0) fail(parameters_offset_ + 2, "the parameter section has 0 blocks");
    parameters_end_ = parameters_offset_ + blocks * kBlockBytes;
    need(parameters_offset_, blocks * kBlockBytes,
         "the parameter section (" + std::to_string(blocks) + " blocks from block " + std::to_string(parameter_block) +
             ")");
  }

  uint16_t header_u16(std::size_t offset) const { return codec_->u16(bytes_ + offset); }
  float header_f32(std::size_t offset) const { return codec_->f32(bytes_ + offset); }

  void read_parameters() {
    std::size_t pos = parameters_offset_ + 4;
    while (pos + 2 <= parameters_end_) {
      const int name_length = std::abs(static_cast<int>(static_cast<signed char>(bytes_[pos])));
      const int id = static_cast<signed char>(bytes_[pos + 1]);
      if (name_length == 0 || id == 0) break;  // end of the parameters
      const std::size_t name_at = pos + 2;
      const std::size_t offset_at = name_at + static_cast<std::size_t>(name_length);
      if (offset_at + 2 > parameters_end_)
        fail(pos, "the item at byte " + std::to_string(pos) + " runs past the end of the parameter section");
      const std::string name = upper(
          std::string_view(reinterpret_cast<const char*>(bytes_ + name_at), static_cast<std::size_t>(name_length)));
      const uint16_t to_next = codec_->u16(bytes_ + offset_at);
      std::size_t item_end = parameters_end_;
      if (to_next != 0) {
        const std::size_t next = offset_at + to_next;
        if (to_next < 2 || next > parameters_end_) {
          fail(offset_at, "the offset " + std::to_string(to_next) + " to the next item after '" + name +
                              "' points outside the parameter section (bytes " + std::to_string(parameters_offset_) +
                              " to " + std::to_string(parameters_end_) + ")");
        }
        item_end = next;
      }
      const std::size_t body = offset_at + 2;
      if (id < 0) {
        if (body + 1 > item_end) fail(body, "truncated group '" + name + "'");
        const auto [it, inserted] = group_names_.emplace(-id, name);
        if (!inserted)
          fail(pos, "group id " + std::to_string(-id) + " is defined twice ('" + it->second + "', '" + name + "')");
      } else {
        read_parameter(pos, id, name, body, item_end);
      }
      if (to_next == 0) break;
      pos = item_end;
    }
    for (const auto& [id, name] : group_names_) group_ids_[name] = id;
  }

  void read_parameter(std::size_t pos, int id, const std::string& name, std::size_t body, std::size_t item_end) {
    Parameter p;
    p.group_id = id;
    p.name = name;
    p.offset = pos;
    if (body + 2 > item_end) fail(body, "truncated parameter '" + name + "'");
    p.type = static_cast<signed char>(bytes_[body]);
    if (p.type != kChar && p.type != kByte && p.type != kInt16 && p.type != kFloat32) {
      fail(body, "parameter '" + name + "' has data type " + std::to_string(p.type) + " (expected -1, 1, 2 or 4)");
    }
    const int rank = bytes_[body + 1];
    if (rank > 7) fail(body + 1, "parameter '" + name + "' has " + std::to_string(rank) + " dimensions (at most 7)");
    if (body + 2 + static_cast<std::size_t>(rank) > item_end) fail(body + 1, "truncated parameter '" + name + "'");
    for (int d = 0; d < rank; ++d) p.dimensions.push_back(bytes_[body + 2 + static_cast<std::size_t>(d)]);
    p.data_offset = body + 2 + static_cast<std::size_t>(rank);
    p.data_bytes = static_cast<std::size_t>(p.elements()) * static_cast<std::size_t>(std::abs(p.type));
    if (p.data_offset + p.data_bytes > item_end) {
      fail(p.data_offset, "the data of parameter '" + name + "' (" + std::to_string(p.data_bytes) +
                              " bytes) runs past the end of its item or the parameter section");
    }
    const auto key = std::make_pair(id, name);
    if (parameters_.count(key) != 0)
      fail(pos, "parameter '" + name + "' is defined twice in group " + std::to_string(id));
    parameters_.emplace(key, std::move(p));
  }

  const Parameter* find(const std::string& group, const std::string& name) const {
    const auto g = group_ids_.find(group);
    if (g == group_ids_.end()) return nullptr;
    const auto p = parameters_.find(std::make_pair(g->second, name));
    return p == parameters_.end() ? nullptr : &p->second;
  }

  std::string qualified(const Parameter& p) const {
    const auto g = group_names_.find(p.group_id);
    return (g == group_names_.end() ? std::to_string(p.group_id) : g->second) + ":" + p.name;
  }

  void need_scalar(const Parameter& p) const {
    if (p.elements() < 1) fail(p.data_offset, qualified(p) + " has no value");
    if (p.type == kChar) fail(p.offset, qualified(p) + " is text, expected a number");
  }

  // A count: unsigned byte or 16-bit word, or an integral float.
  uint64_t count_value(const Parameter& p) const {
    need_scalar(p);
    const unsigned char* data = bytes_ + p.data_offset;
    if (p.type == kByte) return data[0];
    if (p.type == kInt16) return codec_->u16(data);
    const float f = codec_->f32(data);
    if (!(f >= 0) || f != std::floor(f) || f > 1e15f) {
      fail(p.data_offset, qualified(p) + " is " + std::to_string(f) + ", expected a whole number >= 0");
    }
    return static_cast<uint64_t>(f);
  }

  double real_value(const Parameter& p) const {
    need_scalar(p);
    const unsigned char* data = bytes_ + p.data_offset;
    if (p.type == kByte) return static_cast<signed char>(data[0]);
    if (p.type == kInt16) return codec_->i16(data);
    return codec_->f32(data);
  }

  // Character data [length, count...] as count strings (one for rank <= 1).
  std::vector<std::string> strings(const Parameter& p) const {
    if (p.type != kChar) fail(p.data_offset, qualified(p) + " is not text");
    std::vector<std::string> out;
    const std::size_t length = p.dimensions.empty() ? 1 : static_cast<std::size_t>(p.dimensions[0]);
    const std::size_t count = length == 0 ? 0 : p.data_bytes / length;
    for (std::size_t i = 0; i < count; ++i) {
      out.emplace_back(reinterpret_cast<const char*>(bytes_ + p.data_offset + i * length), length);
    }
    return out;
  }

  int64_t point_count() {
    if (point_count_ >= 0) return point_count_;
    const uint16_t header = header_u16(kHeaderPointCount);
    uint64_t used = header;
    if (const Parameter* p = find("POINT", "USED")) {
      used = count_value(*p);
      if (used != header) {
        fail(p->data_offset, "POINT:USED is " + std::to_string(used) + " but the header (byte 2) says " +
                                 std::to_string(header) + " points");
      }
    }
    if (used == 0) fail(kHeaderPointCount, "the file has no 3-D points (POINT:USED is 0)");
    if (static_cast<int64_t>(used) > kMaxMocapMarkers) {
      fail(kHeaderPointCount,
           std::to_string(used) + " points, more than the " + std::to_string(kMaxMocapMarkers) + " a trial may have");
    }
    point_count_ = static_cast<int64_t>(used);
    return point_count_;
  }

  double point_rate() const {
    double rate = decimal_value(header_f32(kHeaderRate));
    std::size_t at = kHeaderRate;
    if (const Parameter* p = find("POINT", "RATE")) {
      rate = p->type == kFloat32 && p->elements() >= 1 ? decimal_value(codec_->f32(bytes_ + p->data_offset))
                                                       : real_value(*p);
      at = p->data_offset;
    }
    if (!std::isfinite(rate) || rate <= 0)
      fail(at, "the frame rate is " + std::to_string(rate) + " Hz, it must be > 0");
    return rate;
  }

  double point_scale() const {
    const double header = header_f32(kHeaderScale);
    double scale = header;
    std::size_t at = kHeaderScale;
    if (const Parameter* p = find("POINT", "SCALE")) {
      scale = real_value(*p);
      at = p->data_offset;
      if (std::isfinite(header) && header != 0 && (header < 0) != (scale < 0)) {
        fail(at, "POINT:SCALE " + std::to_string(scale) + " and the header's scale " + std::to_string(header) +
                     " disagree on the storage (negative = float, positive = integer)");
      }
    }
    if (!std::isfinite(scale) || scale == 0) {
      fail(at, "the point scale is " + std::to_string(scale) + ", it must be a non-zero number");
    }
    return scale;
  }

  double metres_per_unit() const {
    const Parameter* p = find("POINT", "UNITS");
    if (p == nullptr) return 1e-3;  // the C3D convention
    const std::vector<std::string> values = strings(*p);
    const std::string unit = values.empty() ? std::string() : trimmed(values[0]);
    if (unit == "mm" || unit.empty()) return 1e-3;  // blank: as if absent
    if (unit == "cm") return 1e-2;
    if (unit == "m") return 1.0;
    fail(p->data_offset, "unknown POINT:UNITS '" + unit + "' (expected mm, cm or m)");
  }

  std::vector<std::string> point_labels() {
    const int64_t points = point_count();
    std::vector<std::string> labels;
    std::vector<std::size_t> offsets;
    const Parameter* first = find("POINT", "LABELS");
    if (first == nullptr) fail(parameters_offset_, "the file has no POINT:LABELS parameter");
    for (int k = 1;; ++k) {
      const Parameter* p = k == 1 ? first : find("POINT", "LABELS" + std::to_string(k));
      if (p == nullptr) break;
      const std::vector<std::string> chunk = strings(*p);
      const std::size_t length = p->dimensions.empty() ? 1 : static_cast<std::size_t>(p->dimensions[0]);
      for (std::size_t i = 0; i < chunk.size(); ++i) {
        labels.push_back(chunk[i]);
        offsets.push_back(p->data_offset + i * length);
      }
      if (static_cast<int64_t>(labels.size()) >= points) break;
    }
    if (static_cast<int64_t>(labels.size()) < points) {
      fail(first->data_offset, "POINT:LABELS has " + std::to_string(labels.size()) + " labels for " +
                                   std::to_string(points) + " points (POINT:USED)");
    }
    std::vector<std::string> names;
    std::map<std::string, int64_t> index_of;
    for (int64_t i = 0; i < points; ++i) {
      const std::string full = trimmed(labels[static_cast<std::size_t>(i)]);
      const std::string name = trimmed(strip_subject_prefix(full));
      const std::size_t at = offsets[static_cast<std::size_t>(i)];
      if (name.empty()) fail(at, "the label of point " + std::to_string(i + 1) + " is empty");
      const auto [it, inserted] = index_of.emplace(name, i);
      if (!inserted) {
        fail(at, "label '" + name + "' is used by points " + std::to_string(it->second + 1) + " and " +
                     std::to_string(i + 1));
      }
      names.push_back(name);
    }
    return names;
  }

  int64_t frame_count() const {
    const uint16_t first = header_u16(kHeaderFirstFrame);
    const uint16_t last = header_u16(kHeaderLastFrame);
    const int64_t header_frames = last >= first ? int64_t{last} - first + 1 : 0;
    int64_t frames = header_frames;
    std::size_t at = kHeaderLastFrame;
    const Parameter* p = find("POINT", "LONG_FRAMES");
    if (p == nullptr) p = find("POINT", "FRAMES");
    if (p != nullptr) {
      const uint64_t value = count_value(*p);
      at = p->data_offset;
      const bool saturated = last == kLastFrameSaturated;
      if (value > static_cast<uint64_t>(kMaxMocapFrames)) {
        fail(at, qualified(*p) + " is " + std::to_string(value) + " frames, more than the " +
                     std::to_string(kMaxMocapFrames) + " a trial may have");
      }
      if (static_cast<int64_t>(value) != header_frames && !(saturated && static_cast<int64_t>(value) > header_frames)) {
        fail(at, qualified(*p) + " is " + std::to_string(value) + " frames but the header's frames " +
                     std::to_string(first) + " to " + std::to_string(last) + " are " + std::to_string(header_frames));
      }
      frames = static_cast<int64_t>(value);
    }
    if (frames == 0) fail(at, "the file has no frames");
    return frames;
  }

  void read_data(Trial& trial) {
    const int64_t points = point_count();
    if (trial.frames * points * 3 > kMaxMocapCoordinates) {
      fail(kHeaderPointCount, std::to_string(trial.frames) + " frames x " + std::to_string(points) +
                                  " points is more than " + std::to_string(kMaxMocapCoordinates) + " coordinates");
    }
    const double scale = point_scale();
    const bool floats = scale < 0;
    const double unit = metres_per_unit();

    const uint16_t header_start = header_u16(kHeaderDataStart);
    std::size_t data_block = header_start;
    std::size_t at = kHeaderDataStart;
    if (const Parameter* p = find("POINT", "DATA_START")) {
      data_block = count_value(*p);
      at = p->data_offset;
      if (data_block != header_start) {
        fail(at, "POINT:DATA_START is block " + std::to_string(data_block) + " but the header (byte 16) says block " +
                     std::to_string(header_start));
      }
    }
    const std::size_t data_offset = data_block == 0 ? 0 : (data_block - 1) * kBlockBytes;
    if (data_offset < parameters_end_) {
      fail(at, "the data section (block " + std::to_string(data_block) +
                   ") does not start after the parameter section (" + "blocks " +
                   std::to_string(parameters_offset_ / kBlockBytes + 1) + " to " +
                   std::to_string(parameters_end_ / kBlockBytes) + ")");
    }
    if (data_offset > size_) {
      fail(at, "the data section starts at block " + std::to_string(data_block) + " (byte " +
                   std::to_string(data_offset) + "), beyond the end of the file (" + std::to_string(size_) + " bytes)");
    }

    const std::size_t word = floats ? 4 : 2;
    const std::size_t analog_words = header_u16(kHeaderAnalogWords);
    const std::size_t frame_bytes = (4 * static_cast<std::size_t>(points) + analog_words) * word;
    const auto frames = static_cast<std::size_t>(trial.frames);
    if ((size_ - data_offset) / frame_bytes < frames) {
      const std::size_t complete = (size_ - data_offset) / frame_bytes;
      fail(size_, "truncated data: " + std::to_string(frames) + " frames of " + std::to_string(frame_bytes) +
                      " bytes from byte " + std::to_string(data_offset) + " need " +
                      std::to_string(data_offset + frames * frame_bytes) + " bytes, the file has " +
                      std::to_string(size_) + " (frame " + std::to_string(complete + 1) + " is incomplete)");
    }

    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double factor = floats ? unit : scale * unit;
    trial.positions.assign(frames * static_cast<std::size_t>(points) * 3, nan);
    for (std::size_t f = 0; f < frames; ++f) {
      const unsigned char* frame = bytes_ + data_offset + f * frame_bytes;
      for (std::size_t m = 0; m < static_cast<std::size_t>(points); ++m) {
        const unsigned char* point = frame + m * 4 * word;
        double xyz[3];
        bool valid = true;
        if (floats) {
          const float residual = codec_->f32(point + 12);
          valid = residual >= 0;  // false for NaN too
          for (int a = 0; a < 3; ++a) {
            xyz[a] = codec_->f32(point + 4 * a);
            valid = valid && std::isfinite(xyz[a]);
          }
        } else {
          valid = codec_->i16(point + 6) >= 0;
          for (int a = 0; a < 3; ++a) xyz[a] = codec_->i16(point + 2 * a);
        }
        if (!valid) continue;
        double* out = trial.positions.data() + (f * static_cast<std::size_t>(points) + m) * 3;
        for (int a = 0; a < 3; ++a) out[a] = xyz[a] * factor;
      }
    }
  }

  const unsigned char* bytes_;
  std::size_t size_;
  const std::string& source_;
  std::optional<Codec> codec_;
  std::size_t parameters_offset_ = 0;
  std::size_t parameters_end_ = 0;
  std::map<int, std::string> group_names_;  // id -> name
  std::map<std::string, int> group_ids_;    // name -> id
  std::map<std::pair<int, std::string>, Parameter> parameters_;
  int64_t point_count_ = -1;
};

// ---------------------------------------------------------------------------
// Writing.

// Groups and parameters, each item followed by its offset to the next.
class ParameterSectionWriter {
 public:
  explicit ParameterSectionWriter(const Codec& codec) : codec_(codec) {}

  void group(int id, std::string_view name, std::string_view description) {
    std::string body;
    body += static_cast<char>(description.size());
    body += description;
    item(-id, name, body);
  }
  void int16(int group, std::string_view name, int16_t value) {
    std::string body = header(kInt16, {});
    codec_.put_i16(body, value);
    item(group, name, body);
  }
  void float32(int group, std::string_view name, float value) {
    std::string body = header(kFloat32, {});
    codec_.put_f32(body, value);
    item(group, name, body);
  }
  void text(int group, std::string_view name, std::string_view value) {
    std::string body = header(kChar, {static_cast<int>(value.size())});
    body += value;
    item(group, name, body);
  }
  // char [width, count], each string padded with spaces.
  void strings(int group, std::string_view name, const std::vector<std::string>& values, std::size_t width) {
    std::string body = header(kChar, {static_cast<int>(width), static_cast<int>(values.size())});
    for (const std::string& v : values) body += v + std::string(width - v.size(), ' ');
    item(group, name, body);
  }

  // The section: its 4-byte header, the items, then zeros (at least two, an
  // end marker) up to a whole number of blocks. Throws if over 255 blocks.
  std::string section(C3dProcessor processor) const {
    std::string out;
    out += '\x01';
    out += static_cast<char>(kMagic);
    out += '\0';  // block count, below
    out += static_cast<char>(static_cast<int>(processor));
    out += items_;
    out += std::string(2, '\0');
    out.resize((out.size() + kBlockBytes - 1) / kBlockBytes * kBlockBytes, '\0');
    const std::size_t blocks = out.size() / kBlockBytes;
    if (blocks > 255) {
      throw std::invalid_argument("C3D writer: the parameters need " + std::to_string(blocks) +
                                  " blocks, a C3D parameter section holds at most 255 (too many or too long labels)");
    }
    out[2] = static_cast<char>(blocks);
    return out;
  }

 private:
  static std::string header(int type, const std::vector<int>& dimensions) {
    std::string body;
    body += static_cast<char>(static_cast<signed char>(type));
    body += static_cast<char>(dimensions.size());
    for (const int d : dimensions) body += static_cast<char>(static_cast<unsigned char>(d));
    return body;
  }

  void item(int id, std::string_view name, std::string_view body) {
    items_ += static_cast<char>(name.size());
    items_ += static_cast<char>(static_cast<signed char>(id));
    items_ += name;
    const std::size_t to_next = 2 + body.size() + (id > 0 ? 1 : 0);  // a parameter ends with its description length
    if (to_next > 32767) throw std::invalid_argument("C3D writer: parameter '" + std::string(name) + "' is too large");
    codec_.put_u16(items_, static_cast<uint16_t>(to_next));
    items_ += body;
    if (id > 0) items_ += '\0';  // empty description
  }

  const Codec& codec_;
  std::string items_;
};

struct PointParameters {
  int64_t points = 0;
  int64_t frames = 0;
  float scale = -1;
  float rate = 0;
  std::string units;
  std::vector<std::string> labels;
};

std::string parameter_section(const Codec& codec, C3dProcessor processor, const PointParameters& p, int data_start) {
  ParameterSectionWriter w(codec);
  w.group(kPointGroupId, "POINT", "3-D point parameters");
  w.int16(kPointGroupId, "USED", static_cast<int16_t>(p.points));
  w.float32(kPointGroupId, "SCALE", p.scale);
  w.float32(kPointGroupId, "RATE", p.rate);
  w.int16(kPointGroupId, "DATA_START", static_cast<int16_t>(data_start));
  if (p.frames <= 65535) {
    w.int16(kPointGroupId, "FRAMES", static_cast<int16_t>(static_cast<uint16_t>(p.frames)));
  } else {
    w.float32(kPointGroupId, "FRAMES", static_cast<float>(p.frames));  // exact: frames <= kMaxMocapFrames < 2^24
  }
  w.text(kPointGroupId, "UNITS", p.units);
  std::size_t width = 1;
  for (const std::string& label : p.labels) width = std::max(width, label.size());
  const std::size_t per_parameter = std::min<std::size_t>(255, 32000 / width);
  for (std::size_t start = 0, k = 1; start < p.labels.size(); start += per_parameter, ++k) {
    const std::size_t end = std::min(p.labels.size(), start + per_parameter);
    const std::vector<std::string> chunk(p.labels.begin() + static_cast<std::ptrdiff_t>(start),
                                         p.labels.begin() + static_cast<std::ptrdiff_t>(end));
    w.strings(kPointGroupId, k == 1 ? std::string("LABELS") : "LABELS" + std::to_string(k), chunk, width);
  }
  w.group(kAnalogGroupId, "ANALOG", "analog data parameters");
  w.int16(kAnalogGroupId, "USED", 0);
  w.float32(kAnalogGroupId, "RATE", 0.0f);
  return w.section(processor);
}

}  // namespace

Trial read_c3d(std::string_view bytes, const std::string& source) { return C3dParser(bytes, source).parse(); }

Trial read_c3d_file(const std::string& path) {
  const std::string bytes = read_mocap_file_bytes(path);
  Trial trial = read_c3d(bytes, path);
  trial.id = trial_id_from_path(path);
  return trial;
}

std::string write_c3d(const Trial& trial, const C3dWriteOptions& options) {
  check_trial_for_writing(trial, "C3D");
  if (options.first_frame < 1 || options.first_frame > 65535) {
    throw std::invalid_argument("C3D writer: first_frame must be 1..65535, got " + std::to_string(options.first_frame));
  }
  if (options.processor != C3dProcessor::kIntel && options.processor != C3dProcessor::kDec &&
      options.processor != C3dProcessor::kMips) {
    throw std::invalid_argument("C3D writer: unknown processor type");
  }
  PointParameters p;
  p.points = trial.markers();
  p.frames = trial.frames;
  p.units = options.millimetres ? "mm" : "m";
  for (const std::string& name : trial.marker_names) {
    const std::string label = options.subject.empty() ? name : options.subject + ":" + name;
    for (const char c : label) {
      if (c < 0x20 || c > 0x7e) throw std::invalid_argument("C3D writer: label '" + label + "' is not printable ASCII");
    }
    if (label.size() > 255) throw std::invalid_argument("C3D writer: label '" + label + "' is longer than 255 bytes");
    p.labels.push_back(label);
  }
  if (!options.subject.empty() && options.subject.find(':') != std::string::npos) {
    throw std::invalid_argument("C3D writer: subject '" + options.subject + "' contains a ':'");
  }
  if (!std::isfinite(static_cast<float>(trial.frame_rate_hz))) {
    throw std::invalid_argument("C3D writer: frame rate " + std::to_string(trial.frame_rate_hz) +
                                " exceeds float range");
  }
  p.rate = static_cast<float>(trial.frame_rate_hz);

  const double units_per_metre = options.millimetres ? 1000.0 : 1.0;
  const auto markers = static_cast<std::size_t>(trial.markers());
  const auto frames = static_cast<std::size_t>(trial.frames);
  const auto present = [&](std::size_t f, std::size_t m) {
    return trial.present(static_cast<int64_t>(f), static_cast<int64_t>(m));
  };
  double max_abs = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < markers; ++m) {
      if (!present(f, m)) continue;
      for (int a = 0; a < 3; ++a)
        max_abs = std::max(
            max_abs, std::fabs(trial.positions[(f * markers + m) * 3 + static_cast<std::size_t>(a)] * units_per_metre));
    }
  }
  if (max_abs > 1e37) throw std::invalid_argument("C3D writer: a coordinate exceeds the float range of C3D");
  float scale = static_cast<float>(max_abs / 32000.0);
  if (!std::isnormal(scale)) scale = 1.0f;
  const bool floats = options.storage == C3dStorage::kFloat;
  p.scale = floats ? -scale : scale;

  const Codec codec(options.processor);
  const std::size_t blocks = parameter_section(codec, options.processor, p, 0).size() / kBlockBytes;
  const int data_start = static_cast<int>(2 + blocks);
  const std::string parameters = parameter_section(codec, options.processor, p, data_start);

  std::string out(kBlockBytes, '\0');
  out[0] = 2;
  out[1] = static_cast<char>(kMagic);
  std::string header;
  codec.put_u16(header, static_cast<uint16_t>(p.points));             // word 2
  codec.put_u16(header, 0);                                           // word 3: analog samples per frame
  codec.put_u16(header, static_cast<uint16_t>(options.first_frame));  // word 4
  const int64_t last = std::min<int64_t>(options.first_frame + trial.frames - 1, kLastFrameSaturated);
  codec.put_u16(header, static_cast<uint16_t>(last));        // word 5
  codec.put_u16(header, 0);                                  // word 6: max interpolation gap
  codec.put_f32(header, p.scale);                            // words 7-8
  codec.put_u16(header, static_cast<uint16_t>(data_start));  // word 9
  codec.put_u16(header, 0);                                  // word 10: analog samples per channel
  codec.put_f32(header, p.rate);                             // words 11-12
  out.replace(2, header.size(), header);
  std::string key;
  codec.put_u16(key, 12345);
  out.replace(kHeaderEventLabelKey, key.size(), key);
  out += parameters;

  std::string data;
  data.reserve(frames * markers * 4 * (floats ? 4 : 2));
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < markers; ++m) {
      const double* xyz = trial.positions.data() + (f * markers + m) * 3;
      const bool valid = present(f, m);
      for (int a = 0; a < 3; ++a) {
        const double v = valid ? xyz[a] * units_per_metre : 0.0;
        if (floats) {
          codec.put_f32(data, static_cast<float>(v));
        } else {
          const double q = std::clamp(std::round(v / scale), -32767.0, 32767.0);
          codec.put_i16(data, static_cast<int16_t>(q));
        }
      }
      if (floats) {
        codec.put_f32(data, valid ? 0.0f : -1.0f);
      } else {
        codec.put_i16(data, static_cast<int16_t>(valid ? 0 : -1));
      }
    }
  }
  data.resize((data.size() + kBlockBytes - 1) / kBlockBytes * kBlockBytes, '\0');
  out += data;
  return out;
}

void write_c3d_file(const std::string& path, const Trial& trial, const C3dWriteOptions& options) {
  write_file_atomically(path, write_c3d(trial, options));
}

}  // namespace motion
