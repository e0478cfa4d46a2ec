// The C3D reader (c3d.h): the header, the point parameters (through
// c3d_parameters.h and c3d_labels.h) and the point data.
#include "core/mocap/formats/c3d.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <vector>

#include "core/mocap/formats/c3d_codec.h"
#include "core/mocap/formats/c3d_labels.h"
#include "core/mocap/formats/c3d_parameters.h"
#include "core/mocap/mocap_file.h"
#include "core/mocap/reader_limits.h"

namespace motion {
namespace {

using c3d::kBlockBytes;
using c3d::kFloat32;
using c3d::kMagic;
using c3d::Parameter;

constexpr uint16_t kLastFrameSaturated = 65535;

// Header fields: byte offsets of 16-bit word n (1-based) are 2 (n - 1).
constexpr std::size_t kHeaderPointCount = 2;         // word 2
constexpr std::size_t kHeaderAnalogWords = 4;        // word 3: analog samples per frame, all channels
constexpr std::size_t kHeaderFirstFrame = 6;         // word 4
constexpr std::size_t kHeaderLastFrame = 8;          // word 5
constexpr std::size_t kHeaderScale = 12;             // words 7-8 (float)
constexpr std::size_t kHeaderDataStart = 16;         // word 9
constexpr std::size_t kHeaderAnalogPerChannel = 18;  // word 10: analog samples per channel and frame
constexpr std::size_t kHeaderRate = 20;              // words 11-12 (float)

class C3dParser {
 public:
  C3dParser(std::string_view bytes, const std::string& source)
      : bytes_(reinterpret_cast<const unsigned char*>(bytes.data())), size_(bytes.size()), source_(source) {}

  C3dRead parse() {
    read_header();
    read_parameters();
    C3dRead out;
    point_count();
    out.trial.frame_rate_hz = point_rate();
    out.trial.marker_names = point_labels();
    out.trial.frames = frame_count();
    read_data(out.trial);
    out.first_frame = header_u16(kHeaderFirstFrame);
    out.units = point_units();
    out.warnings = std::move(warnings_);
    return out;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw MocapFormatError(source_, -1, static_cast<int64_t>(offset), what);
  }
  void warn(std::size_t offset, const std::string& what) {
    warnings_.push_back("byte " + std::to_string(offset) + ": " + what);
  }

  // Bytes [offset, offset + count) must be in the file; the error is at the
  // first byte missing (the end of the file).
  void need(std::size_t offset, std::size_t count, const std::string& what) const {
    if (offset > size_ || count > size_ - offset) {
      fail(size_, "truncated file: " + what + " needs bytes " + std::to_string(offset) + " to " +
                      std::to_string(offset + count) + ", the file has " + std::to_string(size_));
    }
  }

  uint16_t header_u16(std::size_t offset) const { return codec_->u16(bytes_ + offset); }
  float header_f32(std::size_t offset) const { return codec_->f32(bytes_ + offset); }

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
    if (blocks == 0) {
      parameters_end_ = empty_section_end();
      warn(parameters_offset_ + 2,
           "the parameter section header gives 0 blocks; parameters are looked for up to byte " +
               std::to_string(parameters_end_));
      return;
    }
    parameters_end_ = parameters_offset_ + blocks * kBlockBytes;
    const std::size_t data_block = header_u16(kHeaderDataStart);
    const std::size_t data_at = data_block < 2 ? 0 : (data_block - 1) * kBlockBytes;
    if (data_at > parameters_offset_ && data_at < parameters_end_) {
      // As BTK and ezc3d read it: the header's data start is trusted and the parameters end before it.
      warn(parameters_offset_ + 2, "the parameter section header gives " + std::to_string(blocks) +
                                       " blocks, which run into the data section at block " +
                                       std::to_string(data_block) + " (header byte 16); the parameters end there");
      parameters_end_ = data_at;
    }
    need(parameters_offset_, parameters_end_ - parameters_offset_,
         "the parameter section (" + std::to_string((parameters_end_ - parameters_offset_) / kBlockBytes) +
             " blocks from block " + std::to_string(parameter_block) + ")");
  }

  // Where a section that gives 0 blocks ends: at the data the header points
  // to when that follows the section's first block, else after one block.
  std::size_t empty_section_end() const {
    const std::size_t data_block = header_u16(kHeaderDataStart);
    const std::size_t one_block = std::min(size_, parameters_offset_ + kBlockBytes);
    if (data_block < 2) return one_block;
    const std::size_t data_offset = (data_block - 1) * kBlockBytes;
    return data_offset > parameters_offset_ && data_offset <= size_ ? data_offset : one_block;
  }

  void read_parameters() {
    parameters_.emplace(bytes_, size_, source_, *codec_);
    parameters_->read(parameters_offset_, parameters_end_, warnings_);
    if (parameters_->empty()) {
      warn(parameters_offset_,
           "the parameter section holds no parameters; the header alone gives the points, frames, "
           "rate and scale (units mm, points named by their index)");
    }
  }

  const Parameter* find(const std::string& group, const std::string& name) const {
    return parameters_->find(group, name);
  }

  // Analog channels: ANALOG:USED, else the header's samples per frame over
  // its samples per channel.
  uint64_t analog_channels() const {
    if (const Parameter* p = find("ANALOG", "USED")) return parameters_->count_value(*p);
    const uint16_t per_channel = header_u16(kHeaderAnalogPerChannel);
    return header_u16(kHeaderAnalogWords) / std::max<uint16_t>(per_channel, 1);
  }

  int64_t point_count() {
    if (point_count_ >= 0) return point_count_;
    const uint16_t header = header_u16(kHeaderPointCount);
    uint64_t used = header;
    if (const Parameter* p = find("POINT", "USED")) {
      used = parameters_->count_value(*p);
      if (used != header) {
        fail(p->data_offset, "POINT:USED is " + std::to_string(used) + " but the header (byte 2) says " +
                                 std::to_string(header) + " points");
      }
    }
    if (used == 0) {
      const uint64_t analog = analog_channels();
      fail(kHeaderPointCount, analog > 0 ? "the file has no 3-D points; " + std::to_string(analog) +
                                               " analog channels (an analog-only file)"
                                         : std::string("the file has no 3-D points (POINT:USED is 0)"));
    }
    if (static_cast<int64_t>(used) > kMaxMocapMarkers) {
      fail(kHeaderPointCount,
           std::to_string(used) + " points, more than the " + std::to_string(kMaxMocapMarkers) + " a trial may have");
    }
    point_count_ = static_cast<int64_t>(used);
    return point_count_;
  }

  double point_rate() const {
    double rate = c3d::decimal_value(header_f32(kHeaderRate));
    std::size_t at = kHeaderRate;
    if (const Parameter* p = find("POINT", "RATE")) {
      rate = p->type == kFloat32 && p->elements() >= 1 ? c3d::decimal_value(parameters_->float_value(*p))
                                                       : parameters_->real_value(*p);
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
      scale = parameters_->real_value(*p);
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

  // POINT:UNITS: "mm", "cm" or "m"; "mm" when absent or blank.
  std::string point_units() const {
    const Parameter* p = find("POINT", "UNITS");
    if (p == nullptr) return "mm";  // the C3D convention
    const std::vector<std::string> values = parameters_->strings(*p);
    const std::string unit = values.empty() ? std::string() : c3d::trimmed_text(values[0]);
    if (unit.empty()) return "mm";  // blank: as if absent
    if (unit == "mm" || unit == "cm" || unit == "m") return unit;
    fail(p->data_offset, "unknown POINT:UNITS '" + unit + "' (expected mm, cm or m)");
  }

  double metres_per_unit() const {
    const std::string unit = point_units();
    return unit == "mm" ? 1e-3 : unit == "cm" ? 1e-2 : 1.0;
  }

  // The stored labels of POINT:LABELS, LABELS2, ... up to the point count.
  std::vector<c3d::StoredLabel> stored_labels() {
    const int64_t points = point_count();
    std::vector<c3d::StoredLabel> labels;
    for (int k = 1; static_cast<int64_t>(labels.size()) < points; ++k) {
      const Parameter* p = find("POINT", k == 1 ? std::string("LABELS") : "LABELS" + std::to_string(k));
      if (p == nullptr) break;
      if (p->type != c3d::kChar) {
        warn(p->data_offset, parameters_->qualified(*p) + " is not text; it is not read");
        break;
      }
      const std::vector<std::string> chunk = parameters_->strings(*p);
      const std::size_t length = p->dimensions.empty() ? 1 : static_cast<std::size_t>(p->dimensions[0]);
      for (std::size_t i = 0; i < chunk.size(); ++i) labels.push_back({chunk[i], p->data_offset + i * length});
    }
    return labels;
  }

  std::vector<std::string> point_labels() { return c3d::point_names(stored_labels(), point_count(), warnings_); }

  // The header's frame range, unless its last frame is saturated at 65535
  // (POINT:LONG_FRAMES or POINT:FRAMES is read then) or it is empty.
  int64_t frame_count() {
    const uint16_t first = header_u16(kHeaderFirstFrame);
    const uint16_t last = header_u16(kHeaderLastFrame);
    const int64_t header_frames = last >= first ? int64_t{last} - first + 1 : 0;
    const Parameter* p = find("POINT", "LONG_FRAMES");
    if (p == nullptr) p = find("POINT", "FRAMES");
    if (p == nullptr) {
      if (header_frames == 0) fail(kHeaderLastFrame, "the file has no frames");
      return header_frames;
    }
    const uint64_t value = parameters_->count_value(*p);
    const std::string name = parameters_->qualified(*p);
    if (value > static_cast<uint64_t>(kMaxMocapFrames)) {
      fail(p->data_offset, name + " is " + std::to_string(value) + " frames, more than the " +
                               std::to_string(kMaxMocapFrames) + " a trial may have");
    }
    const auto frames = static_cast<int64_t>(value);
    const std::string range = "the header's frames " + std::to_string(first) + " to " + std::to_string(last);
    if (frames == header_frames || last == kLastFrameSaturated) {
      if (frames == 0) fail(p->data_offset, "the file has no frames");
      return frames;
    }
    if (header_frames == 0) {
      if (frames == 0) fail(p->data_offset, "the file has no frames");
      warn(kHeaderLastFrame, range + " are none; the " + std::to_string(frames) + " of " + name + " are read");
      return frames;
    }
    warn(p->data_offset, name + " is " + std::to_string(frames) + " frames but " + range + " are " +
                             std::to_string(header_frames) + "; the header's " + std::to_string(header_frames) +
                             " are read");
    return header_frames;
  }

  // The byte where the point data starts, checked against the sections.
  std::size_t data_offset() {
    const uint16_t header_start = header_u16(kHeaderDataStart);
    std::size_t data_block = header_start;
    std::size_t at = kHeaderDataStart;
    if (const Parameter* p = find("POINT", "DATA_START")) {
      data_block = parameters_->count_value(*p);
      at = p->data_offset;
      if (data_block == 0 && header_start >= 2) {
        // Blocks count from 1: a 0 is an unset parameter, and BTK and ezc3d read the header's block.
        warn(at, "POINT:DATA_START is 0; the header's data block " + std::to_string(header_start) + " is read");
        data_block = header_start;
        at = kHeaderDataStart;
      } else if (data_block != header_start) {
        fail(at, "POINT:DATA_START is block " + std::to_string(data_block) + " but the header (byte 16) says block " +
                     std::to_string(header_start));
      }
    }
    const std::size_t offset = data_block == 0 ? 0 : (data_block - 1) * kBlockBytes;
    if (offset < std::max(parameters_end_, parameters_offset_ + kBlockBytes)) {
      fail(at, "the data section (block " + std::to_string(data_block) +
                   ") does not start after the parameter section (blocks " +
                   std::to_string(parameters_offset_ / kBlockBytes + 1) + " to " +
                   std::to_string((parameters_end_ + kBlockBytes - 1) / kBlockBytes) + ")");
    }
    if (offset > size_) {
      fail(at, "the data section starts at block " + std::to_string(data_block) + " (byte " + std::to_string(offset) +
                   "), beyond the end of the file (" + std::to_string(size_) + " bytes)");
    }
    return offset;
  }

  // The frames the file stores: fewer than the header gives is a warning
  // (the complete ones are read), none an error.
  int64_t stored_frames(int64_t frames, std::size_t offset, std::size_t frame_bytes) {
    const std::size_t complete = (size_ - offset) / frame_bytes;
    if (complete >= static_cast<std::size_t>(frames)) return frames;
    const std::string layout = std::to_string(frames) + " frames of " + std::to_string(frame_bytes) +
                               " bytes from byte " + std::to_string(offset) + " need " +
                               std::to_string(offset + static_cast<std::size_t>(frames) * frame_bytes) +
                               " bytes, the file has " + std::to_string(size_);
    if (complete == 0) fail(size_, "truncated data: " + layout + " (frame 1 is incomplete)");
    warn(size_, "the data is cut short: " + layout + "; the " + std::to_string(complete) +
                    " complete frames it stores are read");
    return static_cast<int64_t>(complete);
  }

  void read_data(Trial& trial) {
    const int64_t points = point_count();
    if (trial.frames * points * 3 > kMaxMocapCoordinates) {
      fail(kHeaderPointCount, std::to_string(trial.frames) + " frames x " + std::to_string(points) +
                                  " points is more than " + std::to_string(kMaxMocapCoordinates) + " coordinates");
    }
    const double scale = point_scale();
    const bool floats = scale < 0;
    const std::size_t offset = data_offset();
    const std::size_t word = floats ? 4 : 2;
    const std::size_t analog_words = header_u16(kHeaderAnalogWords);
    const std::size_t frame_bytes = (4 * static_cast<std::size_t>(points) + analog_words) * word;
    trial.frames = stored_frames(trial.frames, offset, frame_bytes);
    const double factor = (floats ? 1.0 : scale) * metres_per_unit();
    trial.positions.assign(static_cast<std::size_t>(trial.frames * points) * 3,
                           std::numeric_limits<double>::quiet_NaN());
    for (std::size_t f = 0; f < static_cast<std::size_t>(trial.frames); ++f) {
      for (std::size_t m = 0; m < static_cast<std::size_t>(points); ++m) {
        const unsigned char* point = bytes_ + offset + f * frame_bytes + m * 4 * word;
        double* out = trial.positions.data() + (f * static_cast<std::size_t>(points) + m) * 3;
        if (floats) {
          read_float_point(point, factor, out);
        } else {
          read_integer_point(point, factor, out);
        }
      }
    }
  }

  // x, y, z and the residual: a residual < 0 (or NaN) or a non-finite
  // coordinate leaves the sample a gap.
  void read_float_point(const unsigned char* point, double factor, double* out) const {
    const float residual = codec_->f32(point + 12);
    double xyz[3];
    bool valid = residual >= 0;
    for (int a = 0; a < 3; ++a) {
      xyz[a] = codec_->f32(point + 4 * a);
      valid = valid && std::isfinite(xyz[a]);
    }
    if (!valid) return;
    for (int a = 0; a < 3; ++a) out[a] = xyz[a] * factor;
  }

  void read_integer_point(const unsigned char* point, double factor, double* out) const {
    if (codec_->i16(point + 6) < 0) return;
    for (int a = 0; a < 3; ++a) out[a] = codec_->i16(point + 2 * a) * factor;
  }

  const unsigned char* bytes_;
  std::size_t size_;
  const std::string& source_;
  std::optional<c3d::Codec> codec_;
  std::optional<c3d::ParameterSection> parameters_;
  std::size_t parameters_offset_ = 0;
  std::size_t parameters_end_ = 0;
  int64_t point_count_ = -1;
  std::vector<std::string> warnings_;
};

void log_warnings(const std::string& source, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::clog << source << ": warning: " << w << "\n";
}

}  // namespace

C3dRead read_c3d_with_warnings(std::string_view bytes, const std::string& source) {
  return C3dParser(bytes, source).parse();
}

C3dRead read_c3d_file_with_warnings(const std::string& path) {
  const std::string bytes = read_mocap_file_bytes(path);
  C3dRead read = read_c3d_with_warnings(bytes, path);
  read.trial.id = trial_id_from_path(path);
  return read;
}

Trial read_c3d(std::string_view bytes, const std::string& source) {
  C3dRead read = read_c3d_with_warnings(bytes, source);
  log_warnings(source, read.warnings);
  return std::move(read.trial);
}

Trial read_c3d_file(const std::string& path) {
  C3dRead read = read_c3d_file_with_warnings(path);
  log_warnings(path, read.warnings);
  return std::move(read.trial);
}

}  // namespace motion
