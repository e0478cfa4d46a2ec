// Animation files by extension: .bvh and .glb are written from a trial with
// subject-prefixed marker names; other names and trials without the body
// markers are refused with a message naming the problem.
#include "core/export/animation_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "core/export/export_test_support.h"
#include "core/mocap/trial_test_support.h"

namespace motion {
namespace {

TEST(AnimationFileTest, FormatsByExtensionInAnyCase) {
  EXPECT_EQ(animation_format_of("a/b.bvh"), AnimationFormat::kBvh);
  EXPECT_EQ(animation_format_of("B.GLB"), AnimationFormat::kGlb);
  EXPECT_EQ(animation_format_of("b.gltf"), std::nullopt);
  EXPECT_EQ(animation_format_of("bvh"), std::nullopt);
  EXPECT_STREQ(animation_format_name(AnimationFormat::kGlb), "glTF binary");
}

TEST(AnimationFileTest, WritesBothFormatsFromSubjectPrefixedMarkers) {
  Trial trial = test::simulated_study_trial();
  for (std::string& name : trial.marker_names) name = "P07:" + name;
  test::TempDir dir;
  for (const std::string name : {"motion.bvh", "motion.glb"}) {
    const AnimationFileWrite w = write_animation_file(dir.file(name), trial);
    EXPECT_TRUE(w.mapping.missing.empty());
    EXPECT_EQ(w.rig.frames, trial.frames);
    EXPECT_DOUBLE_EQ(w.rig.frame_rate_hz, trial.frame_rate_hz);
    EXPECT_GT(std::filesystem::file_size(dir.file(name)), 1000u);
  }
  EXPECT_EQ(test::read_text_file(dir.file("motion.bvh")).rfind("HIERARCHY\nROOT pelvis\n", 0), 0u);
  EXPECT_EQ(test::read_text_file(dir.file("motion.glb")).substr(0, 4), "glTF");
}

TEST(AnimationFileTest, RefusesOtherExtensionsAndTrialsWithoutBodyMarkers) {
  test::TempDir dir;
  const Trial trial = test::simulated_study_trial();
  EXPECT_THROW(write_animation_file(dir.file("motion.fbx"), trial), std::invalid_argument);
  Trial no_head = trial;
  for (std::string& name : no_head.marker_names)
    if (name == "LFHD") name = "XXXX";
  try {
    write_animation_file(dir.file("motion.bvh"), no_head);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LFHD"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("motion.bvh")));
}

}  // namespace
}  // namespace motion
