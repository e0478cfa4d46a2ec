// The study's splits (report 5.3, 5.5): validation sizes 50 / 100 / 100,
// stratified weight split, leave-participants-out, majority down-sampling;
// sizes, disjointness, determinism, balance.
#include "core/mocap/dataset/splits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/mocap/naming/label_vocabulary.h"

namespace motion {
namespace {

// The study's full design: 13 participants x 22 object conditions x 3
// orientations = 858 trials, strategies assigned round-robin-ish.
std::vector<TrialLabels> study_design() {
  std::vector<TrialLabels> v;
  int k = 0;
  for (int p = 1; p <= 13; ++p)
    for (const auto& size : size_labels())
      for (const auto& weight : weight_labels()) {
        if (size == "XL" && weight == "heavy") continue;
        for (const auto& balance : balance_labels())
          for (const auto& orientation : orientation_labels()) {
            TrialLabels l;
            l.participant = (p < 10 ? "P0" : "P") + std::to_string(p);
            l.size = size;
            l.weight = weight;
            l.balance = balance;
            l.orientation = orientation;
            l.strategy = strategy_labels()[static_cast<std::size_t>((k++ * 7) % 9)];
            v.push_back(l);
          }
      }
  return v;
}

std::vector<std::size_t> iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

void expect_partition(const Split& s, const std::vector<std::size_t>& indices) {
  std::vector<std::size_t> all = s.train;
  all.insert(all.end(), s.validation.begin(), s.validation.end());
  std::sort(all.begin(), all.end());
  std::vector<std::size_t> expected = indices;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(all, expected);  // disjoint and complete
  EXPECT_TRUE(std::is_sorted(s.train.begin(), s.train.end()));
  EXPECT_TRUE(std::is_sorted(s.validation.begin(), s.validation.end()));
}

TEST(SplitsTest, StudyValidationSizesAndTaskClasses) {
  EXPECT_EQ(study_validation_size(Task::kWeight), 50u);
  EXPECT_EQ(study_validation_size(Task::kBalance), 100u);
  EXPECT_EQ(study_validation_size(Task::kStrategy), 100u);
  EXPECT_EQ(task_classes(Task::kStrategy), (std::vector<std::string>{"A", "B", "C", "D", "G"}));
  TrialLabels l;
  l.weight = "heavier";
  l.balance = "unbalanced";
  l.strategy = "E";
  EXPECT_EQ(task_class_index(Task::kWeight, l), -1);
  EXPECT_EQ(task_class_index(Task::kBalance, l), 1);
  EXPECT_EQ(task_class_index(Task::kStrategy, l), -1);
  l.strategy = "G";
  EXPECT_EQ(task_class_index(Task::kStrategy, l), 4);
  EXPECT_EQ(task_label(Task::kStrategy, l), "G");
  const auto design = study_design();
  ASSERT_EQ(design.size(), 858u);
  EXPECT_EQ(task_indices(Task::kBalance, design).size(), 858u);
  EXPECT_EQ(task_indices(Task::kWeight, design).size(), 13u * 3 * 6 + 13u * 4 * 6);  // heavy + heaviest
}

TEST(SplitsTest, RandomValidationSplitSizesDeterminismAndSeeds) {
  const std::vector<std::size_t> idx = iota(805);
  const Split a = random_validation_split(idx, 100, 1);
  EXPECT_EQ(a.validation.size(), 100u);
  EXPECT_EQ(a.train.size(), 705u);
  expect_partition(a, idx);
  const Split b = random_validation_split(idx, 100, 1);
  EXPECT_EQ(a.validation, b.validation);
  EXPECT_NE(a.validation, random_validation_split(idx, 100, 2).validation);
  // The input order does not matter, only the set.
  std::vector<std::size_t> reversed(idx.rbegin(), idx.rend());
  EXPECT_EQ(random_validation_split(reversed, 100, 1).validation, a.validation);
  // A subset of indices: only those are used.
  const std::vector<std::size_t> odd = {1, 3, 5, 7, 9, 11};
  const Split s = random_validation_split(odd, 2, 9);
  expect_partition(s, odd);
  EXPECT_THROW(random_validation_split(odd, 7, 1), std::invalid_argument);
  EXPECT_THROW(random_validation_split({1, 1, 2}, 1, 1), std::invalid_argument);
}

TEST(SplitsTest, StratifiedSplitKeepsClassProportions) {
  std::vector<std::string> labels;
  for (int i = 0; i < 218; ++i) labels.push_back("heavy");
  for (int i = 0; i < 218; ++i) labels.push_back("heaviest");
  const Split s = stratified_validation_split(labels, iota(436), 50, 4);
  expect_partition(s, iota(436));
  std::map<std::string, int> count;
  for (std::size_t i : s.validation) ++count[labels[i]];
  EXPECT_EQ(count["heavy"], 25);
  EXPECT_EQ(count["heaviest"], 25);
  EXPECT_EQ(stratified_validation_split(labels, iota(436), 50, 4).validation, s.validation);
  EXPECT_NE(stratified_validation_split(labels, iota(436), 50, 5).validation, s.validation);

  // 3:1 classes, 10 drawn: 7.5 / 2.5 -> largest remainder, ties to the first class in sorted order.
  std::vector<std::string> uneven(40, "b");
  std::fill(uneven.begin(), uneven.begin() + 10, "a");
  const Split u = stratified_validation_split(uneven, iota(40), 10, 1);
  int a = 0;
  for (std::size_t i : u.validation) a += uneven[i] == "a";
  EXPECT_EQ(u.validation.size(), 10u);
  EXPECT_EQ(a, 3);
}

TEST(SplitsTest, LeaveParticipantsOut) {
  const auto design = study_design();
  std::vector<std::string> participants;
  for (const auto& l : design) participants.push_back(l.participant);
  const std::vector<std::size_t> idx = iota(design.size());

  const Split explicit_split = leave_participants_out(participants, idx, {"P03", "P11"});
  expect_partition(explicit_split, idx);
  EXPECT_EQ(explicit_split.validation.size(), 2u * 66);
  for (std::size_t i : explicit_split.validation) EXPECT_TRUE(participants[i] == "P03" || participants[i] == "P11");
  for (std::size_t i : explicit_split.train) EXPECT_TRUE(participants[i] != "P03" && participants[i] != "P11");
  EXPECT_THROW(leave_participants_out(participants, idx, {"P99"}), std::invalid_argument);

  std::vector<std::string> chosen, again, other;
  const Split k = leave_participants_out(participants, idx, 3, 77, &chosen);
  ASSERT_EQ(chosen.size(), 3u);
  EXPECT_EQ(std::set<std::string>(chosen.begin(), chosen.end()).size(), 3u);
  EXPECT_EQ(k.validation.size(), 3u * 66);
  expect_partition(k, idx);
  EXPECT_EQ(leave_participants_out(participants, idx, 3, 77, &again).validation, k.validation);
  EXPECT_EQ(again, chosen);
  bool differs = false;
  for (uint64_t seed = 78; seed < 83 && !differs; ++seed) {
    leave_participants_out(participants, idx, 3, seed, &other);
    differs = other != chosen;
  }
  EXPECT_TRUE(differs);
  EXPECT_THROW(leave_participants_out(participants, idx, 14, 1), std::invalid_argument);
}

TEST(SplitsTest, DownsampleMajorityBalancesTheClasses) {
  std::vector<std::string> labels;
  for (int i = 0; i < 300; ++i) labels.push_back(i % 3 == 0 ? "heavy" : "heaviest");  // 100 vs 200
  const std::vector<std::size_t> idx = iota(labels.size());
  const std::vector<std::size_t> kept = downsample_majority(labels, idx, 3);
  std::map<std::string, int> count;
  for (std::size_t i : kept) ++count[labels[i]];
  EXPECT_EQ(count["heavy"], 100);
  EXPECT_EQ(count["heaviest"], 100);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(std::set<std::size_t>(kept.begin(), kept.end()).size(), kept.size());
  for (std::size_t i = 0; i < labels.size(); i += 3) EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), i));
  EXPECT_EQ(downsample_majority(labels, idx, 3), kept);
  EXPECT_NE(downsample_majority(labels, idx, 4), kept);
}

TEST(SplitsTest, StudySplitsFollowTheReport) {
  const auto design = study_design();
  const Split w = study_split(Task::kWeight, design, 1);
  EXPECT_EQ(w.validation.size(), 50u);
  std::map<std::string, int> train, val;
  for (std::size_t i : w.train) ++train[design[i].weight];
  for (std::size_t i : w.validation) ++val[design[i].weight];
  EXPECT_EQ(val["heavy"], 25);
  EXPECT_EQ(val["heaviest"], 25);
  EXPECT_EQ(train["heavy"], train["heaviest"]);
  EXPECT_EQ(train.size(), 2u);                                       // no heavier
  EXPECT_EQ(w.train.size() + w.validation.size(), 2u * 13 * 3 * 6);  // heavy count, twice

  const Split b = study_split(Task::kBalance, design, 1);
  EXPECT_EQ(b.validation.size(), 100u);
  EXPECT_EQ(b.train.size(), 758u);
  const Split s = study_split(Task::kStrategy, design, 1);
  EXPECT_EQ(s.validation.size(), 100u);
  for (std::size_t i : s.train) EXPECT_GE(task_class_index(Task::kStrategy, design[i]), 0);
  EXPECT_EQ(study_split(Task::kStrategy, design, 1).validation, s.validation);
}

}  // namespace
}  // namespace motion
