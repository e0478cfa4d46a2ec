// The names the C3D reader gives its points: trimming, subject prefixes,
// index names for empty and missing labels, suffixes for duplicates.
#include "core/mocap/formats/c3d_labels.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace motion::c3d {
namespace {

std::vector<StoredLabel> stored(const std::vector<std::string>& texts) {
  std::vector<StoredLabel> out;
  for (std::size_t i = 0; i < texts.size(); ++i) out.push_back({texts[i], 1000 + 8 * i});
  return out;
}

TEST(C3dLabelsTest, LabelsAreTrimmedAndStrippedOfTheSubject) {
  std::vector<std::string> warnings;
  EXPECT_EQ(point_names(stored({"LFHD    ", std::string(" Sub:C7\0\0", 9), "Point    1"}), 3, warnings),
            (std::vector<std::string>{"LFHD", "C7", "Point    1"}));
  EXPECT_TRUE(warnings.empty());
  // Labels beyond the point count are not read.
  EXPECT_EQ(point_names(stored({"A", "B", "C"}), 2, warnings), (std::vector<std::string>{"A", "B"}));
  EXPECT_TRUE(warnings.empty());
}

TEST(C3dLabelsTest, AnEmptyLabelIsNamedByItsIndex) {
  std::vector<std::string> warnings;
  EXPECT_EQ(point_names(stored({"A", "    ", "Sub:"}), 3, warnings),
            (std::vector<std::string>{"A", "point2", "point3"}));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "byte 1008: the label of point 2 is empty; it is named 'point2'");
  EXPECT_EQ(warnings[1], "byte 1016: the label of point 3 is empty; it is named 'point3'");
}

TEST(C3dLabelsTest, PointsWithoutALabelAreNamedByTheirIndex) {
  std::vector<std::string> warnings;
  EXPECT_EQ(point_names(stored({"A"}), 3, warnings), (std::vector<std::string>{"A", "point2", "point3"}));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 point labels for 3 points; points 2 to 3 are named by their index"), std::string::npos)
      << warnings[0];
}

TEST(C3dLabelsTest, ADuplicateKeepsItsPlaceWithTheNextFreeSuffix) {
  std::vector<std::string> warnings;
  // The second RKNE would be RKNE_2, but a later point has that label.
  EXPECT_EQ(point_names(stored({"RKNE", "RKNE", "P:RKNE", "RKNE_2", "RKNE_2"}), 5, warnings),
            (std::vector<std::string>{"RKNE", "RKNE_3", "RKNE_4", "RKNE_2", "RKNE_2_2"}));
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], "byte 1008: points 1 and 2 share the label 'RKNE'; point 2 is named 'RKNE_3'");
  EXPECT_EQ(warnings[1], "byte 1016: points 1 and 3 share the label 'RKNE'; point 3 is named 'RKNE_4'");
  EXPECT_EQ(warnings[2], "byte 1032: points 4 and 5 share the label 'RKNE_2'; point 5 is named 'RKNE_2_2'");
}

TEST(C3dLabelsTest, AnIndexNameTakenByALabelIsSuffixedToo) {
  std::vector<std::string> warnings;
  EXPECT_EQ(point_names(stored({"", "point1"}), 2, warnings), (std::vector<std::string>{"point1", "point1_2"}));
  EXPECT_EQ(warnings.size(), 2u);
}

TEST(C3dLabelsTest, NoPointsNoNames) {
  std::vector<std::string> warnings;
  EXPECT_TRUE(point_names({}, 0, warnings).empty());
  EXPECT_TRUE(warnings.empty());
}

}  // namespace
}  // namespace motion::c3d
