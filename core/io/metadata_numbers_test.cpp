// Metadata numbers round-trip exactly; a bad number or a missing key is an error naming the key.
#include "core/io/metadata_numbers.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace motion {
namespace {

TEST(MetadataNumbersTest, RoundTripExactlyAndNameTheKeyOfABadOne) {
  for (double v : {0.1, -2.5e-17, 1.0 / 3.0, 12345678.9}) {
    EXPECT_EQ(parse_metadata_number(metadata_number_text(v), "k"), v);
  }
  EXPECT_EQ(metadata_number_text(0.25), "0.25");
  EXPECT_EQ(metadata_number_list({0.25, -3, 1e-07}), "0.25,-3,1e-07");
  EXPECT_EQ(metadata_number_list({}), "");
  try {
    parse_metadata_number("1.5x", "duration.sigma");
    FAIL() << "1.5x was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "metadata 'duration.sigma': '1.5x' is not a number");
  }
  EXPECT_THROW(parse_metadata_number("", "k"), std::invalid_argument);
  const std::map<std::string, std::string> m = {{"a", "1"}};
  EXPECT_EQ(required_metadata(m, "a"), "1");
  EXPECT_THROW(
      {
        try {
          required_metadata(m, "b");
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "metadata 'b' is missing");
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace motion
