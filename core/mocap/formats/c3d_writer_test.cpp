// The C3D writer's bytes for each processor type, and the trials it refuses.
// (Round trips through the reader are in c3d_test.cpp.)
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_test_support.h"

namespace motion {
namespace {

TEST(C3dWriterTest, ProcessorEncodingsMatchTheStandardsBytes) {
  Trial t = test::synthetic_trial({"A", "B", "C"}, 2, 100.0, 1);
  C3dWriteOptions options;
  // Header words 11-12: the frame rate 100.0. IEEE little-endian 0x42C80000:
  const std::string intel = write_c3d(t, options);
  EXPECT_EQ(intel.substr(20, 4), std::string("\x00\x00\xC8\x42", 4));
  EXPECT_EQ(intel.substr(2, 2), std::string("\x03\x00", 2));  // word 2: 3 points
  // MIPS: the same, big-endian.
  options.processor = C3dProcessor::kMips;
  const std::string mips = write_c3d(t, options);
  EXPECT_EQ(mips.substr(20, 4), std::string("\x42\xC8\x00\x00", 4));
  EXPECT_EQ(mips.substr(2, 2), std::string("\x00\x03", 2));
  // DEC: VAX F 100.0 is the word 0x43C8 then 0x0000, each little-endian;
  // integers little-endian as on Intel.
  options.processor = C3dProcessor::kDec;
  const std::string dec = write_c3d(t, options);
  EXPECT_EQ(dec.substr(20, 4), std::string("\xC8\x43\x00\x00", 4));
  EXPECT_EQ(dec.substr(2, 2), std::string("\x03\x00", 2));
  t.frame_rate_hz = 1.0;  // VAX F 1.0 = 0x4080
  EXPECT_EQ(write_c3d(t, options).substr(20, 4), std::string("\x80\x40\x00\x00", 4));
}

TEST(C3dWriterTest, RejectsTrialsItCannotWrite) {
  const Trial good = test::synthetic_trial({"LFHD", "RFHD", "C7"}, 3, 100, 1);
  EXPECT_NO_THROW(write_c3d(good));
  Trial t = good;
  t.marker_names[0] = std::string(256, 'L');
  EXPECT_THROW(write_c3d(t), std::invalid_argument);
  t = good;
  t.marker_names[0] = "L\xC3\xA9";  // not ASCII
  EXPECT_THROW(write_c3d(t), std::invalid_argument);
  t = good;
  t.at(0, 1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_c3d(t), std::invalid_argument);
  t = good;
  t.frames = 0;
  t.positions.clear();
  EXPECT_THROW(write_c3d(t), std::invalid_argument);
  C3dWriteOptions options;
  options.first_frame = 0;
  EXPECT_THROW(write_c3d(good, options), std::invalid_argument);
  // 4000 labels of 40 characters do not fit in 255 parameter blocks.
  std::vector<std::string> names;
  for (int i = 0; i < 4000; ++i) names.push_back(std::string(35, 'M') + std::to_string(10000 + i));
  EXPECT_THROW(write_c3d(Trial::empty(names, 1, 100)), std::invalid_argument);
}

}  // namespace
}  // namespace motion
