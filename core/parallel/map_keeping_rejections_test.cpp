#include "core/parallel/map_keeping_rejections.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace motion {
namespace {

struct Item {
  std::string id;
  int value;
};

TEST(MapKeepingRejectionsTest, KeepsOrderAndNamesTheRejected) {
  std::vector<Item> items;
  for (int i = 0; i < 50; ++i) items.push_back({"T" + std::to_string(i), i});
  for (int threads : {1, 2, 4}) {
    set_num_threads(threads);
    std::size_t calls = 0, last_done = 0;
    const auto r = map_keeping_rejections<int>(
        items,
        [](const Item& it) {
          if (it.value % 7 == 3) throw std::invalid_argument("value " + std::to_string(it.value) + " is bad");
          return it.value * 10;
        },
        [&](std::size_t done, std::size_t total) {
          ++calls;
          EXPECT_EQ(total, 50u);
          EXPECT_EQ(done, last_done + 1);  // one call at a time, counting up
          last_done = done;
        });
    EXPECT_EQ(calls, 50u);
    ASSERT_EQ(r.rejected.size(), 7u);  // 3, 10, ..., 45
    EXPECT_EQ(r.rejected.front(), "T3: value 3 is bad");
    EXPECT_EQ(r.rejected.back(), "T45: value 45 is bad");
    ASSERT_EQ(r.kept.size(), 43u);
    EXPECT_EQ(r.kept[0], 0);
    EXPECT_EQ(r.kept[3], 40);  // 3 was rejected
  }
  set_num_threads(2);
}

TEST(MapKeepingRejectionsTest, EmptyInput) {
  const auto r = map_keeping_rejections<int>(std::vector<Item>{}, [](const Item& it) { return it.value; });
  EXPECT_TRUE(r.kept.empty());
  EXPECT_TRUE(r.rejected.empty());
}

}  // namespace
}  // namespace motion
