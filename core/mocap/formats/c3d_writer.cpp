// The C3D writer (c3d.h): header, parameter groups POINT and ANALOG, and the
// point data.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/c3d_codec.h"
#include "core/mocap/trial_check.h"

namespace motion {
namespace {

using c3d::Codec;
using c3d::kBlockBytes;
using c3d::kChar;
using c3d::kFloat32;
using c3d::kInt16;
using c3d::kMagic;

constexpr uint16_t kLastFrameSaturated = 65535;
constexpr int kPointGroupId = 1;
constexpr int kAnalogGroupId = 2;
constexpr std::size_t kHeaderEventLabelKey = 298;  // word 150: 12345 = 4-character event labels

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

namespace {

// The point parameters of a trial, checked against what C3D can hold; the
// scale is set by point_scale().
PointParameters point_parameters(const Trial& trial, const C3dWriteOptions& options) {
  if (!options.subject.empty() && options.subject.find(':') != std::string::npos) {
    throw std::invalid_argument("C3D writer: subject '" + options.subject + "' contains a ':'");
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
  if (!std::isfinite(static_cast<float>(trial.frame_rate_hz))) {
    throw std::invalid_argument("C3D writer: frame rate " + std::to_string(trial.frame_rate_hz) +
                                " exceeds float range");
  }
  p.rate = static_cast<float>(trial.frame_rate_hz);
  return p;
}

// max |coordinate| / 32000 in the file's units (1 when that is not a normal
// float): the int16 step, and the magnitude of POINT:SCALE for floats.
float point_scale(const Trial& trial, double units_per_metre) {
  double max_abs = 0;
  for (int64_t f = 0; f < trial.frames; ++f) {
    for (int64_t m = 0; m < trial.markers(); ++m) {
      if (!trial.present(f, m)) continue;
      for (int a = 0; a < 3; ++a) max_abs = std::max(max_abs, std::fabs(trial.at(f, m, a) * units_per_metre));
    }
  }
  if (max_abs > 1e37) throw std::invalid_argument("C3D writer: a coordinate exceeds the float range of C3D");
  const auto scale = static_cast<float>(max_abs / 32000.0);
  return std::isnormal(scale) ? scale : 1.0f;
}

// Block 1: the parameter pointer, the magic, words 2-12 and the event label key.
std::string header_block(const Codec& codec, const PointParameters& p, int64_t first_frame, int data_start) {
  std::string out(kBlockBytes, '\0');
  out[0] = 2;
  out[1] = static_cast<char>(kMagic);
  std::string header;
  codec.put_u16(header, static_cast<uint16_t>(p.points));     // word 2
  codec.put_u16(header, 0);                                   // word 3: analog samples per frame
  codec.put_u16(header, static_cast<uint16_t>(first_frame));  // word 4
  const int64_t last = std::min<int64_t>(first_frame + p.frames - 1, kLastFrameSaturated);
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
  return out;
}

// The point data, padded to whole blocks: a gap is residual -1 with zero
// coordinates, a present point residual 0.
std::string point_data(const Codec& codec, const Trial& trial, double units_per_metre, float scale, bool floats) {
  std::string data;
  data.reserve(static_cast<std::size_t>(trial.frames * trial.markers()) * 4 * (floats ? 4 : 2));
  for (int64_t f = 0; f < trial.frames; ++f) {
    for (int64_t m = 0; m < trial.markers(); ++m) {
      const bool valid = trial.present(f, m);
      for (int a = 0; a < 3; ++a) {
        const double v = valid ? trial.at(f, m, a) * units_per_metre : 0.0;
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
  return data;
}

}  // namespace

std::string write_c3d(const Trial& trial, const C3dWriteOptions& options) {
  check_trial_for_writing(trial, "C3D");
  if (options.first_frame < 1 || options.first_frame > 65535) {
    throw std::invalid_argument("C3D writer: first_frame must be 1..65535, got " + std::to_string(options.first_frame));
  }
  if (options.processor != C3dProcessor::kIntel && options.processor != C3dProcessor::kDec &&
      options.processor != C3dProcessor::kMips) {
    throw std::invalid_argument("C3D writer: unknown processor type");
  }
  PointParameters p = point_parameters(trial, options);
  const double units_per_metre = options.millimetres ? 1000.0 : 1.0;
  const float scale = point_scale(trial, units_per_metre);
  const bool floats = options.storage == C3dStorage::kFloat;
  p.scale = floats ? -scale : scale;

  const Codec codec(options.processor);
  const std::size_t blocks = parameter_section(codec, options.processor, p, 0).size() / kBlockBytes;
  const int data_start = static_cast<int>(2 + blocks);
  return header_block(codec, p, options.first_frame, data_start) +
         parameter_section(codec, options.processor, p, data_start) +
         point_data(codec, trial, units_per_metre, scale, floats);
}

void write_c3d_file(const std::string& path, const Trial& trial, const C3dWriteOptions& options) {
  write_file_atomically(path, write_c3d(trial, options));
}

}  // namespace motion
