#include "core/mocap/formats/trial_convert.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/vicon_csv.h"

namespace motion {
namespace {

TrialFormat output_format_of(const std::string& path) {
  if (!is_csv_path(path) && !is_c3d_path(path) && !is_json_path(path)) {
    throw std::invalid_argument("convert: the output '" + path +
                                "' has no known extension (.csv Vicon CSV, .c3d C3D, .json trial JSON)");
  }
  return trial_format_of(path);
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  if (std::filesystem::equivalent(a, b, error)) return true;
  std::error_code error_a;
  std::error_code error_b;
  const std::filesystem::path canonical_a = std::filesystem::weakly_canonical(a, error_a);
  const std::filesystem::path canonical_b = std::filesystem::weakly_canonical(b, error_b);
  return !error_a && !error_b && canonical_a == canonical_b;
}

std::string output_units(const TrialConversion& c, const TrialConvertOptions& options) {
  if (c.output_format == TrialFormat::kJson) return "m";
  if (!options.units.empty()) {
    if (options.units != "mm" && options.units != "m") {
      throw std::invalid_argument("convert: units must be mm or m, got '" + options.units + "'");
    }
    return options.units;
  }
  return c.input.units == "m" ? "m" : "mm";
}

// Samples with some but not all coordinates: C3D writes them as gaps.
int64_t partial_samples(const Trial& t) {
  int64_t partial = 0;
  for (int64_t f = 0; f < t.frames; ++f) {
    for (int64_t m = 0; m < t.markers(); ++m) {
      int finite = 0;
      for (int a = 0; a < 3; ++a) finite += std::isfinite(t.at(f, m, a)) ? 1 : 0;
      partial += finite == 1 || finite == 2 ? 1 : 0;
    }
  }
  return partial;
}

// What the output format cannot keep, as notes; sets the first frame written.
void note_losses(TrialConversion& c, const TrialConvertOptions& options) {
  const TrialFormat out = c.output_format;
  c.output_first_frame = c.input.first_frame;
  if (out == TrialFormat::kC3d && (c.input.first_frame < 1 || c.input.first_frame > 65535)) {
    c.notes.push_back("the first frame " + std::to_string(c.input.first_frame) +
                      " is outside C3D's 1..65535; it is written as 1");
    c.output_first_frame = 1;
  }
  if (out == TrialFormat::kC3d) {
    if (const int64_t partial = partial_samples(c.written)) {
      c.notes.push_back(std::to_string(partial) +
                        " samples with one or two coordinates missing are written as gaps (C3D stores a point whole)");
    }
  }
  if (out == TrialFormat::kJson && c.input.first_frame != 1 && c.input.format != TrialFormat::kJson) {
    c.notes.push_back("JSON has no frame numbers; the first frame " + std::to_string(c.input.first_frame) +
                      " is not kept");
  }
  if (out != TrialFormat::kJson && c.input.units == "cm") c.notes.push_back("the input's cm are written as mm");
  if (out == TrialFormat::kJson && !options.subject.empty())
    c.notes.push_back("JSON has no subject; it is not written");
  if (out != TrialFormat::kJson && !(c.written.labels == TrialLabels{})) {
    c.notes.push_back("the trial's labels (participant, weight, ...) are kept by JSON only; they are not written");
  }
}

void write_output(const std::string& path, const TrialConversion& c, const TrialConvertOptions& options) {
  const bool mm = c.output_units == "mm";
  if (c.output_format == TrialFormat::kViconCsv) {
    ViconCsvWriteOptions csv;
    csv.subject = options.subject;
    csv.millimetres = mm;
    csv.decimals = mm ? 5 : 8;  // 10 nm either way
    csv.first_frame = std::max<int64_t>(0, c.output_first_frame);
    write_vicon_csv_file(path, c.written, csv);
  } else if (c.output_format == TrialFormat::kC3d) {
    C3dWriteOptions c3d;
    c3d.storage = options.c3d_storage;
    c3d.millimetres = mm;
    c3d.subject = options.subject;
    c3d.first_frame = c.output_first_frame;
    write_c3d_file(path, c.written, c3d);
  } else {
    write_trial_json_file(path, c.written, c.input.json_extras);
  }
}

}  // namespace

TrialConversion convert_trial_file(const std::string& in, const std::string& out, const TrialConvertOptions& options) {
  TrialConversion c;
  c.output_format = output_format_of(out);
  if (same_file(in, out)) throw std::invalid_argument("convert: '" + in + "' is both the input and the output");
  if (options.subject.find(':') != std::string::npos) {
    throw std::invalid_argument("convert: the subject '" + options.subject + "' contains a ':'");
  }
  c.input = read_trial_file_with_details(in);
  c.output_units = output_units(c, options);
  c.written = c.input.trial;
  if (options.markers) {
    MappedTrial mapped = map_to_canonical_markers(c.input.trial, *options.markers);
    c.written = std::move(mapped.trial);
    c.mapping = std::move(mapped.report);
  }
  note_losses(c, options);
  write_output(out, c, options);
  return c;
}

}  // namespace motion
