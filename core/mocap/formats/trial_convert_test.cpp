// Converting trial files: round trips through every pair of formats keep the
// rate, the units, the gaps, the first frame and the values (to each format's
// precision), on a real Vicon export and real C3D files; --markers selects
// and renames onto the canonical 16; what a format cannot hold is a note;
// bad requests fail before anything is written.
#include "core/mocap/formats/trial_convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

using test::TempDir;
using test::trials_close;

constexpr double kFloatTolerance = 2e-7;  // metres: float32 C3D for |coordinates| < 2 m (in mm)
constexpr double kCsvTolerance = 6e-9;    // metres: 5 decimals in mm

std::string real_c3d(const std::string& name) { return test::shared_dir() + "/data/c3d-real/" + name; }

// Every sample present exactly where `expected` has all three coordinates.
::testing::AssertionResult same_presence(const Trial& actual, const Trial& expected) {
  if (actual.frames != expected.frames || actual.markers() != expected.markers())
    return ::testing::AssertionFailure() << "sizes differ";
  for (int64_t f = 0; f < expected.frames; ++f) {
    for (int64_t m = 0; m < expected.markers(); ++m) {
      if (actual.present(f, m) != expected.present(f, m))
        return ::testing::AssertionFailure() << "frame " << f << " marker " << m;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(TrialConvertTest, AViconExportRoundTripsThroughC3dAndJson) {
  const std::string csv = test::vicon_ue_adl_file("ADL001DL1.csv");
  const Trial original = read_vicon_csv_file(csv);
  TempDir dir;
  const TrialConversion to_c3d = convert_trial_file(csv, dir.file("a.c3d"), {});
  EXPECT_EQ(to_c3d.input.format, TrialFormat::kViconCsv);
  EXPECT_EQ(to_c3d.input.units, "mm");
  EXPECT_EQ(to_c3d.output_units, "mm");
  const TrialFileRead c3d = read_trial_file_with_details(dir.file("a.c3d"));
  EXPECT_EQ(c3d.units, "mm");
  EXPECT_EQ(c3d.first_frame, to_c3d.input.first_frame);
  EXPECT_TRUE(c3d.warnings.empty());
  EXPECT_EQ(c3d.trial.frame_rate_hz, 100.0);
  EXPECT_TRUE(same_presence(c3d.trial, original));

  convert_trial_file(dir.file("a.c3d"), dir.file("b.json"), {});
  const Trial json = read_trial_json_file(dir.file("b.json")).trial;
  EXPECT_TRUE(trials_close(json, c3d.trial, 0.0));  // JSON keeps every bit

  const TrialConversion back = convert_trial_file(dir.file("b.json"), dir.file("c.csv"), {});
  EXPECT_EQ(back.output_units, "m");  // JSON is metres, kept unless --units says otherwise
  const TrialFileRead csv_back = read_trial_file_with_details(dir.file("c.csv"));
  EXPECT_EQ(csv_back.units, "m");
  EXPECT_TRUE(same_presence(csv_back.trial, original));
  Trial expected = original;  // C3D wrote a sample with a missing coordinate as a gap
  for (int64_t f = 0; f < expected.frames; ++f)
    for (int64_t m = 0; m < expected.markers(); ++m)
      if (!expected.present(f, m))
        for (int a = 0; a < 3; ++a) expected.at(f, m, a) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(trials_close(csv_back.trial, expected, kFloatTolerance + 1e-8));
}

TEST(TrialConvertTest, UnitsAndTheFirstFrameAreKeptOrChosen) {
  TempDir dir;
  Trial t = test::synthetic_trial({"LFHD", "C7", "BOWL"}, 20, 119.88, 3);
  C3dWriteOptions metres;
  metres.millimetres = false;
  metres.first_frame = 148;
  write_c3d_file(dir.file("m.c3d"), t, metres);
  // C3D in m -> CSV: m and frame numbers from 148.
  const TrialConversion c = convert_trial_file(dir.file("m.c3d"), dir.file("m.csv"), {});
  EXPECT_EQ(c.input.units, "m");
  EXPECT_EQ(c.output_first_frame, 148);
  const ViconCsvRead csv = read_vicon_csv_file_with_details(dir.file("m.csv"));
  EXPECT_EQ(csv.units, "m");
  EXPECT_EQ(csv.first_frame, 148);
  EXPECT_EQ(csv.trial.frame_rate_hz, 119.88);
  EXPECT_TRUE(trials_close(csv.trial, read_c3d_file(dir.file("m.c3d")), 1e-8));
  // ... and back to C3D with --units mm: mm, from frame 148.
  TrialConvertOptions mm;
  mm.units = "mm";
  convert_trial_file(dir.file("m.csv"), dir.file("mm.c3d"), mm);
  const C3dRead again = read_c3d_file_with_warnings(dir.file("mm.c3d"));
  EXPECT_EQ(again.units, "mm");
  EXPECT_EQ(again.first_frame, 148);
  EXPECT_TRUE(trials_close(again.trial, csv.trial, kFloatTolerance));
}

TEST(TrialConvertTest, RealC3dFilesConvertToCsvAndBack) {
  TempDir dir;
  for (const char* name : {"MAC_Walk1.c3d", "PiG_Motion-FlatFoot-Full.c3d", "sgi_int.c3d", "phasespace_sample.c3d"}) {
    SCOPED_TRACE(name);
    const C3dRead original = read_c3d_file_with_warnings(real_c3d(name));
    const TrialConversion to_csv = convert_trial_file(real_c3d(name), dir.file("x.csv"), {});
    EXPECT_EQ(to_csv.input.warnings, original.warnings);  // the reader's warnings travel with the conversion
    EXPECT_TRUE(to_csv.notes.empty()) << to_csv.notes[0];
    convert_trial_file(dir.file("x.csv"), dir.file("x.c3d"), {});
    const C3dRead back = read_c3d_file_with_warnings(dir.file("x.c3d"));
    EXPECT_TRUE(back.warnings.empty());  // duplicates were renamed, labels written: nothing left to tolerate
    EXPECT_EQ(back.first_frame, original.first_frame);
    EXPECT_EQ(back.units, "mm");
    EXPECT_TRUE(trials_close(back.trial, original.trial, kFloatTolerance + kCsvTolerance));
  }
}

TEST(TrialConvertTest, MarkersAreSelectedAndRenamedThroughAnAliasFile) {
  TempDir dir;
  test::write_text_file(dir.file("pig.aliases"), "# Plug-in Gait -> canonical\nLFIN,LHND\nRFIN,RHND\n");
  TrialConvertOptions o;
  o.markers = read_marker_aliases_file(dir.file("pig.aliases"));
  const std::string in = real_c3d("PiG_Motion-FlatFoot-Full.c3d");
  const TrialConversion c = convert_trial_file(in, dir.file("pig.json"), o);
  ASSERT_TRUE(c.mapping.has_value());
  EXPECT_EQ(c.mapping->missing, std::vector<std::string>{"BOWL"});
  EXPECT_EQ(c.mapping->sources[11], "LFIN");
  const Trial json = read_trial_json_file(dir.file("pig.json")).trial;
  EXPECT_EQ(json.marker_names, std::vector<std::string>(kMarkerNames.begin(), kMarkerNames.end()));
  EXPECT_EQ(json.frames, 315);
  EXPECT_EQ(json.frame_rate_hz, 100.0);
  const Trial original = read_c3d_file_with_warnings(in).trial;
  const int64_t lfin = original.marker_index("LFIN");
  for (int64_t f = 0; f < json.frames; f += 50) {
    for (int a = 0; a < 3; ++a) {
      if (std::isnan(original.at(f, lfin, a))) continue;
      EXPECT_EQ(json.at(f, 11, a), original.at(f, lfin, a));
    }
  }
  EXPECT_EQ(test::gap_runs(json, 15), std::vector<int64_t>{315});  // BOWL: no source, all gap
}

TEST(TrialConvertTest, JsonKeepsLabelsAndExtrasOtherFormatsSayWhatTheyDrop) {
  TempDir dir;
  Trial t = test::synthetic_trial({"LFHD", "C7"}, 10, 30, 5);
  t.labels.weight = "heavy";
  TrialJsonExtras extras;
  extras.seed = 7;
  extras.model = "generator-cond";
  write_trial_json_file(dir.file("g.json"), t, extras);
  convert_trial_file(dir.file("g.json"), dir.file("h.json"), {});
  const TrialJson h = read_trial_json_file(dir.file("h.json"));
  EXPECT_EQ(h.trial.labels.weight, "heavy");
  EXPECT_EQ(h.extras.seed, 7u);
  EXPECT_EQ(h.extras.model, "generator-cond");
  const TrialConversion csv = convert_trial_file(dir.file("g.json"), dir.file("g.csv"), {});
  ASSERT_EQ(csv.notes.size(), 1u);
  EXPECT_NE(csv.notes[0].find("labels"), std::string::npos) << csv.notes[0];
}

TEST(TrialConvertTest, WhatC3dCannotHoldIsANote) {
  TempDir dir;
  Trial t = test::synthetic_trial({"A", "B"}, 5, 100, 2, 0);
  t.at(2, 1, 1) = std::numeric_limits<double>::quiet_NaN();  // one coordinate missing
  ViconCsvWriteOptions from_zero;
  from_zero.first_frame = 0;
  write_vicon_csv_file(dir.file("p.csv"), t, from_zero);
  const TrialConversion c = convert_trial_file(dir.file("p.csv"), dir.file("p.c3d"), {});
  ASSERT_EQ(c.notes.size(), 2u);
  EXPECT_NE(c.notes[0].find("the first frame 0 is outside C3D's 1..65535"), std::string::npos) << c.notes[0];
  EXPECT_NE(c.notes[1].find("1 samples with one or two coordinates missing"), std::string::npos) << c.notes[1];
  const C3dRead back = read_c3d_file_with_warnings(dir.file("p.c3d"));
  EXPECT_EQ(back.first_frame, 1);
  EXPECT_FALSE(back.trial.present(2, 1));
  EXPECT_TRUE(back.trial.present(3, 1));
}

TEST(TrialConvertTest, BadRequestsFailBeforeAnythingIsWritten) {
  TempDir dir;
  write_c3d_file(dir.file("in.c3d"), test::synthetic_trial({"A"}, 3, 50, 1));
  const auto fails = [&](const std::string& out, const TrialConvertOptions& o, const char* fragment) {
    try {
      convert_trial_file(dir.file("in.c3d"), out, o);
      ADD_FAILURE() << "no error for " << out;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  fails(dir.file("out.txt"), {}, "no known extension");
  fails(dir.file("in.c3d"), {}, "both the input and the output");
  fails(dir.file("./in.c3d"), {}, "both the input and the output");
  TrialConvertOptions inches;
  inches.units = "in";
  fails(dir.file("out.csv"), inches, "units must be mm or m");
  TrialConvertOptions subject;
  subject.subject = "P:01";
  fails(dir.file("out.csv"), subject, "contains a ':'");
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));
  // An input the reader rejects: its error, and no output.
  test::write_text_file(dir.file("bad.c3d"), "not a c3d file");
  EXPECT_THROW(convert_trial_file(dir.file("bad.c3d"), dir.file("bad.csv"), {}), MocapFormatError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.csv")));
  EXPECT_THROW(convert_trial_file(dir.file("missing.csv"), dir.file("m.c3d"), {}), MocapFormatError);
}

}  // namespace
}  // namespace motion
