// The simulated corpus: the study's design and labels, 53 trials without C7,
// the strategy counts of Table 4.1, determinism, and the dataset folder.
#include "core/sim/corpus.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

#include "core/mocap/dataset/dataset.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/label_vocabulary.h"

namespace motion::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimCorpusTest, DesignLabelsAndMissingC7) {
  const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  ASSERT_EQ(plan.trials.size(), 858u);
  ASSERT_EQ(plan.participants.size(), 13u);
  int missing = 0;
  std::set<std::string> ids;
  std::map<std::string, int> per_participant, per_weight, per_size, per_balance, per_orientation;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const TrialCondition& c = plan.trials[i];
    missing += c.c7_missing ? 1 : 0;
    const TrialLabels l = c.labels(plan.participant_of(c).id);
    EXPECT_TRUE(is_one_of(l.size, size_labels()));
    EXPECT_TRUE(is_one_of(l.weight, weight_labels()));
    EXPECT_TRUE(is_one_of(l.balance, balance_labels()));
    EXPECT_TRUE(is_one_of(l.orientation, orientation_labels()));
    EXPECT_TRUE(is_one_of(l.strategy, strategy_labels()));
    EXPECT_FALSE(l.size == "XL" && l.weight == "heavy");
    ids.insert(plan.trial_id(i));
    ++per_participant[l.participant];
    ++per_weight[l.weight];
    ++per_size[l.size];
    ++per_balance[l.balance];
    ++per_orientation[l.orientation];
  }
  EXPECT_EQ(missing, 53);
  EXPECT_EQ(ids.size(), 858u);  // every cell once
  EXPECT_EQ(*ids.begin(), "P01_L_heavier_balanced_facing");
  EXPECT_TRUE(ids.count("P13_XL_heaviest_unbalanced_right"));
  for (const auto& [p, n] : per_participant) EXPECT_EQ(n, 66) << p;
  EXPECT_EQ(per_weight["heavy"], 13 * 3 * 2 * 3);  // S M L
  EXPECT_EQ(per_weight["heaviest"], 13 * 4 * 2 * 3);
  EXPECT_EQ(per_size["XL"], 13 * 2 * 2 * 3);
  EXPECT_EQ(per_balance["balanced"], 429);
  EXPECT_EQ(per_orientation["left"], 286);

  // Another seed drops other trials; the same seed the same ones.
  SimulatorConfig other;
  other.seed = 7;
  const CorpusPlan b = plan_corpus(other), a = plan_corpus(SimulatorConfig{});
  int same = 0;
  for (std::size_t i = 0; i < 858; ++i) {
    EXPECT_EQ(a.trials[i].c7_missing, plan.trials[i].c7_missing);
    same += (b.trials[i].c7_missing && plan.trials[i].c7_missing) ? 1 : 0;
  }
  EXPECT_LT(same, 20);
}

TEST(SimCorpusTest, StrategyCountsMatchTheStudy) {
  // The study counted annotated labels: the annotated counts are near its
  // counts, the performed ones what the assignment drew.
  const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  std::array<int, kStrategyCount> performed{};
  for (const TrialCondition& c : plan.trials)
    if (!c.c7_missing) ++performed[static_cast<std::size_t>(c.strategy)];
  EXPECT_EQ(performed, plan.strategies.counts);
  const std::array<int, kStrategyCount> counts = plan.annotated_counts;
  EXPECT_EQ(counts, annotated_strategy_counts(plan));
  const auto& study = study_strategy_counts();
  for (std::size_t s = 0; s < counts.size(); ++s) {
    if (study[s] < 30) {
      EXPECT_LT(counts[s], 30) << strategy_label(static_cast<Strategy>(s));  // rare ones stay rare
      continue;
    }
    EXPECT_NEAR(counts[s], study[s], 0.20 * study[s]) << strategy_label(static_cast<Strategy>(s));
  }
  // The recalibration (to the study's counts corrected for annotation) stays
  // near the tuned intercepts.
  for (std::size_t s = 0; s < counts.size(); ++s)
    EXPECT_NEAR(plan.strategies.model.intercept[s], default_strategy_model().intercept[s], 2.5);
}

TEST(SimCorpusTest, StrategyCountsHoldForOtherSeedsToo) {
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SimulatorConfig config;
    config.seed = seed;
    const CorpusPlan plan = plan_corpus(config);
    const auto& study = study_strategy_counts();
    for (std::size_t s = 0; s < study.size(); ++s) {
      if (study[s] >= 30) {
        EXPECT_NEAR(plan.annotated_counts[s], study[s], 0.20 * study[s]) << seed << " " << s;
      }
    }
  }
}

TEST(SimCorpusTest, SmallerCorporaScaleTheDesign) {
  SimulatorConfig config;
  config.participants = 2;
  const CorpusPlan plan = plan_corpus(config);
  EXPECT_EQ(plan.trials.size(), 132u);
  int missing = 0;
  for (const TrialCondition& c : plan.trials) missing += c.c7_missing ? 1 : 0;
  EXPECT_EQ(missing, 8);  // round(53 * 132 / 858)
  config.missing_c7_trials = 0;
  for (const TrialCondition& c : plan_corpus(config).trials) EXPECT_FALSE(c.c7_missing);
  config.participants = 0;
  EXPECT_THROW(plan_corpus(config), std::invalid_argument);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SimCorpusTest, DeterministicPerSeed) {
  SimulatorConfig config;
  config.participants = 2;
  const CorpusPlan a = plan_corpus(config), b = plan_corpus(config);
  config.seed += 1;
  const CorpusPlan c = plan_corpus(config);
  for (std::size_t i : {0u, 17u, 100u}) {
    const Trial ta = simulate_corpus_trial(a, i), tb = simulate_corpus_trial(b, i), tc = simulate_corpus_trial(c, i);
    EXPECT_TRUE(same_bits(ta.positions, tb.positions)) << i;
    EXPECT_EQ(ta.labels, tb.labels);
    EXPECT_FALSE(ta.positions.size() == tc.positions.size() && same_bits(ta.positions, tc.positions)) << i;
  }
  EXPECT_NE(a.participants[0].body.stature, c.participants[0].body.stature);
  // Participant 1 of a 2-person corpus is participant 1 of the 13-person one.
  const CorpusPlan full = plan_corpus(SimulatorConfig{});
  EXPECT_EQ(full.participants[1].body.stature, a.participants[1].body.stature);
}

TEST(SimCorpusTest, SimulateCorpusIsIndependentOfThreads) {
  SimulatorConfig config;
  config.participants = 1;
  config.rate_hz = 10.0;  // a light corpus; any rate is carried through
  config.trial_limit = 12;
  config.threads = 1;
  std::size_t calls = 0, last_done = 0;
  const auto one = simulate_corpus(config, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 12u);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
  });
  EXPECT_EQ(calls, 12u);
  config.threads = 2;
  const auto two = simulate_corpus(config);
  ASSERT_EQ(one.size(), 12u);
  ASSERT_EQ(two.size(), 12u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(same_bits(one[i].trial.positions, two[i].trial.positions)) << i;
    EXPECT_EQ(one[i].trial.id, two[i].trial.id);
    EXPECT_EQ(one[i].condition.strategy, two[i].condition.strategy);
    EXPECT_DOUBLE_EQ(one[i].trial.frame_rate_hz, 10.0);
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SimCorpusTest, WritesADatasetFolder) {
  const fs::path root = fs::temp_directory_path() / ("motion_sim_corpus_test_" + std::to_string(::getpid()));
  fs::remove_all(root);
  SimulatorConfig config;
  config.participants = 1;
  config.rate_hz = 10.0;
  config.trial_limit = 10;
  config.threads = 2;
  config.missing_c7_trials = 30;  // so that some of the first ten lack C7
  write_corpus((root / "a").string(), config);
  config.threads = 1;
  write_corpus((root / "b").string(), config);

  // Byte-identical whatever the thread count.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(root / "a")) {
    ++files;
    EXPECT_EQ(slurp(e.path()), slurp(root / "b" / e.path().filename())) << e.path();
  }
  EXPECT_EQ(files, 11u);  // 10 trials + manifest.csv

  const CorpusPlan plan = plan_corpus(config);
  const Dataset data = Dataset::open((root / "a").string());
  ASSERT_EQ(data.size(), 10u);
  int without_c7 = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const DatasetEntry& e = data.entries()[i];
    EXPECT_EQ(e.trial_id, plan.trial_id(i));
    EXPECT_EQ(e.file, e.trial_id + ".csv");
    // Round trip of the file: millimetres with 3 decimals.
    const Trial back = data.load(i);
    const Trial original = simulate_corpus_trial(plan, i);
    EXPECT_EQ(e.labels, original.labels);  // the annotated strategy (annotation.h)
    TrialLabels performed = original.labels;
    performed.strategy = plan.trials[i].labels("P01").strategy;
    EXPECT_EQ(performed, plan.trials[i].labels("P01"));
    ASSERT_EQ(back.frames, original.frames);
    ASSERT_EQ(back.markers(), 16);
    EXPECT_DOUBLE_EQ(back.frame_rate_hz, 10.0);
    for (std::size_t k = 0; k < original.positions.size(); ++k) {
      if (std::isnan(original.positions[k])) {
        EXPECT_TRUE(std::isnan(back.positions[k]));
      } else {
        ASSERT_NEAR(back.positions[k], original.positions[k], 1e-6);
      }
    }
    if (plan.trials[i].c7_missing) {
      ++without_c7;
      for (int64_t f = 0; f < back.frames; ++f) EXPECT_FALSE(back.present(f, 4));
    }
  }
  int expected_without_c7 = 0;
  for (std::size_t i = 0; i < 10; ++i) expected_without_c7 += plan.trials[i].c7_missing ? 1 : 0;
  EXPECT_EQ(without_c7, expected_without_c7);
  EXPECT_GE(without_c7, 1);
  const std::string head = slurp(root / "a" / (plan.trial_id(0) + ".csv")).substr(0, 200);
  EXPECT_NE(head.find("P01:LFHD"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace
}  // namespace motion::sim
