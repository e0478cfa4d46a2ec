#include "core/io/comma_list.h"

#include <gtest/gtest.h>

namespace motion {
namespace {

using List = std::vector<std::string>;

TEST(CommaListTest, JoinWithAnySeparator) {
  EXPECT_EQ(join_list({}), "");
  EXPECT_EQ(join_list({"heavy"}), "heavy");
  EXPECT_EQ(join_list({"heavy", "heavier", "heaviest"}), "heavy,heavier,heaviest");
  EXPECT_EQ(join_list({"a", "b"}, ", "), "a, b");
}

TEST(CommaListTest, SplitKeepsOrSkipsEmptyItems) {
  EXPECT_EQ(split_commas(""), List{});
  EXPECT_EQ(split_commas("P03,P05,P08"), (List{"P03", "P05", "P08"}));
  EXPECT_EQ(split_commas("a,,b,"), (List{"a", "", "b", ""}));
  EXPECT_EQ(split_commas(",weight,,balance,", EmptyItems::kSkip), (List{"weight", "balance"}));
  EXPECT_EQ(split_commas(",,", EmptyItems::kSkip), List{});
}

TEST(CommaListTest, MetadataRoundTrips) {
  for (const List& l : {List{"x"}, List{"heavy", "heavier"}, List{"a", "", "c"}}) {
    EXPECT_EQ(split_commas(join_list(l)), l);
  }
}

}  // namespace
}  // namespace motion
