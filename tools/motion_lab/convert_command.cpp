// motion-lab convert: a trial file in another format, each by its extension
// (core/mocap/trial_convert.h), or its fitted skeleton as an animation file
// (.bvh, .glb: core/export/animation_file.h).
//   motion-lab convert IN OUT [--markers ALIASES] [--units mm|m] [--subject NAME] [--c3d-integer]
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "core/export/animation_file.h"
#include "core/mocap/trial_convert.h"
#include "core/mocap/trial_file.h"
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

int64_t fitted_frames(const Skeleton& s) {
  int64_t n = 0;
  for (const auto& joints : s.joints) n += joints[0].allFinite() ? 1 : 0;
  return n;
}

// OUT is .bvh or .glb: the skeleton fitted to IN's markers, as an animation.
void convert_to_animation(const ConvertArgs& a) {
  if (!a.units.empty() || !a.subject.empty() || a.c3d_integer) {
    throw std::invalid_argument("convert: --units, --subject and --c3d-integer apply to CSV and C3D output, not to " +
                                a.out);
  }
  const TrialFileRead input = read_trial_file_with_details(a.in);
  for (const std::string& w : input.warnings) std::fprintf(stderr, "%s: warning: %s\n", a.in.c_str(), w.c_str());
  const MarkerAliases aliases = a.markers.empty() ? MarkerAliases{} : read_marker_aliases_file(a.markers);
  const AnimationFileWrite w = write_animation_file(a.out, input.trial, aliases);
  if (!w.mapping.unused.empty())
    std::fprintf(stderr, "%s: not used: %s\n", a.in.c_str(), joined(w.mapping.unused).c_str());
  const int64_t fitted = fitted_frames(w.skeleton);
  if (fitted < w.rig.frames) {
    std::fprintf(stderr, "%s: note: %lld frame(s) lack a body marker and hold the nearest fitted pose\n", a.out.c_str(),
                 static_cast<long long>(w.rig.frames - fitted));
  }
  std::printf("%s (%s, %s) -> %s (%s): skeleton of %zu joints, %lld frames, %.6g Hz (frame time %.6g s)\n",
              a.in.c_str(), trial_format_name(input.format), input.units.c_str(), a.out.c_str(),
              animation_format_name(w.format), w.rig.joints.size(), static_cast<long long>(w.rig.frames),
              w.rig.frame_rate_hz, 1 / w.rig.frame_rate_hz);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "convert a trial between Vicon CSV, C3D and trial JSON (by extension), keeping rate, units and gaps; or write "
      "its fitted skeleton as a BVH or glTF binary animation (.bvh, .glb)");
  cmd->add_option("in", a->in, "the trial: .csv (Vicon Nexus Trajectories), .c3d or .json")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("out", a->out,
                  "the file to write: .csv, .c3d or .json (the markers); .bvh or .glb (the fitted skeleton, Y up, "
                  "metres)")
      ->required();
  cmd->add_option("--markers,--aliases", a->markers,
                  "marker alias file (lab_name,canonical_name per line): write the 16 canonical markers, "
                  "renamed through it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--units", a->units, "mm or m for CSV and C3D output (default: the input's; JSON is metres)")
      ->check(CLI::IsMember({"mm", "m"}));
  cmd->add_option("--subject", a->subject, "CSV and C3D labels as SUBJECT:MARKER");
  cmd->add_flag("--c3d-integer", a->c3d_integer, "C3D: int16 storage times POINT:SCALE instead of floats");
  cmd->callback([a] {
    if (animation_format_of(a->out)) {
      convert_to_animation(*a);
      return;
    }
    TrialConvertOptions o;
    if (!a->markers.empty()) o.markers = read_marker_aliases_file(a->markers);
    o.units = a->units;
    o.subject = a->subject;
    o.c3d_storage = a->c3d_integer ? C3dStorage::kInteger : C3dStorage::kFloat;
    print_conversion(*a, convert_trial_file(a->in, a->out, o));
  });
}

}  // namespace motion::lab
