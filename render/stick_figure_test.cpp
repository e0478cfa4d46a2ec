#include "render/stick_figure.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "core/mocap/formats/trial_file.h"
#include "render/render_test_support.h"
#include "tests/support/golden.h"

namespace motion::render {
namespace {

using ::testing::HasSubstr;

Eigen::Vector3d marker(const Trial& t, const char* name, int64_t frame = 0) {
  const int64_t m = t.marker_index(name);
  return {t.at(frame, m, 0), t.at(frame, m, 1), t.at(frame, m, 2)};
}

TEST(StickFigureTest, ACanonicalTrialGivesEveryPartOfTheStudysFigure) {
  Trial t = test::standing_figure();
  t.labels.size = "L";
  const FigureSource s = figure_source(t);
  EXPECT_TRUE(s.skeleton);
  EXPECT_EQ(s.drawn.size(), 16u);
  EXPECT_TRUE(s.missing.empty());
  EXPECT_DOUBLE_EQ(s.bowl_radius_m, 0.14);
  const StickFigure f = stick_figure(s, 0);
  EXPECT_EQ(f.markers.size(), 16u);
  EXPECT_EQ(f.bones.size(), stick_figure_bones().size() - 2);
  EXPECT_EQ(f.inferred_bones.size(), 2u);
  ASSERT_TRUE(f.pelvis && f.head && f.bowl);
  const Eigen::Vector3d pelvis = (marker(t, "LASI") + marker(t, "RASI") + marker(t, "LPSI") + marker(t, "RPSI")) / 4;
  const Eigen::Vector3d head = (marker(t, "LFHD") + marker(t, "RFHD") + marker(t, "LBHD") + marker(t, "RBHD")) / 4;
  EXPECT_NEAR((*f.pelvis - pelvis).norm(), 0, 1e-12);
  EXPECT_NEAR((*f.head - head).norm(), 0, 1e-12);
  EXPECT_NEAR((*f.bowl - marker(t, "BOWL")).norm(), 0, 1e-12);
  EXPECT_NEAR((f.inferred_bones[0].a - head).norm(), 0, 1e-12);  // neck from the head point
}

TEST(StickFigureTest, AGapRemovesTheBonesAndPointsThatNeedTheMarker) {
  Trial t = test::standing_figure(2);
  const int64_t lasi = t.marker_index("LASI");
  t.at(1, lasi, 2) = std::numeric_limits<double>::quiet_NaN();
  const FigureSource s = figure_source(t);
  const StickFigure f0 = stick_figure(s, 0), f1 = stick_figure(s, 1);
  EXPECT_EQ(f1.markers.size(), 15u);
  EXPECT_FALSE(f1.pelvis.has_value());
  EXPECT_TRUE(f1.head.has_value());
  // LASI is in 4 bones (torso side, two waist edges, leg); the spine needs the pelvis.
  EXPECT_EQ(f1.bones.size(), f0.bones.size() - 4);
  EXPECT_EQ(f1.inferred_bones.size(), 1u);
}

TEST(StickFigureTest, LabNamesMapThroughPrefixesAndAliases) {
  Trial t = test::standing_figure();
  for (auto& n : t.marker_names) n = "P07:" + n;
  t.marker_names[12] = "P07:RHAND";  // RHND under a lab name (not Plug-in Gait's RFIN, which maps itself)
  const FigureSource plain = figure_source(t);
  EXPECT_EQ(plain.drawn.size(), 15u);
  EXPECT_EQ(plain.missing, std::vector<std::string>{"RHND"});
  EXPECT_THAT(plain.summary(), HasSubstr("missing RHND"));
  EXPECT_THAT(plain.summary(), HasSubstr("RHAND"));
  const FigureSource aliased = figure_source(t, {{"RHAND", "RHND"}});
  EXPECT_EQ(aliased.drawn.size(), 16u);
  EXPECT_EQ(stick_figure(aliased, 0).markers.size(), 16u);
}

TEST(StickFigureTest, AnotherLabsMarkerSetIsDrawnAsDots) {
  const Trial t = read_trial_file(motion::test::shared_dir() + "/data/vicon-ue-adl/ADL001DL1.csv");
  const FigureSource s = figure_source(t);
  EXPECT_FALSE(s.skeleton);
  EXPECT_EQ(s.trial.markers(), t.markers());
  EXPECT_THAT(s.summary(), HasSubstr("none of its 49 markers maps to the canonical set"));
  const StickFigure f = stick_figure(s, t.frames / 2);
  EXPECT_GT(f.markers.size(), 20u);
  EXPECT_TRUE(f.bones.empty());
  EXPECT_FALSE(f.pelvis || f.head || f.bowl);
  // With aliases for its shoulder and hand clusters, those canonical markers are drawn.
  const FigureSource mapped =
      figure_source(t, {{"RSHO1", "RSHO"}, {"LSHO1", "LSHO"}, {"RHAN1", "RHND"}, {"LHAN1", "LHND"}});
  EXPECT_TRUE(mapped.skeleton);
  EXPECT_EQ(mapped.drawn, (std::vector<std::string>{"LSHO", "RSHO", "LHND", "RHND"}));
}

TEST(StickFigureTest, EmptyTrialsAndBadFramesAreClearErrors) {
  EXPECT_THROW(figure_source(Trial::empty({"A"}, 0, 10)), std::invalid_argument);
  EXPECT_THROW(figure_source(Trial::empty({}, 3, 10)), std::invalid_argument);
  Trial bad = Trial::empty({"A"}, 2, 10);
  bad.positions.resize(3);
  EXPECT_THROW(figure_source(bad), std::invalid_argument);
  const FigureSource s = figure_source(test::standing_figure(3));
  EXPECT_THROW(stick_figure(s, 3), std::out_of_range);
  EXPECT_THROW(stick_figure(s, -1), std::out_of_range);
  EXPECT_DOUBLE_EQ(bowl_radius_for_size("XL"), 0.18);
  EXPECT_DOUBLE_EQ(bowl_radius_for_size(""), 0.10);
}

}  // namespace
}  // namespace motion::render
