#include "render/projection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace motion::render {
namespace {

using ::testing::HasSubstr;

WorldBox box_of(Eigen::Vector3d lo, Eigen::Vector3d hi) {
  WorldBox b;
  b.add(lo);
  b.add(hi);
  return b;
}

TEST(ProjectionTest, ParsesTheFourViewsAndRejectsOthers) {
  EXPECT_EQ(parse_view("front"), View::kFront);
  EXPECT_EQ(parse_view("side"), View::kSide);
  EXPECT_EQ(parse_view("top"), View::kTop);
  EXPECT_EQ(parse_view("three-quarter"), View::kThreeQuarter);
  EXPECT_EQ(parse_view("3/4"), View::kThreeQuarter);
  for (const auto& name : view_names()) EXPECT_EQ(view_name(parse_view(name)), name);
  try {
    parse_view("back");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown view 'back'"));
    EXPECT_THAT(e.what(), HasSubstr("three-quarter"));
  }
}

TEST(ProjectionTest, FrontViewMapsXRightAndZUpByHand) {
  // 1 m x 2 m (x by z) into 100 x 200 px without margin: 100 px per metre.
  const Projection p(View::kFront, box_of({0, 5, 0}, {1, 5, 2}), {0, 0, 100, 200}, 0);
  EXPECT_DOUBLE_EQ(p.pixels_per_metre(), 100);
  const Eigen::Vector2d a = p.to_pixel({0, 5, 0}), b = p.to_pixel({1, -3, 2});  // y does not matter
  EXPECT_NEAR(a.x(), 0, 1e-9);
  EXPECT_NEAR(a.y(), 200, 1e-9);
  EXPECT_NEAR(b.x(), 100, 1e-9);
  EXPECT_NEAR(b.y(), 0, 1e-9);
  EXPECT_LT(p.depth({0, 0, 0}), p.depth({0, 1, 0}));  // looking along +y
}

TEST(ProjectionTest, SideAndTopViewsAndTheRectangleOffset) {
  const WorldBox box = box_of({0, 0, 0}, {1, 1, 1});
  const Projection side(View::kSide, box, {10, 20, 100, 100}, 0);
  EXPECT_NEAR(side.to_pixel({0.3, 1, 0.5}).x(), 110, 1e-9);  // +y is right
  EXPECT_NEAR(side.to_pixel({0.3, 0, 1}).y(), 20, 1e-9);     // +z is up
  const Projection top(View::kTop, box, {0, 0, 100, 100}, 0);
  EXPECT_NEAR(top.to_pixel({1, 0, 0.7}).x(), 100, 1e-9);  // +x is right
  EXPECT_NEAR(top.to_pixel({1, 1, 0.7}).y(), 0, 1e-9);    // +y is up
  EXPECT_NEAR(top.to_pixel({1, 0, 0.2}).y(), 100, 1e-9);
}

TEST(ProjectionTest, ThreeQuarterAxesAreOrthonormalAndLookDown) {
  const ViewAxes a = view_axes(View::kThreeQuarter);
  EXPECT_NEAR(a.right.norm(), 1, 1e-12);
  EXPECT_NEAR(a.up.norm(), 1, 1e-12);
  EXPECT_NEAR(a.right.dot(a.up), 0, 1e-12);
  EXPECT_NEAR(a.right.dot(a.forward), 0, 1e-12);
  EXPECT_GT(a.up.z(), 0);
  EXPECT_LT(a.forward.z(), 0);
  for (const View v : {View::kFront, View::kSide, View::kTop, View::kThreeQuarter}) {
    const ViewAxes x = view_axes(v);
    EXPECT_NEAR((x.up.cross(x.right) - x.forward).norm(), 0, 1e-12) << view_name(v);
  }
}

TEST(ProjectionTest, KeepsTheAspectAndCentresAThinBox) {
  // A single point gets min_extent_m: 0.5 m across 100 px.
  const Projection p(View::kFront, box_of({1, 1, 1}, {1, 1, 1}), {0, 0, 100, 300}, 0);
  EXPECT_DOUBLE_EQ(p.pixels_per_metre(), 200);
  EXPECT_NEAR(p.to_pixel({1, 1, 1}).x(), 50, 1e-9);
  EXPECT_NEAR(p.to_pixel({1, 1, 1}).y(), 150, 1e-9);
}

TEST(ProjectionTest, RejectsNothingToDrawAndNoRoom) {
  EXPECT_THROW(Projection(View::kFront, WorldBox{}, {0, 0, 10, 10}), std::invalid_argument);
  EXPECT_THROW(Projection(View::kFront, box_of({0, 0, 0}, {1, 1, 1}), {0, 0, 10, 10}, 5), std::invalid_argument);
  EXPECT_THROW(Projection(View::kFront, 0, 0, 0, {0, 0, 10, 10}), std::invalid_argument);
  WorldBox b;
  b.add(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_TRUE(b.empty());
}

}  // namespace
}  // namespace motion::render
