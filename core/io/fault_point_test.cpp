// Fault points: MOTION_FAULT_POINT kills the process at the named point's N-th hit, and only there.
#include "core/io/fault_point.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <cstdio>

namespace motion {
namespace {

TEST(FaultPointTest, ParsesTheNameAndTheHit) {
  EXPECT_EQ(parse_fault_point_setting("publish.renamed").name, "publish.renamed");
  EXPECT_EQ(parse_fault_point_setting("publish.renamed").hit, 1);
  const FaultPointSetting third = parse_fault_point_setting("atomic-file.synced:3");
  EXPECT_EQ(third.name, "atomic-file.synced");
  EXPECT_EQ(third.hit, 3);
  for (const char* bad : {"a:0", "a:x", "a:", "a:-1", "a:2x"}) {
    EXPECT_THROW(parse_fault_point_setting(bad), std::invalid_argument) << bad;
  }
}

TEST(FaultPointTest, WithoutTheVariableNothingHappens) {
  ::unsetenv("MOTION_FAULT_POINT");
  fault_point("publish.renamed");
  SUCCEED();
}

void reach(const char* setting, const char* name, int times) {
  ::setenv("MOTION_FAULT_POINT", setting, 1);
  for (int i = 0; i < times; ++i) fault_point(name);
  ::unsetenv("MOTION_FAULT_POINT");
  std::fprintf(stderr, "survived\n");
  std::exit(0);
}

TEST(FaultPointDeathTest, KillsAtTheNamedPointsNthHitOnly) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(reach("publish.renamed", "publish.renamed", 1), testing::KilledBySignal(SIGKILL), "fault point");
  EXPECT_EXIT(reach("publish.renamed:3", "publish.renamed", 3), testing::KilledBySignal(SIGKILL), "hit 3");
  EXPECT_EXIT(reach("publish.renamed:3", "publish.renamed", 2), testing::ExitedWithCode(0), "survived");
  EXPECT_EXIT(reach("publish.renamed", "publish.staging-created", 5), testing::ExitedWithCode(0), "survived");
}

}  // namespace
}  // namespace motion
