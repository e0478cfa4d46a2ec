// motion-lab convert: a trial file in another format, each by its extension
// (core/mocap/trial_convert.h).
//   motion-lab convert IN OUT [--markers ALIASES] [--units mm|m] [--subject NAME] [--c3d-integer]
#include <cstdio>
#include <memory>

#include "core/mocap/trial_convert.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

namespace {

struct ConvertArgs {
  std::string in, out, markers, units, subject;
  bool c3d_integer = false;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

void print_conversion(const ConvertArgs& a, const TrialConversion& c) {
  for (const std::string& w : c.input.warnings) std::fprintf(stderr, "%s: warning: %s\n", a.in.c_str(), w.c_str());
  if (c.mapping) {
    if (!c.mapping->missing.empty()) {
      std::fprintf(stderr, "%s: no source for %s (written as gaps)\n", a.in.c_str(),
                   joined(c.mapping->missing).c_str());
    }
    if (!c.mapping->unused.empty()) {
      std::fprintf(stderr, "%s: not written: %s\n", a.in.c_str(), joined(c.mapping->unused).c_str());
    }
  }
  for (const std::string& n : c.notes) std::fprintf(stderr, "%s: note: %s\n", a.out.c_str(), n.c_str());
  const Trial& t = c.written;
  std::printf("%s (%s, %s) -> %s (%s, %s): %lld markers, %lld frames from frame %lld, %.6g Hz\n", a.in.c_str(),
              trial_format_name(c.input.format), c.input.units.c_str(), a.out.c_str(),
              trial_format_name(c.output_format), c.output_units.c_str(), static_cast<long long>(t.markers()),
              static_cast<long long>(t.frames), static_cast<long long>(c.output_first_frame), t.frame_rate_hz);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "convert a trial between Vicon CSV, C3D and trial JSON (by extension), keeping rate, units and gaps");
  cmd->add_option("in", a->in, "the trial: .csv (Vicon Nexus Trajectories), .c3d or .json")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("out", a->out, "the file to write: .csv, .c3d or .json")->required();
  cmd->add_option("--markers,--aliases", a->markers,
                  "marker alias file (lab_name,canonical_name per line): write the 16 canonical markers, "
                  "renamed through it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--units", a->units, "mm or m for CSV and C3D output (default: the input's; JSON is metres)")
      ->check(CLI::IsMember({"mm", "m"}));
  cmd->add_option("--subject", a->subject, "CSV and C3D labels as SUBJECT:MARKER");
  cmd->add_flag("--c3d-integer", a->c3d_integer, "C3D: int16 storage times POINT:SCALE instead of floats");
  cmd->callback([a] {
    TrialConvertOptions o;
    if (!a->markers.empty()) o.markers = read_marker_aliases_file(a->markers);
    o.units = a->units;
    o.subject = a->subject;
    o.c3d_storage = a->c3d_integer ? C3dStorage::kInteger : C3dStorage::kFloat;
    print_conversion(*a, convert_trial_file(a->in, a->out, o));
  });
}

}  // namespace motion::lab
