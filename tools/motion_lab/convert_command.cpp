// motion-lab convert: a trial file in another format, each by its extension
// (core/mocap/formats/trial_convert.h), or its motion as a character animation on
// the humanoid rig (.bvh, .glb: core/animation/character_animation_file.h,
// the code the server's Generate animations come from).
//   motion-lab convert IN OUT [--markers ALIASES] [--units mm|m] [--subject NAME] [--c3d-integer]
//                             [--fps HZ] [--in-place] [--height M]
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "core/animation/character_animation_file.h"
#include "core/mocap/formats/trial_convert.h"
#include "core/mocap/formats/trial_file.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

namespace {

struct ConvertArgs {
  std::string in, out, markers, units, subject;
  bool c3d_integer = false;
  CharacterAnimationOptions animation;
  bool in_place = false;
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

// OUT is .bvh or .glb: IN's motion as a character animation.
void convert_to_animation(const ConvertArgs& a) {
  if (!a.units.empty() || !a.subject.empty() || a.c3d_integer) {
    throw std::invalid_argument("convert: --units, --subject and --c3d-integer apply to CSV and C3D output, not to " +
                                a.out);
  }
  const TrialFileRead input = read_trial_file_with_details(a.in);
  for (const std::string& w : input.warnings) std::fprintf(stderr, "%s: warning: %s\n", a.in.c_str(), w.c_str());
  const MarkerAliases aliases = a.markers.empty() ? MarkerAliases{} : read_marker_aliases_file(a.markers);
  CharacterAnimationOptions options = a.animation;
  options.root_motion = a.in_place ? RootMotion::kInPlace : RootMotion::kWorld;
  const CharacterFileWrite w = write_character_animation_file(a.out, input.trial, options, aliases);
  if (!w.mapping.unused.empty())
    std::fprintf(stderr, "%s: not used: %s\n", a.in.c_str(), joined(w.mapping.unused).c_str());
  if (!w.animation.has_bowl)
    std::fprintf(stderr, "%s: note: no BOWL sample, the bowl bone stays at rest\n", a.out.c_str());
  std::printf(
      "%s (%s, %s) -> %s (%s): humanoid rig of %d bones for %.3g m, %lld frames, %.6g Hz (frame time %.6g s)%s\n",
      a.in.c_str(), trial_format_name(input.format), input.units.c_str(), a.out.c_str(),
      character_file_format_name(w.format), kHumanoidBoneCount, w.animation.rig.body_height_m,
      static_cast<long long>(w.animation.frames), w.animation.frame_rate_hz, 1 / w.animation.frame_rate_hz,
      a.in_place ? ", in place" : "");
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "convert a trial between Vicon CSV, C3D and trial JSON (by extension), keeping rate, units and gaps; or write "
      "its motion as a character animation on the humanoid rig, BVH or glTF binary (.bvh, .glb)");
  cmd->add_option("in", a->in, "the trial: .csv (Vicon Nexus Trajectories), .c3d or .json")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("out", a->out,
                  "the file to write: .csv, .c3d or .json (the markers); .bvh or .glb (the character animation, Y "
                  "up, metres)")
      ->required();
  cmd->add_option("--markers,--aliases", a->markers,
                  "marker alias file (lab_name,canonical_name per line): write the 16 canonical markers, "
                  "renamed through it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--units", a->units, "mm or m for CSV and C3D output (default: the input's; JSON is metres)")
      ->check(CLI::IsMember({"mm", "m"}));
  cmd->add_option("--subject", a->subject, "CSV and C3D labels as SUBJECT:MARKER");
  cmd->add_flag("--c3d-integer", a->c3d_integer, "C3D: int16 storage times POINT:SCALE instead of floats");
  cmd->add_option("--fps", a->animation.frame_rate_hz, ".bvh/.glb: frames per second (any rate in (0, 1000])")
      ->check(CLI::Range(1e-3, kMaxCharacterRateHz))
      ->capture_default_str();
  cmd->add_flag("--in-place", a->in_place, ".bvh/.glb: the root stays at the origin facing +Z");
  cmd->add_option("--height", a->animation.body_height_m, ".bvh/.glb: the character's height, 1.45-2.05 m")
      ->check(CLI::Range(kMinBodyHeightM, kMaxBodyHeightM))
      ->capture_default_str();
  cmd->callback([a] {
    if (character_file_format_of(a->out)) {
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
