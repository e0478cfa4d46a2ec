// The solved skeleton as a figure: 19 joints and 18 bones with elbows and
// knees; drawn, its joints and bones are where they project, in the
// skeleton's colour, beside or instead of the markers' dots.
#include "render/skeleton_figure.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "render/render_test_support.h"
#include "render/scene_painter.h"
#include "render/trial_render.h"
#include "tests/support/simulated_trials.h"

namespace motion::render {
namespace {

// Pixels of exactly this colour (dot centres are drawn unblended).
int64_t count_colour(const test::DecodedPng& png, const Colour& c) {
  return png.width() * int64_t{png.height()} - png.count_not(c);
}

TEST(SkeletonFigureTest, DrawModesParseAndName) {
  for (const FigureDraw d : {FigureDraw::kMarkers, FigureDraw::kSkeleton, FigureDraw::kBoth})
    EXPECT_EQ(parse_figure_draw(figure_draw_name(d)), d);
  EXPECT_THROW(parse_figure_draw("bones"), std::invalid_argument);
  EXPECT_TRUE(draws_markers(FigureDraw::kBoth) && draws_skeleton(FigureDraw::kBoth));
  EXPECT_FALSE(draws_markers(FigureDraw::kSkeleton));
  EXPECT_FALSE(draws_skeleton(FigureDraw::kMarkers));
}

TEST(SkeletonFigureTest, HasEveryJointAndBonesThroughTheElbowsAndKnees) {
  Skeleton s = fit_skeleton(motion::test::simulated_study_trial());
  const SkeletonFigure f = skeleton_figure(s, 10);
  ASSERT_EQ(f.joints.size(), static_cast<std::size_t>(kJointCount));
  ASSERT_EQ(f.bones.size(), 18u);
  const auto joint = [&](Joint j) { return s.joints[10][static_cast<std::size_t>(static_cast<int>(j))]; };
  int through_elbows_and_knees = 0;
  for (const Segment& b : f.bones)
    for (const Joint j : {Joint::kLeftElbow, Joint::kRightElbow, Joint::kLeftKnee, Joint::kRightKnee})
      through_elbows_and_knees += (b.a == joint(j)) + (b.b == joint(j));
  EXPECT_EQ(through_elbows_and_knees, 8);  // each ends one bone and starts the next
  s.joints[3][0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(skeleton_figure(s, 3).bones.empty());
  EXPECT_THROW(skeleton_figure(s, s.frames), std::out_of_range);
  EXPECT_THROW(skeleton_figure(s, -1), std::out_of_range);
}

TEST(SkeletonFigureTest, PaintsJointsWhereTheyProjectInsteadOfOrBesideTheMarkers) {
  const Trial t = motion::test::simulated_study_trial();
  FigureSource source = figure_source(t);
  source.solved = fit_skeleton(source.trial);
  RenderOptions o;
  o.width = 400;
  o.height = 400;
  o.frames = 1;
  o.first_frame = o.last_frame = 200;
  o.view = View::kFront;
  o.camera = Camera::kFollow;
  o.draw = FigureDraw::kSkeleton;
  const test::DecodedPng skeleton_only(render_trial(source, ImageFormat::kPng, o));
  const FilmstripLayout layout(source, {200}, o.view, Camera::kFollow, o.width, o.height, true);
  const SkeletonFigure f = skeleton_figure(*source.solved, 200);
  for (const Joint j : {Joint::kLeftElbow, Joint::kRightKnee, Joint::kHead, Joint::kLeftHand}) {
    const Eigen::Vector2d p = layout.projection(0).to_pixel(f.joints[static_cast<std::size_t>(static_cast<int>(j))]);
    EXPECT_TRUE(
        test::colour_near(skeleton_only.at(static_cast<int>(p.x()), static_cast<int>(p.y())), colours::kSkeleton))
        << joint_name(j) << " at " << p.transpose();
  }
  EXPECT_EQ(count_colour(skeleton_only, colours::kMeasured), 0);
  EXPECT_GT(count_colour(skeleton_only, colours::kSkeleton), 50);
  o.draw = FigureDraw::kBoth;
  const test::DecodedPng both(render_trial(source, ImageFormat::kPng, o));
  EXPECT_GT(count_colour(both, colours::kMeasured), 50);
  EXPECT_GT(count_colour(both, colours::kSkeleton), 50);
  o.draw = FigureDraw::kMarkers;
  const test::DecodedPng markers(render_trial(source, ImageFormat::kPng, o));
  EXPECT_EQ(count_colour(markers, colours::kSkeleton), 0);
  source.solved.reset();
  o.draw = FigureDraw::kSkeleton;
  EXPECT_THROW(render_trial(source, ImageFormat::kPng, o), std::invalid_argument);
}

}  // namespace
}  // namespace motion::render
