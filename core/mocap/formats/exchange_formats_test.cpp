// Exchange formats: simulated and generated motions exported as Vicon CSV,
// C3D and JSON read back through the project's own readers with the same
// names, sizes, gaps, labels and values (JSON bit for bit; CSV and C3D to
// their stored precision), and a read-back trial written again reads back
// the same (CSV and JSON: the same bytes; each format is a fixed point after
// one write).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_file.h"
#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/markers.h"
#include "core/sim/corpus.h"
#include "tests/support/generator_fixtures.h"

namespace motion {
namespace {

// One trial of the simulated study corpus (the first of the design; labels set).
Trial simulated_trial() {
  sim::SimulatorConfig config;
  config.participants = 1;
  config.trial_limit = 1;
  config.threads = 1;
  const sim::CorpusPlan plan = sim::plan_corpus(config);
  Trial t = simulate_corpus_trial(plan, 0);
  return t;
}

// Motions of a real generator bundle (tests/support/generator_fixtures.h):
// seeded, untrained networks fitted to a few synthetic carries, so the output
// is in metres, as the shipped model's is.
const GeneratorModel& generator() {
  static const GeneratorModel model = testing_support::untrained_generator_model(GanVariant::kWganGp, 5, 1);
  return model;
}

Trial generated_trial(double output_rate_hz) {
  const ConditionLabels labels = {{"weight", "heavier"}, {"balance", "unbalanced"}};
  GeneratedMotion g = generator().generate(labels, 11, 1, output_rate_hz).at(0);
  Trial t = g.trial;
  t.labels.weight = "heavier";
  t.labels.balance = "unbalanced";
  return t;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) != std::isnan(b[i])) return false;
    if (!std::isnan(a[i]) && std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  }
  return true;
}

struct Case {
  const char* name;
  Trial trial;
};

std::vector<Case> cases() {
  return {{"simulated", simulated_trial()}, {"generated", generated_trial(0)}, {"generated_60hz", generated_trial(60)}};
}

TEST(ExchangeFormatsTest, MotionsAreWhatTheyClaimToBe) {
  const std::vector<Case> all = cases();
  const std::vector<std::string> canonical(kMarkerNames.begin(), kMarkerNames.end());
  for (const Case& c : all) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(c.trial.marker_names, canonical);
    EXPECT_GT(c.trial.frames, 1);
    int64_t present = 0;
    for (int64_t f = 0; f < c.trial.frames; ++f)
      for (int64_t m = 0; m < c.trial.markers(); ++m) present += c.trial.present(f, m) ? 1 : 0;
    EXPECT_GT(present, c.trial.frames * 10);
  }
  EXPECT_EQ(all[1].trial.frames, 32);  // the generator's native length
  EXPECT_FALSE(all[0].trial.labels.participant.empty());
}

TEST(ExchangeFormatsTest, JsonRoundTripIsBitExact) {
  test::TempDir dir;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file(std::string(c.name) + ".json");
    write_trial_json_file(path, c.trial);
    const Trial back = read_trial_file(path);
    EXPECT_EQ(back.id, c.name);
    EXPECT_EQ(back.marker_names, c.trial.marker_names);
    EXPECT_EQ(back.frames, c.trial.frames);
    EXPECT_EQ(back.frame_rate_hz, c.trial.frame_rate_hz);
    EXPECT_EQ(back.labels, c.trial.labels);
    EXPECT_TRUE(bitwise_equal(back.positions, c.trial.positions));
    EXPECT_TRUE(write_trial_json(back) == test::read_text_file(path)) << "the rewritten JSON differs";
  }
}

TEST(ExchangeFormatsTest, ViconCsvRoundTripKeepsTheWrittenPrecisionAndIsAFixedPoint) {
  test::TempDir dir;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file(std::string(c.name) + ".csv");
    write_vicon_csv_file(path, c.trial);  // millimetres, 5 decimals: 10 nm
    const Trial back = read_trial_file(path);
    EXPECT_EQ(back.id, c.name);
    EXPECT_EQ(back.frame_rate_hz, c.trial.frame_rate_hz);  // the rate is written exactly
    EXPECT_TRUE(test::trials_close(back, c.trial, 0.5e-8 + 1e-12));
    const std::string again = dir.file(std::string(c.name) + "_again.csv");
    write_vicon_csv_file(again, back);
    EXPECT_TRUE(test::read_text_file(again) == test::read_text_file(path)) << "the rewritten CSV differs";
    // In metres with 15 decimals the values come back to within 1e-15 m.
    ViconCsvWriteOptions metres;
    metres.millimetres = false;
    metres.decimals = 15;
    write_vicon_csv_file(path, c.trial, metres);
    EXPECT_TRUE(test::trials_close(read_trial_file(path), c.trial, 1e-15));
  }
}

TEST(ExchangeFormatsTest, C3dRoundTripKeepsFloat32ValuesAndIsAFixedPoint) {
  test::TempDir dir;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file(std::string(c.name) + ".c3d");
    write_c3d_file(path, c.trial);  // float storage in millimetres
    const Trial back = read_trial_file(path);
    EXPECT_EQ(back.id, c.name);
    // The rate is stored as a float and read as the shortest decimal that gives that float back.
    EXPECT_EQ(static_cast<float>(back.frame_rate_hz), static_cast<float>(c.trial.frame_rate_hz));
    // float32 in millimetres: half an ulp of a value below 4096 mm is 1.2e-4 mm.
    EXPECT_TRUE(test::trials_close(back, c.trial, 2.5e-7, 1e-5 * c.trial.frame_rate_hz));
    // Written again and read again: the same trial, bit for bit.
    const std::string again = dir.file(std::string(c.name) + "_again.c3d");
    write_c3d_file(again, back);
    const Trial back2 = read_trial_file(again);
    EXPECT_EQ(back2.frame_rate_hz, back.frame_rate_hz);
    EXPECT_TRUE(bitwise_equal(back2.positions, back.positions));
  }
}

TEST(ExchangeFormatsTest, FormatsConvertIntoEachOtherWithoutLoss) {
  // Whatever a CSV or C3D file held, JSON carries it on exactly, and back.
  test::TempDir dir;
  const Trial t = generated_trial(0);
  write_c3d_file(dir.file("m.c3d"), t);
  const Trial from_c3d = read_trial_file(dir.file("m.c3d"));
  write_trial_json_file(dir.file("m.json"), from_c3d);
  const Trial from_json = read_trial_file(dir.file("m.json"));
  EXPECT_EQ(from_json.frame_rate_hz, from_c3d.frame_rate_hz);
  EXPECT_TRUE(bitwise_equal(from_json.positions, from_c3d.positions));
  write_c3d_file(dir.file("m2.c3d"), from_json);
  EXPECT_TRUE(bitwise_equal(read_trial_file(dir.file("m2.c3d")).positions, from_c3d.positions));

  write_vicon_csv_file(dir.file("s.csv"), simulated_trial());
  const Trial from_csv = read_trial_file(dir.file("s.csv"));
  write_trial_json_file(dir.file("s.json"), from_csv);
  write_vicon_csv_file(dir.file("s2.csv"), read_trial_file(dir.file("s.json")));
  EXPECT_TRUE(test::read_text_file(dir.file("s2.csv")) == test::read_text_file(dir.file("s.csv")));
}

}  // namespace
}  // namespace motion
