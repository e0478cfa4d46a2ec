// motion-lab check-animation: the character animations (core/animation/) of
// generated motions measured against the targets, per weight x
// balance cell of a generator:
//   rest pose   every clip's rig equal to make_humanoid_rig(height), exactly
//   hands       median distance of the rig's hand marker point from the hand
//               marker (scaled to the rig), over all frames and both hands
//   sliding     toe speed while planted (the generator metric's detector,
//               core/generate/generator_metrics.h) of the rig's toes, against
//               the toe markers of real motions of the simulated corpus
//               (scaled to the rig) and the clips' own toe markers
//   bowl-hand   the bowl bone's distance from the nearer rig hand while the
//               bowl moves faster than 0.15 m/s (over +-0.1 s), against the BOWL marker's
//               from the nearer hand marker (scaled and resampled as the rig's
//               targets) of the clips themselves and of the real motions
//   turns       each clip's largest turn of a bone (its local rotation)
//               from one frame to the next, in degrees: the median and the
//               largest over the clips, and how many clips turn a bone by
//               more than 45 degrees in one frame (a limb that flips)
// With --out DIR every clip is also written as DIR/<cell>_<k>.bvh and .glb
// with DIR/<cell>_<k>.expected.json for tests/exchange/character_import_check.py.
//   motion-lab check-animation GENERATOR [--count 100] [--fps 60] [--height 1.75] [--real 60] [--out DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/animation/character_animation.h"
#include "core/animation/character_animation_file.h"
#include "core/animation/character_markers.h"
#include "core/generate/generator_metrics.h"
#include "core/generate/generator_model.h"
#include "core/io/atomic_file.h"
#include "core/io/model_repository.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/sim/corpus.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {
namespace {

struct CheckArgs {
  std::string generator, out;
  int64_t count = 100;
  double fps = 60, height = kDefaultBodyHeightM;
  std::size_t real = 300;
};

struct ClipStats {
  int64_t clips = 0, rest_mismatches = 0;
  std::vector<double> hand_errors;
  std::vector<Trial> rig_markers;
  std::vector<Trial> sources;  // each clip's own markers, scaled to the rig
  // Over the carried frames: the nearer hand's distance from the bowl, the rig's and the markers'.
  double rig_bowl_hand = 0, marker_bowl_hand = 0;
  int64_t carried_frames = 0;
  std::vector<double> largest_turns;  // [clip] degrees, one frame to the next
};

double largest_turn_deg(const CharacterAnimation& a) {
  double smallest_dot = 1;
  for (std::size_t f = 1; f < a.poses.size(); ++f)
    for (std::size_t b = 0; b < a.poses[f].rotation.size(); ++b)
      smallest_dot = std::min(smallest_dot, std::abs(a.poses[f - 1].rotation[b].dot(a.poses[f].rotation[b])));
  return 2 * std::acos(std::min(1.0, smallest_dot)) * 180 / std::numbers::pi;
}

// The bowl is carried where the bowl target (the BOWL marker, scaled and resampled) moves faster than the
// motion window's 0.15 m/s, its speed taken over +-0.1 s: from one frame to the next at 60 fps, a real
// capture's 1 mm marker noise alone moves a resting bowl at about 0.15 m/s (sqrt(6) mm x 60), so the
// bowl on the table while the hands are elsewhere would count as carried; over 0.2 s the noise adds
// about 0.01 m/s.
constexpr double kCarrySpeedMps = 0.15;
constexpr double kCarrySpeedHalfWindowS = 0.1;

// Over the carried frames: the bowl bone's distance from the nearer rig hand, and the BOWL marker's from
// the nearer hand marker.
void add_carried_frames(const CharacterAnimation& a, ClipStats& s) {
  const int64_t k = std::max<int64_t>(1, std::llround(kCarrySpeedHalfWindowS * a.frame_rate_hz));
  for (int64_t f = 0; f < a.frames; ++f) {
    const int64_t before = std::max<int64_t>(0, f - k), after = std::min(a.frames - 1, f + k);
    if (after == before) continue;
    const BodyTargets &t0 = a.targets[static_cast<std::size_t>(before)],
                      &t1 = a.targets[static_cast<std::size_t>(after)];
    const BodyTargets& t = a.targets[static_cast<std::size_t>(f)];
    if ((t1.bowl - t0.bowl).norm() * a.frame_rate_hz / static_cast<double>(after - before) <= kCarrySpeedMps) continue;
    const BoneTransforms w = bone_world_transforms(a, f);
    const Eigen::Vector3d& bowl = w[bone_index(HumanoidBone::kBowl)].position;
    double rig = INFINITY, markers = INFINITY;
    for (int side = 0; side < 2; ++side) {
      rig = std::min(rig, (rig_hand_marker(a.rig, w, side) - bowl).norm());
      markers = std::min(markers, (t.hand[static_cast<std::size_t>(side)] - t.bowl).norm());
    }
    s.rig_bowl_hand += rig;
    s.marker_bowl_hand += markers;
    ++s.carried_frames;
  }
}

bool same_rest(const HumanoidRig& a, const HumanoidRig& b) {
  for (std::size_t i = 0; i < a.bones.size(); ++i)
    if (a.bones[i].rest_offset != b.bones[i].rest_offset || a.bones[i].end_offset != b.bones[i].end_offset)
      return false;
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

nlohmann::json blender_point(const Eigen::Vector3d& rig) { return {rig.x(), -rig.z(), rig.y()}; }

// What character_import_check.py must find in the clip's files.
nlohmann::json expected_of(const CharacterAnimation& a) {
  nlohmann::json out = {{"frame_rate_hz", a.frame_rate_hz}, {"frames", a.frames}};
  for (const RigBone& b : a.rig.bones)
    out["bones"][b.name] = b.parent < 0 ? "" : a.rig.bones[static_cast<std::size_t>(b.parent)].name;
  const int64_t n = a.frames;
  const std::vector<int64_t> frames = {0, n / 4, n / 2, 3 * n / 4, n - 1};
  out["checked_frames"] = frames;
  for (const int64_t f : frames) {
    const BoneTransforms w = bone_world_transforms(a, f);
    const BodyTargets& t = a.targets[static_cast<std::size_t>(f)];
    for (const HumanoidBone b : {HumanoidBone::kLeftHand, HumanoidBone::kRightHand, HumanoidBone::kBowl})
      out["points"][std::string(humanoid_bone_name(b))].push_back(blender_point(w[bone_index(b)].position));
    out["holding"].push_back({(t.hand[0] - t.bowl).norm() < 0.25, (t.hand[1] - t.bowl).norm() < 0.25});
  }
  return out;
}

void add_clip(const CheckArgs& o, const Trial& source, const CharacterAnimation& a, const std::string& name,
              ClipStats& s) {
  ++s.clips;
  Trial scaled = source;
  for (double& v : scaled.positions) v *= a.scale;  // distances and speeds as the rig's
  s.sources.push_back(std::move(scaled));
  if (!same_rest(a.rig, make_humanoid_rig(o.height))) ++s.rest_mismatches;
  for (int64_t f = 0; f < a.frames; ++f) {
    const BoneTransforms w = bone_world_transforms(a, f);
    for (int side = 0; side < 2; ++side)
      s.hand_errors.push_back(
          (rig_hand_marker(a.rig, w, side) - a.targets[static_cast<std::size_t>(f)].hand[side]).norm());
  }
  s.rig_markers.push_back(character_markers(a));
  s.largest_turns.push_back(largest_turn_deg(a));
  add_carried_frames(a, s);
  if (o.out.empty()) return;
  const std::filesystem::path stem = std::filesystem::path(o.out) / name;
  write_file_atomically(stem.string() + ".bvh", character_file_bytes(a, CharacterFileFormat::kBvh));
  write_file_atomically(stem.string() + ".glb", character_file_bytes(a, CharacterFileFormat::kGlb));
  write_file_atomically(stem.string() + ".expected.json", expected_of(a).dump(1));
}

// Real motions: every k-th trial of the simulated corpus, gaps filled; trials the skeleton cannot fit are skipped.
std::vector<Trial> real_motions(std::size_t wanted) {
  const sim::CorpusPlan plan = sim::plan_corpus(sim::SimulatorConfig{});
  const std::size_t step = std::max<std::size_t>(1, plan.trials.size() / std::max<std::size_t>(1, wanted));
  std::vector<Trial> out;
  for (std::size_t i = 0; i < plan.trials.size() && out.size() < wanted; i += step) {
    if (plan.trials[i].c7_missing) continue;
    Trial t = sim::simulate_corpus_trial(plan, i);
    fill_gaps(t);
    bool complete = true;
    for (int64_t f = 0; f < t.frames && complete; ++f)
      for (int64_t m = 0; m < t.markers(); ++m) complete = complete && t.present(f, m);
    if (complete) out.push_back(std::move(t));
  }
  return out;
}

// The weight x balance cells, in the order of the study's tables.
const std::vector<std::pair<std::string, std::string>> kCells = {{"heavy", "balanced"},    {"heavy", "unbalanced"},
                                                                 {"heavier", "balanced"},  {"heavier", "unbalanced"},
                                                                 {"heaviest", "balanced"}, {"heaviest", "unbalanced"}};

double bowl_hand(const ClipStats& s) {
  return s.marker_bowl_hand / static_cast<double>(std::max<int64_t>(1, s.carried_frames));
}

// One row: a set of clips against the real motions' sliding, and its bowl-hand distance against the real
// motions' over all cells (vs_real) and over its own cell's (vs_cell; the pooled figure for the real rows).
void print_row(const std::string& name, const ClipStats& s, double real_sliding, double real_bowl_hand,
               double cell_bowl_hand) {
  const PlausibilityStats rig = plausibility(s.rig_markers), own = plausibility(s.sources);
  const auto frames = static_cast<double>(std::max<int64_t>(1, s.carried_frames));
  const double rig_bowl = s.rig_bowl_hand / frames, own_bowl = s.marker_bowl_hand / frames;
  const double turn_max = *std::max_element(s.largest_turns.begin(), s.largest_turns.end());
  const auto turns_over_45 =
      std::count_if(s.largest_turns.begin(), s.largest_turns.end(), [](double t) { return t > 45; });
  std::printf(
      "%-24s %5lld %9lld %11.2f %10.4f %10.4f %7.3f %10.4f %10.4f %+8.1f%% %+8.1f%% %+8.1f%% %9.1f %9.1f %9lld\n",
      name.c_str(), static_cast<long long>(s.clips), static_cast<long long>(s.rest_mismatches),
      1000 * median(s.hand_errors), rig.foot_sliding_mps, own.foot_sliding_mps, rig.foot_sliding_mps / real_sliding,
      rig_bowl, own_bowl, 100 * (rig_bowl / own_bowl - 1), 100 * (rig_bowl / real_bowl_hand - 1),
      100 * (rig_bowl / cell_bowl_hand - 1), median(s.largest_turns), turn_max, static_cast<long long>(turns_over_45));
}

void check_animation(const CheckArgs& o) {
  const GeneratorModel model = GeneratorModel::load(resolve_model_path(o.generator));
  const CharacterAnimationOptions options{o.fps, RootMotion::kWorld, o.height};
  if (!o.out.empty()) std::filesystem::create_directories(o.out);
  const std::vector<Trial> real = real_motions(o.real);
  ClipStats real_clips, all;
  std::map<std::string, ClipStats> real_cells;  // "weight balance" -> that cell's real clips
  for (const Trial& t : real) {
    const CharacterAnimation a = animate_character(t, options);
    add_clip({}, t, a, "", real_clips);
    add_clip({}, t, a, "", real_cells[t.labels.weight + " " + t.labels.balance]);
  }
  const double real_sliding = plausibility(real_clips.sources).foot_sliding_mps;
  const double real_bowl_hand = bowl_hand(real_clips);
  std::printf(
      "%zu real motions of the simulated corpus: toe sliding %.4f m/s (markers, native rate, scaled), "
      "bowl-hand while carried %.4f m (markers, scaled, at %g fps)\n",
      real.size(), real_sliding, real_bowl_hand, o.fps);
  std::printf("%-24s %5s %9s %11s %10s %10s %7s %10s %10s %9s %9s %9s %9s %9s %9s\n", "cell", "clips", "rest!=rig",
              "hand_mm_p50", "rig_slide", "own_slide", "x_real", "rig_bowl", "own_bowl", "vs_own", "vs_real", "vs_cell",
              "turn_p50", "turn_max", "turns>45");
  print_row("real (rig)", real_clips, real_sliding, real_bowl_hand, real_bowl_hand);
  for (const auto& [weight, balance] : kCells) {
    const auto cell = real_cells.find(weight + " " + balance);
    if (cell != real_cells.end())
      print_row("real " + cell->first, cell->second, real_sliding, real_bowl_hand, real_bowl_hand);
  }
  for (const auto& [weight, balance] : kCells) {
    ClipStats cell;
    const auto motions = model.generate({{"weight", weight}, {"balance", balance}}, 1, o.count, 0);
    for (std::size_t k = 0; k < motions.size(); ++k) {
      const CharacterAnimation a = animate_character(motions[k].trial, options);
      add_clip(o, motions[k].trial, a, weight + "_" + balance + "_" + std::to_string(k), cell);
      add_clip({}, motions[k].trial, a, "", all);
    }
    const auto same = real_cells.find(weight + " " + balance);
    print_row(weight + " " + balance, cell, real_sliding, real_bowl_hand,
              same == real_cells.end() ? NAN : bowl_hand(same->second));
  }
  print_row("all generated", all, real_sliding, real_bowl_hand, real_bowl_hand);
}

}  // namespace

void add_check_animation_command(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check-animation",
      "measure the character animations of generated motions per weight x balance cell: shared rest pose, hands on "
      "their markers, planted toe sliding and the bowl-hand distance against real motions of the simulated corpus");
  cmd->add_option("generator", a->generator, "generator model folder or checkpoint")->required();
  cmd->add_option("--count", a->count, "motions per cell")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--fps", a->fps, "animation frame rate")
      ->check(CLI::Range(1.0, kMaxCharacterRateHz))
      ->capture_default_str();
  cmd->add_option("--height", a->height, "character height, m")
      ->check(CLI::Range(kMinBodyHeightM, kMaxBodyHeightM))
      ->capture_default_str();
  cmd->add_option("--real", a->real, "real corpus motions to compare with")
      ->check(CLI::Range(1, 858))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "also write every clip's .bvh, .glb and .expected.json here");
  cmd->callback([a] { check_animation(*a); });
}

}  // namespace motion::lab
