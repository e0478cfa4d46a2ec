// The trial JSON format (trial_json.h): bit-exact round trips, the layout
// motionctl writes, and clear errors for malformed input.
#include "core/mocap/formats/trial_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>

#include "core/mocap/formats/trial_file.h"
#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> canonical_names() { return {kMarkerNames.begin(), kMarkerNames.end()}; }

// Every double bit for bit, NaN where NaN.
::testing::AssertionResult bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " != " << b.size() << " values";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) && std::isnan(b[i])) continue;
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "value " << i << ": " << a[i] << " vs " << b[i];
  }
  return ::testing::AssertionSuccess();
}

std::string error_of(const std::string& text) {
  try {
    read_trial_json(text, "bad.json");
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(e.source(), "bad.json");
    return e.what();
  }
  return "no error";
}

const char* kMinimal = R"({"frame_rate_hz": 10, "frames": 2, "marker_names": ["A", "B"],
  "positions": [0, 1, 2, 3, 4, 5, 6, 7, 8, null, null, null]})";

TEST(TrialJsonTest, RoundTripIsBitExactWithGapsLabelsAndExtras) {
  Trial t = test::synthetic_trial(canonical_names(), 40, 119.88, 3);
  t.at(5, 2, 1) = std::numeric_limits<double>::quiet_NaN();  // a single missing coordinate stays one
  t.at(6, 0, 0) = 1.0 / 3.0;
  t.at(6, 0, 1) = -1e-300;
  t.labels.participant = "P01";
  t.labels.weight = "heavy";
  t.labels.strategy = "G";
  TrialJsonExtras extras;
  extras.duration_s = 2.5;
  extras.seed = std::numeric_limits<uint64_t>::max();
  extras.index = 3;
  extras.model = "generator-cond";
  extras.version = 1;
  const std::string text = write_trial_json(t, extras);
  const TrialJson back = read_trial_json(text, "mem");
  EXPECT_EQ(back.trial.marker_names, t.marker_names);
  EXPECT_EQ(back.trial.frames, t.frames);
  EXPECT_EQ(back.trial.frame_rate_hz, t.frame_rate_hz);
  EXPECT_EQ(back.trial.labels, t.labels);
  EXPECT_TRUE(bitwise_equal(back.trial.positions, t.positions));
  EXPECT_EQ(back.extras, extras);
  EXPECT_EQ(write_trial_json(back.trial, back.extras), text);  // a fixed point
}

TEST(TrialJsonTest, WritesTheLayoutMotionctlDocuments) {
  Trial t = Trial::empty({"A"}, 2, 4.0);
  t.at(0, 0, 0) = 0.5;
  t.at(0, 0, 1) = 1;
  t.at(0, 0, 2) = -2;
  t.labels.weight = "heavy";
  TrialJsonExtras extras;
  extras.seed = 7;
  extras.index = 0;
  extras.model = "m";
  extras.version = 2;
  EXPECT_EQ(write_trial_json(t, extras),
            R"({"duration_s":0.5,"frame_rate_hz":4.0,"frames":2,"index":0,"labels":{"weight":"heavy"},)"
            R"("marker_names":["A"],"model":"m","positions":[0.5,1.0,-2.0,null,null,null],"seed":7,"version":2})"
            "\n");
  // Without extras: the trial's own duration, no provenance fields.
  EXPECT_EQ(write_trial_json(t).find("seed"), std::string::npos);
  EXPECT_THAT(write_trial_json(t), HasSubstr(R"("duration_s":0.5)"));
}

TEST(TrialJsonTest, ReadsAMinimalFileAndStripsSubjectPrefixes) {
  const TrialJson j = read_trial_json(kMinimal, "x");
  EXPECT_EQ(j.trial.frames, 2);
  EXPECT_EQ(j.trial.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(j.trial.at(1, 0, 2), 8);
  EXPECT_FALSE(j.trial.present(1, 1));
  EXPECT_FALSE(j.extras.duration_s.has_value());
  const TrialJson p = read_trial_json(
      R"({"frame_rate_hz":1.5,"frames":1,"marker_names":["S1:A"],"positions":[1,2,3],"labels":{"size":"M","colour":"red"},"extra":[1]})",
      "x");
  EXPECT_EQ(p.trial.marker_names[0], "A");
  EXPECT_EQ(p.trial.labels.size, "M");  // unknown label keys and fields are ignored
}

TEST(TrialJsonTest, FilesAreAtomicReadByExtensionAndTakeTheStemAsId) {
  test::TempDir dir;
  const Trial t = test::synthetic_trial(canonical_names(), 12, 60, 9);
  const std::string path = dir.file("motion_0000.json");
  write_trial_json_file(path, t);
  const TrialJson j = read_trial_json_file(path);
  EXPECT_EQ(j.trial.id, "motion_0000");
  EXPECT_TRUE(bitwise_equal(j.trial.positions, t.positions));
  const Trial by_extension = read_trial_file(dir.file("motion_0000.json"));
  EXPECT_TRUE(bitwise_equal(by_extension.positions, t.positions));
  EXPECT_TRUE(is_json_path("A.JSON"));
  EXPECT_FALSE(is_json_path("a.csv"));
  EXPECT_THROW(read_trial_json_file(dir.file("missing.json")), MocapFormatError);
  try {
    read_trial_file(dir.file("missing.json"));
    FAIL();
  } catch (const MocapFormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.json"));
  }
}

TEST(TrialJsonTest, MalformedInputNamesTheFieldOrByte) {
  EXPECT_THAT(error_of(""), HasSubstr("not valid JSON"));
  EXPECT_THAT(error_of(R"({"frames": 1,)"), HasSubstr("(byte "));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("one object"));
  EXPECT_THAT(error_of(R"({"frames":1,"marker_names":["A"],"positions":[1,2,3]})"),
              HasSubstr("missing field 'frame_rate_hz'"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":0,"frames":1,"marker_names":["A"],"positions":[1,2,3]})"),
              HasSubstr("'frame_rate_hz' must be a finite number > 0"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":"10","frames":1,"marker_names":["A"],"positions":[1,2,3]})"),
              HasSubstr("'frame_rate_hz' is not a number"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1.5,"marker_names":["A"],"positions":[1,2,3]})"),
              HasSubstr("'frames' is not an integer"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":0,"marker_names":["A"],"positions":[]})"),
              HasSubstr("'frames' must be 1 .."));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":-3,"marker_names":["A"],"positions":[]})"),
              HasSubstr("'frames' must be 1 .."));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":"A","positions":[1,2,3]})"),
              HasSubstr("'marker_names' is not an array"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":[],"positions":[]})"),
              HasSubstr("'marker_names' must hold 1 .."));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A",3],"positions":[1,2,3,4,5,6]})"),
              HasSubstr("'marker_names[1]' is not a string"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["S:"],"positions":[1,2,3]})"),
              HasSubstr("'marker_names[0]' is empty"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A","S:A"],"positions":[1,2,3,4,5,6]})"),
              HasSubstr("'A' is listed twice"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":2,"marker_names":["A"],"positions":[1,2,3]})"),
              HasSubstr("'positions' has 3 values, frames x markers x 3 = 6"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,"2",3]})"),
              HasSubstr("'positions[1]' is not a number or null"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":{"x":1}})"),
              HasSubstr("'positions' is not an array"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":9000000,"marker_names":["A","B","C","D","E","F","G","H",)"
                       R"("I","J","K"],"positions":[]})"),
              HasSubstr("exceeds"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"labels":[]})"),
              HasSubstr("'labels' is not an object"));
  EXPECT_THAT(
      error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"labels":{"size":1}})"),
      HasSubstr("'labels.size' is not a string"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"seed":-1})"),
              HasSubstr("'seed' is not an unsigned integer"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"duration_s":-1})"),
              HasSubstr("'duration_s' must be a finite number >= 0"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"model":5})"),
              HasSubstr("'model' is not a string"));
  EXPECT_THAT(error_of(R"({"frame_rate_hz":10,"frames":1,"marker_names":["A"],"positions":[1,2,3],"index":"0"})"),
              HasSubstr("'index' is not an integer"));
}

TEST(TrialJsonTest, EveryTruncationFailsWithAFormatError) {
  const std::string text = write_trial_json(test::synthetic_trial({"A", "B"}, 3, 10, 1));
  for (std::size_t n = 0; n + 1 < text.size(); ++n) {  // the last byte is the newline
    EXPECT_THROW(read_trial_json(text.substr(0, n), "cut.json"), MocapFormatError) << n;
  }
}

TEST(TrialJsonTest, WriterRejectsWhatTheReaderWouldNot) {
  Trial t = Trial::empty({"A"}, 1, 10);
  t.at(0, 0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_trial_json(t), std::invalid_argument);
  EXPECT_THROW(write_trial_json(Trial::empty({"A"}, 0, 10)), std::invalid_argument);
  EXPECT_THROW(write_trial_json(Trial::empty({"A:B"}, 1, 10)), std::invalid_argument);
  TrialJsonExtras bad;
  bad.duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(write_trial_json(Trial::empty({"A"}, 1, 10), bad), std::invalid_argument);
}

TEST(TrialJsonTest, SetTrialLabelKnowsTheStudyFields) {
  TrialLabels l;
  EXPECT_TRUE(set_trial_label(l, "weight", "heavy"));
  EXPECT_TRUE(set_trial_label(l, "balance", "balanced"));
  EXPECT_FALSE(set_trial_label(l, "colour", "red"));
  EXPECT_EQ(l.weight, "heavy");
  EXPECT_EQ(l.balance, "balanced");
}

// Found by fuzz/trial_json_fuzz (crash-2c911838...): a number beyond double's range made
// nlohmann::json throw out_of_range (406), not parse_error, and it escaped the reader.
TEST(TrialJsonTest, ANumberBeyondDoublesRangeIsAFormatError) {
  for (const std::string text :
       {R"({"frame_rate_hz": 1.4E08009502114176, "frames": 1})", R"({"positions": [1e400]})"}) {
    try {
      read_trial_json(text, "huge.json");
      ADD_FAILURE() << text;
    } catch (const MocapFormatError& e) {
      EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace motion
