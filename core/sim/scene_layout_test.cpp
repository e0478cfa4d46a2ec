// Varied scenes: the layouts' ranges, the study's layout kept among them and
// unchanged, the bowl put down where the scene says, walking to far ends.
#include "core/sim/scene_layout.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/mocap/naming/markers.h"
#include "core/sim/body_kinematics.h"
#include "core/sim/corpus.h"

namespace motion::sim {
namespace {

SimulatorConfig varied_config(int participants) {
  SimulatorConfig config;
  config.participants = participants;
  config.scenes.mode = SceneMode::kVaried;
  return config;
}

TEST(SceneLayoutTest, StudyModeIsAlwaysTheStudysLayout) {
  for (uint64_t seed = 0; seed < 50; ++seed) EXPECT_TRUE(draw_scene_layout(seed, SceneOptions{}).study);
  EXPECT_EQ(parse_scene_mode("varied"), SceneMode::kVaried);
  EXPECT_EQ(to_string(parse_scene_mode("study")), "study");
  EXPECT_THROW(parse_scene_mode("random"), std::invalid_argument);
}

TEST(SceneLayoutTest, VariedLayoutsCoverTheirRangesWithTheStudysAmongThem) {
  SceneOptions options;
  options.mode = SceneMode::kVaried;
  int study = 0, left = 0, right = 0, behind = 0;
  double min_d = 1e9, max_d = 0, min_h = 1e9, max_h = 0;
  const int n = 2000;
  for (uint64_t seed = 0; seed < n; ++seed) {
    const SceneLayout l = draw_scene_layout(seed, options);
    if (l.study) {
      ++study;
      continue;
    }
    min_d = std::min(min_d, l.distance_m);
    max_d = std::max(max_d, l.distance_m);
    min_h = std::min({min_h, l.start_height_m, l.end_height_m});
    max_h = std::max({max_h, l.start_height_m, l.end_height_m});
    (l.bearing_rad > 0 ? left : right) += 1;
    behind += std::abs(l.bearing_rad) > 0.9 * std::numbers::pi ? 1 : 0;
  }
  EXPECT_NEAR(study / double(n), 0.2, 0.03);
  EXPECT_GE(min_d, 0.4);
  EXPECT_LT(min_d, 0.45);
  EXPECT_LE(max_d, 3.0);
  EXPECT_GT(max_d, 2.95);
  EXPECT_GE(min_h, 0.55);
  EXPECT_LE(max_h, 1.05);
  EXPECT_GT(left, 600);
  EXPECT_GT(right, 600);
  EXPECT_GT(behind, 40);
}

TEST(SceneLayoutTest, TrialsOfTheStudysLayoutAreTheSameInVariedMode) {
  SimulatorConfig study_config;
  study_config.participants = 1;
  const CorpusPlan study = plan_corpus(study_config), varied = plan_corpus(varied_config(1));
  int compared = 0;
  for (std::size_t i = 0; i < varied.trials.size() && compared < 3; ++i) {
    if (!draw_scene_layout(varied.trials[i].seed, varied.config.scenes).study) continue;
    const Trial a = simulate_corpus_trial(study, i), b = simulate_corpus_trial(varied, i);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < a.positions.size(); ++k) {
      const double x = a.positions[k], y = b.positions[k];
      differing += (x == y || (std::isnan(x) && std::isnan(y))) ? 0 : 1;
    }
    EXPECT_EQ(differing, 0u) << varied.trial_id(i);
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

TEST(SceneLayoutTest, TheBowlIsPutDownOnTheSecondTableAndFarEndsAreWalkedTo) {
  const CorpusPlan plan = plan_corpus(varied_config(1));
  int walks = 0;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const TrialPlan tp = plan_corpus_trial(plan, i);
    const Scene& sc = tp.scene;
    const double distance = (sc.bowl_end - sc.bowl_start).norm();
    EXPECT_GE(distance, 0.35);
    EXPECT_LE(distance, 3.05);
    const BodyKinematics kin(plan.participant_of(plan.trials[i]), tp);
    const RigidPose end = kin.bowl(tp.place_end + 0.05);
    EXPECT_NEAR((end.origin.head<2>() - sc.bowl_end).norm(), 0.0, 1e-6) << plan.trial_id(i);
    EXPECT_NEAR(end.origin.z(), sc.end_height, 1e-6);
    EXPECT_NEAR(kin.bowl(0.0).origin.z(), sc.start_height, 1e-6);
    // Whoever puts the bowl down stands within reach of it, and both feet end beside the end pivot.
    const double reach = (sc.bowl_end - sc.pivot_end).norm();
    EXPECT_GE(reach, 0.44) << plan.trial_id(i);
    EXPECT_LE(reach, 0.86) << plan.trial_id(i);
    const double t_end = tp.motion_end;
    EXPECT_NEAR((kin.pivot(t_end) - sc.pivot_end).norm(), 0.0, 1e-6);
    for (int f = 0; f < 2; ++f) {
      Eigen::Vector2d at;
      double yaw = 0, lift = 0;
      kin.foot(f, t_end, at, yaw, lift);
      EXPECT_LT((at - sc.pivot_end).norm(), 0.3) << plan.trial_id(i);
    }
    if (sc.walk_m() > 0) {
      ++walks;
      // Steps of at most 0.45 m of the pivot's travel each: enough of them.
      EXPECT_GE(static_cast<double>(tp.steps.size()), sc.walk_m() / 0.45) << plan.trial_id(i);
    }
  }
  EXPECT_GT(walks, 20);
}

TEST(SceneLayoutTest, AVariedCorpusFolderRecordsEachTrialsScene) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("motion_scene_table_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SimulatorConfig config = varied_config(1);
  config.trial_limit = 3;
  write_corpus(dir.string(), config);
  std::ifstream in(dir / "scenes.csv");
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header,
            "trial_id,bowl_start_x_m,bowl_start_y_m,bowl_end_x_m,bowl_end_y_m,end_forward_m,end_left_m,"
            "start_table_height_m,end_table_height_m,walk_m");
  const CorpusPlan plan = plan_corpus(config);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(std::getline(in, row));
    EXPECT_EQ(row.substr(0, row.find(',')), plan.trial_id(i));
    const Scene sc = plan_corpus_trial(plan, i).scene;
    std::istringstream fields(row.substr(row.find(',') + 1));
    std::vector<double> v;
    for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 9u);
    EXPECT_NEAR(std::hypot(v[4], v[5]), (sc.bowl_end - sc.bowl_start).norm(), 2e-4);
    EXPECT_NEAR(v[6], sc.start_height, 1e-4);
    EXPECT_NEAR(v[7], sc.end_height, 1e-4);
  }
  EXPECT_FALSE(std::getline(in, row));
  config.scenes.mode = SceneMode::kStudy;
  std::filesystem::remove_all(dir);
  write_corpus(dir.string(), config);
  EXPECT_FALSE(std::filesystem::exists(dir / "scenes.csv"));
  std::filesystem::remove_all(dir);
}

TEST(SceneLayoutTest, TheSealedTestCorpusIsForTheReleaseEvaluationOnly) {
  SimulatorConfig config = varied_config(1);
  config.seed = named_corpus_seed("sealed");
  EXPECT_EQ(named_corpus_seed("validation-2"), named_corpus_seed("test"));
  ::unsetenv("MOTION_RELEASE_EVAL");
  EXPECT_THROW(plan_corpus(config), std::invalid_argument);
  ::setenv("MOTION_RELEASE_EVAL", "1", 1);
  EXPECT_NO_THROW(check_sealed_corpus(config));
  config.scenes.mode = SceneMode::kStudy;
  EXPECT_THROW(check_sealed_corpus(config), std::invalid_argument);
  ::unsetenv("MOTION_RELEASE_EVAL");
}

}  // namespace
}  // namespace motion::sim
