// Reading a trial file by its extension: the format chosen, what each format
// reports beside the trial, and the reader's warnings in the log.
#include "core/mocap/formats/trial_file.h"

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>

#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_json.h"
#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/formats/vicon_csv.h"

namespace motion {
namespace {

TEST(TrialFileTest, TheExtensionChoosesTheFormat) {
  EXPECT_EQ(trial_format_of("a/B.C3D"), TrialFormat::kC3d);
  EXPECT_EQ(trial_format_of("b.Json"), TrialFormat::kJson);
  EXPECT_EQ(trial_format_of("c.csv"), TrialFormat::kViconCsv);
  EXPECT_EQ(trial_format_of("d.txt"), TrialFormat::kViconCsv);  // anything else is read as CSV
  EXPECT_TRUE(is_csv_path("x.CSV"));
  EXPECT_FALSE(is_csv_path("csv"));
  EXPECT_STREQ(trial_format_name(TrialFormat::kC3d), "C3D");
  EXPECT_STREQ(trial_format_name(TrialFormat::kViconCsv), "Vicon CSV");
  EXPECT_STREQ(trial_format_name(TrialFormat::kJson), "JSON");
}

TEST(TrialFileTest, EachFormatReportsItsUnitsAndFirstFrame) {
  test::TempDir dir;
  const Trial t = test::synthetic_trial({"LFHD", "C7"}, 6, 50, 4);
  ViconCsvWriteOptions csv;
  csv.millimetres = false;
  csv.decimals = 9;
  csv.first_frame = 30;
  write_vicon_csv_file(dir.file("t.csv"), t, csv);
  C3dWriteOptions c3d;
  c3d.first_frame = 12;
  write_c3d_file(dir.file("t.c3d"), t, c3d);
  TrialJsonExtras extras;
  extras.seed = 3;
  write_trial_json_file(dir.file("t.json"), t, extras);

  const TrialFileRead from_csv = read_trial_file_with_details(dir.file("t.csv"));
  EXPECT_EQ(from_csv.format, TrialFormat::kViconCsv);
  EXPECT_EQ(from_csv.units, "m");
  EXPECT_EQ(from_csv.first_frame, 30);
  const TrialFileRead from_c3d = read_trial_file_with_details(dir.file("t.c3d"));
  EXPECT_EQ(from_c3d.format, TrialFormat::kC3d);
  EXPECT_EQ(from_c3d.units, "mm");
  EXPECT_EQ(from_c3d.first_frame, 12);
  const TrialFileRead from_json = read_trial_file_with_details(dir.file("t.json"));
  EXPECT_EQ(from_json.format, TrialFormat::kJson);
  EXPECT_EQ(from_json.units, "m");
  EXPECT_EQ(from_json.first_frame, 1);
  EXPECT_EQ(from_json.json_extras.seed, 3u);
  for (const TrialFileRead* r : {&from_csv, &from_c3d, &from_json}) {
    EXPECT_EQ(r->trial.id, "t");
    EXPECT_TRUE(test::trials_close(r->trial, t, 2e-7));
    EXPECT_TRUE(r->warnings.empty());
  }
}

TEST(TrialFileTest, TheReadersWarningsAreReportedOrLogged) {
  test::TempDir dir;
  std::string bytes = write_c3d(test::synthetic_trial({"A", "B"}, 4, 50, 1));
  bytes[514] = 0;  // the parameter section header gives 0 blocks
  test::write_text_file(dir.file("q.c3d"), bytes);
  const TrialFileRead read = read_trial_file_with_details(dir.file("q.c3d"));
  ASSERT_EQ(read.warnings.size(), 1u);
  std::ostringstream log;
  std::streambuf* saved = std::clog.rdbuf(log.rdbuf());
  const Trial t = read_trial_file(dir.file("q.c3d"));
  std::clog.rdbuf(saved);
  EXPECT_EQ(t.frames, 4);
  EXPECT_EQ(log.str(), dir.file("q.c3d") + ": warning: " + read.warnings[0] + "\n");
}

TEST(TrialFileTest, AnUnreadableFileIsAFormatErrorNamingIt) {
  test::TempDir dir;
  for (const char* name : {"none.c3d", "none.json", "none.csv"}) {
    try {
      read_trial_file_with_details(dir.file(name));
      ADD_FAILURE() << "no error for " << name;
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.source(), dir.file(name));
    }
  }
}

}  // namespace
}  // namespace motion
