// motion_character_fixture OUT_DIR HEIGHT FPS [GENERATOR]: the inputs of the
// character animation exchange test (character_exchange.sh). Writes
// OUT_DIR/trial.json, a simulated study trial, and OUT_DIR/trial.expected.json:
// what Blender must show after importing the trial's character animation as
// `motion-lab convert --height HEIGHT --fps FPS` writes it: the 23 bones and
// their parents, the frame count and rate, and in a few frames the world
// positions of the hand and bowl bones' heads and whether each hand holds
// the bowl, in Blender's axes (x, y, z) = rig (X, -Z, Y), metres. With
// GENERATOR (a generator model folder, e.g. the bundled models/generator-cond)
// also generated_0.json and generated_1.json, two motions it generates
// (heavy, balanced, seeds 42 and 43), and their expected files.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/animation/character_animation.h"
#include "core/generate/generator_model.h"
#include "core/io/atomic_file.h"
#include "core/io/model_repository.h"
#include "core/mocap/formats/trial_file.h"
#include "core/mocap/formats/trial_json.h"
#include "tests/support/simulated_trials.h"

namespace {

using motion::HumanoidBone;

nlohmann::json blender_point(const Eigen::Vector3d& rig) { return {rig.x(), -rig.z(), rig.y()}; }

nlohmann::json expected_of(const motion::Trial& trial, double height, double fps) {
  const motion::CharacterAnimation a = motion::animate_character(trial, {fps, motion::RootMotion::kWorld, height});
  nlohmann::json out = {{"frame_rate_hz", fps}, {"frames", a.frames}, {"body_height_m", height}};
  for (const motion::RigBone& b : a.rig.bones)
    out["bones"][b.name] = b.parent < 0 ? "" : a.rig.bones[static_cast<std::size_t>(b.parent)].name;
  const int64_t n = a.frames;
  const std::vector<int64_t> frames = {0, n / 5, 2 * n / 5, n / 2, 3 * n / 5, 4 * n / 5, n - 1};
  out["checked_frames"] = frames;
  for (const int64_t f : frames) {
    const motion::BoneTransforms w = motion::bone_world_transforms(a, f);
    const motion::BodyTargets& t = a.targets[static_cast<std::size_t>(f)];
    for (const HumanoidBone b : {HumanoidBone::kLeftHand, HumanoidBone::kRightHand, HumanoidBone::kBowl})
      out["points"][std::string(motion::humanoid_bone_name(b))].push_back(
          blender_point(w[motion::bone_index(b)].position));
    out["holding"].push_back({(t.hand[0] - t.bowl).norm() < 0.25, (t.hand[1] - t.bowl).norm() < 0.25});
  }
  return out;
}

void write_case(const std::filesystem::path& dir, const motion::Trial& trial, const std::string& name, double height,
                double fps) {
  const std::string trial_path = (dir / (name + ".json")).string();
  motion::write_trial_json_file(trial_path, trial);
  motion::write_file_atomically((dir / (name + ".expected.json")).string(),
                                expected_of(motion::read_trial_file(trial_path), height, fps).dump(1));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: motion_character_fixture OUT_DIR HEIGHT FPS [GENERATOR]\n");
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    const double height = std::stod(argv[2]), fps = std::stod(argv[3]);
    write_case(dir, motion::test::simulated_study_trial(), "trial", height, fps);
    if (argc == 5) {
      const motion::GeneratorModel generator = motion::GeneratorModel::load(motion::resolve_model_path(argv[4]));
      for (const uint64_t seed : {42u, 43u}) {
        const auto motions = generator.generate({{"weight", "heavy"}, {"balance", "balanced"}}, seed, 1, 0);
        write_case(dir, motions.at(0).trial, "generated_" + std::to_string(seed - 42), height, fps);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motion_character_fixture: %s\n", e.what());
    return 1;
  }
}
