#include "core/io/utc_time.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace motion {
namespace {

TEST(UtcTimeTest, IsoEightSixZeroOneInUtc) {
  EXPECT_THAT(now_utc(),
              ::testing::MatchesRegex("20[0-9][0-9]-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z"));
  EXPECT_THAT(compact_utc_time(),
              ::testing::MatchesRegex("20[0-9][0-9][01][0-9][0-3][0-9]T[0-2][0-9][0-5][0-9][0-6][0-9]Z"));
}

}  // namespace
}  // namespace motion
