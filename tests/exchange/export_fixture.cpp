// motion_export_fixture OUT_DIR [GENERATOR]: the inputs of the Blender import
// test (blender_import.sh). Writes OUT_DIR/trial.json, a simulated study
// trial, and OUT_DIR/expected.json: what Blender must show after importing the
// trial's .bvh and .glb (motion-lab convert), in trial coordinates (metres,
// z up): the frame rate and count, the rig's joint hierarchy, and the
// solver's head, hand and toe joints in a few frames. With GENERATOR (a
// generator model folder or checkpoint, e.g. the bundled models/generator-cond)
// also OUT_DIR/generated.json, a motion it generates (heavy, balanced, seed
// 42, at 120 Hz as `motionctl generate --rate 120` asks), and
// OUT_DIR/expected_generated.json.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/export/animation_rig.h"
#include "core/generate/generator_model.h"
#include "core/io/atomic_file.h"
#include "core/io/model_repository.h"
#include "core/mocap/skeleton.h"
#include "core/mocap/trial_file.h"
#include "core/mocap/trial_json.h"
#include "tests/support/simulated_trials.h"

namespace {

nlohmann::json expected_of(const motion::Trial& trial) {
  const motion::Skeleton skeleton = motion::fit_skeleton(trial);
  const motion::AnimationRig rig = motion::make_animation_rig(skeleton, trial.frame_rate_hz);
  nlohmann::json out = {{"frame_rate_hz", trial.frame_rate_hz}, {"frames", trial.frames}};
  for (const motion::RigJoint& j : rig.joints) {
    const std::string parent = j.parent < 0 ? "" : rig.joints[static_cast<std::size_t>(j.parent)].name;
    out[j.end ? "end_joints" : "joints"][j.name] = parent;
  }
  const int64_t n = trial.frames;
  const std::vector<int64_t> frames = {0, n / 4, n / 2, 3 * n / 4, n - 1};
  out["checked_frames"] = frames;
  using motion::Joint;
  for (const Joint j : {Joint::kHead, Joint::kLeftHand, Joint::kRightHand, Joint::kLeftToe, Joint::kRightToe}) {
    nlohmann::json& points = out["points"][motion::joint_name(j)];
    for (const int64_t f : frames) {
      const Eigen::Vector3d& p = skeleton.joints[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)];
      points.push_back({p.x(), p.y(), p.z()});
    }
  }
  return out;
}

}  // namespace

// `trial` as OUT_DIR/<name>.json, and what Blender must show for it as OUT_DIR/<expected>.json.
void write_case(const std::filesystem::path& dir, const motion::Trial& trial, const std::string& name,
                const std::string& expected) {
  const std::string trial_path = (dir / (name + ".json")).string();
  motion::write_trial_json_file(trial_path, trial);
  // The expected joints of the trial as convert reads it back.
  motion::write_file_atomically((dir / (expected + ".json")).string(),
                                expected_of(motion::read_trial_file(trial_path)).dump(1));
}

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: motion_export_fixture OUT_DIR [GENERATOR]\n");
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    write_case(dir, motion::test::simulated_study_trial(), "trial", "expected");
    if (argc == 3) {
      const motion::GeneratorModel generator = motion::GeneratorModel::load(motion::resolve_model_path(argv[2]));
      const std::vector<motion::GeneratedMotion> motions =
          generator.generate({{"weight", "heavy"}, {"balance", "balanced"}}, 42, 1, 120);
      write_case(dir, motions.at(0).trial, "generated", "expected_generated");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motion_export_fixture: %s\n", e.what());
    return 1;
  }
}
