// The Vicon Nexus Trajectories CSV reader and writer: the three real exports
// of ../shared/data/vicon-ue-adl, round trips, the writer's layout against a
// real file byte for byte, and a table of malformed inputs that must each
// fail with MocapFormatError naming the source and the line.
#include "core/mocap/formats/vicon_csv.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/reader_limits.h"

namespace motion {
namespace {

using test::TempDir;
using test::trials_close;
using test::vicon_ue_adl_file;

Trial read_text(const std::string& text, const std::string& source = "test.csv") {
  std::istringstream in(text);
  return read_vicon_csv(in, source);
}

std::string written(const Trial& trial, const ViconCsvWriteOptions& options = {}) {
  std::ostringstream out;
  write_vicon_csv(out, trial, options);
  return out.str();
}

// Data rows of a file as the README describes it: from line 6 to the first
// empty line, counted here without the reader.
int64_t count_data_rows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int64_t number = 0;
  int64_t rows = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (++number < 6) continue;
    if (line.empty()) break;
    ++rows;
  }
  return rows;
}

const std::vector<std::string> kUeAdlMarkers = {
    "RSHO1", "RSHO2", "RSHO3", "RSHO4", "RUAR1", "RUAR2", "RUAR3", "RUAR4", "RLAR1", "RLAR2", "RLAR3", "RLAR4", "RHAN1",
    "RHAN2", "RHAN3", "RHAN4", "RFTP",  "LSHO1", "LSHO2", "LSHO3", "LSHO4", "LUAR1", "LUAR2", "LUAR3", "LUAR4", "LLAR1",
    "LLAR2", "LLAR3", "LLAR4", "LHAN1", "LHAN2", "LHAN3", "LHAN4", "LFTP",  "STRN",  "RGTH",  "RLEP",  "RMEP",  "RSPR",
    "RSPU",  "RFB",   "RTHUM", "LGTH",  "LLEP",  "LMEP",  "LSPR",  "LSPU",  "LFB",   "LTHUM"};

// The anatomical (calibration) markers, empty in the movement trials.
const std::vector<std::string> kCalibrationOnlyMarkers = {"RGTH", "RLEP", "RMEP", "RSPR", "RSPU",
                                                          "LGTH", "LLEP", "LMEP", "LSPR", "LSPU"};

bool is_calibration_only(const std::string& name) {
  for (const std::string& c : kCalibrationOnlyMarkers)
    if (c == name) return true;
  return false;
}

struct RealFile {
  const char* name;
  int64_t frames;  // data lines, counted with wc/sed when the test was written
  bool movement;
  double first_x_mm;  // first row, RSHO1 x
  double last_z_mm;   // last row, LTHUM z
};

const RealFile kRealFiles[] = {
    {"ADL001DL1.csv", 836, true, 129.565002, 18.835106},
    {"ADL001DR1.csv", 770, true, 127.093002, 19.722218},
    {"ADL001_static.csv", 41, false, 107.489082, 384.377136},
};

TEST(ViconCsvRealFilesTest, ReadsTheThreeUeAdlExports) {
  for (const RealFile& file : kRealFiles) {
    SCOPED_TRACE(file.name);
    const std::string path = vicon_ue_adl_file(file.name);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const Trial t = read_vicon_csv_file(path);
    EXPECT_EQ(t.id, std::filesystem::path(file.name).stem().string());
    EXPECT_EQ(t.frame_rate_hz, 100.0);
    EXPECT_EQ(t.marker_names, kUeAdlMarkers);  // 49, "ADL001:" stripped
    EXPECT_EQ(t.frames, file.frames);
    EXPECT_EQ(t.frames, count_data_rows(path));
    EXPECT_EQ(t.positions.size(), static_cast<std::size_t>(t.frames * 49 * 3));
    // Millimetres in the file, metres in memory.
    EXPECT_NEAR(t.at(0, 0, 0), file.first_x_mm * 1e-3, 1e-12);
    EXPECT_NEAR(t.at(t.frames - 1, 48, 2), file.last_z_mm * 1e-3, 1e-12);
  }
}

TEST(ViconCsvRealFilesTest, CalibrationMarkersAreOneGapRunInMovementTrials) {
  for (const RealFile& file : kRealFiles) {
    SCOPED_TRACE(file.name);
    const Trial t = read_vicon_csv_file(vicon_ue_adl_file(file.name));
    for (int64_t m = 0; m < t.markers(); ++m) {
      const std::string& name = t.marker_names[static_cast<std::size_t>(m)];
      SCOPED_TRACE(name);
      const std::vector<int64_t> runs = test::gap_runs(t, m);
      if (file.movement && is_calibration_only(name)) {
        // Empty for the whole trial: a single run as long as the trial.
        ASSERT_EQ(runs.size(), 1u);
        EXPECT_EQ(runs[0], t.frames);
        for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isnan(t.at(t.frames / 2, m, a)));
      } else {
        // Tracked markers (and every marker of the static trial) have no gaps.
        EXPECT_TRUE(runs.empty()) << runs.size() << " gap runs";
      }
    }
  }
}

TEST(ViconCsvRealFilesTest, HandPositionsAreHumanScale) {
  // Fingertips within 1.5 m of the lab origin, moving less than 5 cm per 10 ms frame.
  const Trial t = read_vicon_csv_file(vicon_ue_adl_file("ADL001DL1.csv"));
  for (const char* name : {"RFTP", "LFTP"}) {
    const int64_t m = t.marker_index(name);
    ASSERT_GE(m, 0) << name;
    for (int64_t f = 0; f < t.frames; ++f) {
      ASSERT_TRUE(t.present(f, m));
      const double r = std::hypot(t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2));
      EXPECT_LT(r, 1.5);
      if (f > 0) {
        const double step = std::hypot(t.at(f, m, 0) - t.at(f - 1, m, 0), t.at(f, m, 1) - t.at(f - 1, m, 1),
                                       t.at(f, m, 2) - t.at(f - 1, m, 2));
        EXPECT_LT(step, 0.05) << name << " frame " << f;
      }
    }
  }
}

TEST(ViconCsvWriterTest, ReproducesTheRealExportsByteForByte) {
  // Nexus layout: BOM, "Trajectories", rate, names with the subject prefix and
  // a trailing ",,,", axes, units, rows with six decimals, a final empty line.
  const std::pair<const char*, int64_t> files[] = {
      {"ADL001DL1.csv", 1}, {"ADL001DR1.csv", 1}, {"ADL001_static.csv", 41}};
  for (const auto& [name, first_frame] : files) {
    SCOPED_TRACE(name);
    const std::string path = vicon_ue_adl_file(name);
    ViconCsvWriteOptions options;
    options.subject = "ADL001";
    options.decimals = 6;
    options.first_frame = first_frame;
    const std::string original = test::read_text_file(path);
    const std::string rewritten = written(read_vicon_csv_file(path), options);
    ASSERT_EQ(rewritten.size(), original.size());
    EXPECT_TRUE(rewritten == original) << "first difference at byte "
                                       << std::mismatch(original.begin(), original.end(), rewritten.begin()).first -
                                              original.begin();
  }
}

TEST(ViconCsvWriterTest, RoundTripsARealFile) {
  const Trial original = read_vicon_csv_file(vicon_ue_adl_file("ADL001DR1.csv"));
  const Trial back = read_text(written(original));
  EXPECT_TRUE(trials_close(back, original, 1e-8));
}

TEST(ViconCsvWriterTest, RoundTripsWithinTheWrittenPrecision) {
  const Trial t = test::synthetic_trial({"LFHD", "RFHD", "C7", "LHND", "BOWL"}, 240, 119.88, 3, 7, {2});
  const Trial back = read_text(written(t));  // 5 decimals in mm: 10 nm
  EXPECT_TRUE(trials_close(back, t, 1e-8));
  EXPECT_EQ(back.frame_rate_hz, 119.88);
  // The gaps: the all-gap marker and every 7th frame of the others.
  EXPECT_EQ(test::gap_runs(back, 2), std::vector<int64_t>{240});
  EXPECT_FALSE(back.present(0, 0));
  EXPECT_TRUE(back.present(1, 0));
  // The test can fail: values written with 1 decimal in mm differ by up to 50 um.
  ViconCsvWriteOptions coarse;
  coarse.decimals = 1;
  EXPECT_FALSE(trials_close(read_text(written(t, coarse)), t, 1e-8));
  EXPECT_TRUE(trials_close(read_text(written(t, coarse)), t, 5.0001e-5));
}

TEST(ViconCsvWriterTest, OptionsMetresSubjectNoBomDecimals) {
  const Trial t = test::synthetic_trial({"A", "B"}, 20, 50, 9);
  ViconCsvWriteOptions options;
  options.millimetres = false;
  options.subject = "P07";
  options.byte_order_mark = false;
  options.decimals = 10;
  options.first_frame = 0;
  const std::string text = written(t, options);
  EXPECT_EQ(text.rfind("Trajectories\n50\n,,P07:A,,,P07:B,,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,m,m,m,m,m,m\n0,0,", 0), 0u)
      << text.substr(0, 120);
  const Trial back = read_text(text);
  EXPECT_EQ(back.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_TRUE(trials_close(back, t, 1e-10));
}

TEST(ViconCsvWriterTest, WritesFilesAtomicallyAndReadsThemBackWithTheStemAsId) {
  TempDir dir;
  const std::string path = dir.file("P03_T12.csv");
  const Trial t = test::synthetic_trial({"LFHD", "RTOE"}, 30, 100, 5);
  write_vicon_csv_file(path, t);
  const Trial back = read_vicon_csv_file(path);
  EXPECT_EQ(back.id, "P03_T12");
  EXPECT_TRUE(trials_close(back, t, 1e-8));
  // Overwriting replaces the whole file.
  write_vicon_csv_file(path, test::synthetic_trial({"X"}, 3, 10, 1));
  EXPECT_EQ(read_vicon_csv_file(path).frames, 3);
}

TEST(ViconCsvWriterTest, RejectsTrialsItCannotWriteFaithfully) {
  const Trial good = test::synthetic_trial({"A", "B"}, 4, 100, 1);
  const auto rejects = [](const Trial& t, const ViconCsvWriteOptions& options = {}) {
    std::ostringstream out;
    EXPECT_THROW(write_vicon_csv(out, t, options), std::invalid_argument);
  };
  Trial t = good;
  t.at(1, 1, 1) = std::numeric_limits<double>::infinity();
  rejects(t);
  t = good;
  t.marker_names = {"A", "A"};
  rejects(t);
  t = good;
  t.marker_names = {"A", "B,C"};
  rejects(t);
  t = good;
  t.marker_names = {"A", "S:B"};
  rejects(t);
  t = good;
  t.marker_names = {"A", " B"};
  rejects(t);
  t = good;
  t.frame_rate_hz = 0;
  rejects(t);
  t = good;
  t.positions.pop_back();
  rejects(t);
  rejects(Trial::empty({"A"}, 0, 100));
  rejects(Trial::empty({}, 3, 100));
  ViconCsvWriteOptions options;
  options.decimals = 16;
  rejects(good, options);
  options = {};
  options.subject = "P:1";
  rejects(good, options);
  std::ostringstream out;
  EXPECT_NO_THROW(write_vicon_csv(out, good));
}

// ---------------------------------------------------------------------------
// What the reader tolerates.

const std::string kGood =
    "\xEF\xBB\xBFTrajectories\n"
    "100\n"
    ",,S:A,,,S:B,,,\n"
    "Frame,Sub Frame,X,Y,Z,X,Y,Z\n"
    ",,mm,mm,mm,mm,mm,mm\n"
    "1,0,1.5,2.5,3.5,4,5,6\n"
    "2,0,1.6,2.6,3.6,,,\n"
    "3,0,1.7,2.7,3.7,4.2,5.2,6.2\n"
    "\n";

TEST(ViconCsvReaderTest, ReadsTheReferenceText) {
  const Trial t = read_text(kGood);
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.frame_rate_hz, 100);
  EXPECT_DOUBLE_EQ(t.at(0, 0, 0), 0.0015);
  EXPECT_DOUBLE_EQ(t.at(2, 1, 2), 0.0062);
  EXPECT_FALSE(t.present(1, 1));
  EXPECT_TRUE(std::isnan(t.at(1, 1, 0)));
  EXPECT_TRUE(t.id.empty());
}

TEST(ViconCsvReaderTest, ReportsTheUnitsAndTheFirstFrameNumber) {
  std::istringstream mm(kGood);
  const ViconCsvRead read = read_vicon_csv_with_details(mm, "good.csv");
  EXPECT_EQ(read.units, "mm");
  EXPECT_EQ(read.first_frame, 1);
  EXPECT_EQ(read.trial.frames, 3);
  std::string metres = kGood;
  metres.replace(metres.find(",,mm,mm,mm,mm,mm,mm"), 19, ",,m,m,m,m,m,m");
  for (const char* row : {"1,0,", "2,0,", "3,0,"}) metres.replace(metres.find(row), 1, std::string(1, row[0] + 6));
  std::istringstream m(metres);
  const ViconCsvRead read_m = read_vicon_csv_with_details(m, "m.csv");
  EXPECT_EQ(read_m.units, "m");
  EXPECT_EQ(read_m.first_frame, 7);
  EXPECT_DOUBLE_EQ(read_m.trial.at(0, 0, 0), 1.5);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

TEST(ViconCsvReaderTest, ToleratesCrlfNoBomTrailingCellsSpacesAndLaterBlocks) {
  const Trial reference = read_text(kGood);
  const std::vector<std::pair<const char*, std::string>> variants = {
      {"CRLF", replace_all(kGood, "\n", "\r\n")},
      {"no BOM", kGood.substr(3)},
      {"no final empty line", kGood.substr(0, kGood.size() - 1)},
      {"no final newline", kGood.substr(0, kGood.size() - 2)},
      {"trailing empty cells", replace_all(replace_all(kGood, "100\n", "100,,\n"), "6.2\n", "6.2,,\n")},
      {"spaces around cells", replace_all(kGood, "1.5,2.5", " 1.5 ,\t2.5")},
      {"plus sign and exponent", replace_all(kGood, "1.5,2.5", "+1.5,0.25e1")},
      {"later blocks", kGood + "Model Outputs\n100\n,,garbage\n1,2,x\n"},
      {"blank line with spaces ends the block", replace_all(kGood, "6.2\n\n", "6.2\n  \nnot,read\n")},
      {"frames from 41",
       replace_all(replace_all(replace_all(kGood, "\n1,0,", "\n41,0,"), "\n2,0,", "\n42,0,"), "\n3,0,", "\n43,0,")},
      {"sub frames", replace_all(replace_all(kGood, "\n2,0,", "\n1,1,"), "\n3,0,", "\n2,0,")},
  };
  for (const auto& [name, text] : variants) {
    SCOPED_TRACE(name);
    Trial t;
    ASSERT_NO_THROW(t = read_text(text));
    EXPECT_TRUE(trials_close(t, reference, 1e-15));
  }
  // Units per column: cm and m are converted too.
  const Trial mixed = read_text(replace_all(kGood, ",,mm,mm,mm,mm,mm,mm", ",,cm,mm,mm,m,m,m"));
  EXPECT_DOUBLE_EQ(mixed.at(0, 0, 0), 0.015);
  EXPECT_DOUBLE_EQ(mixed.at(0, 0, 1), 0.0025);
  EXPECT_DOUBLE_EQ(mixed.at(0, 1, 0), 4.0);
}

// ---------------------------------------------------------------------------
// Malformed input: every case must throw MocapFormatError naming the source
// and the line.

std::string with_line(const std::string& text, int line, const std::string& replacement) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  lines.at(static_cast<std::size_t>(line - 1)) = replacement;
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

std::string first_lines(const std::string& text, int count) {
  std::size_t at = 0;
  for (int i = 0; i < count; ++i) at = text.find('\n', at) + 1;
  return text.substr(0, at);
}

std::string many_markers(int count) {
  std::string names = ",,";
  for (int i = 0; i < count; ++i) names += "M" + std::to_string(i) + ",,,";
  return names;
}

struct MalformedCsv {
  const char* name;
  std::string text;
  int64_t line;
  const char* fragment;  // must appear in the message
};

std::vector<MalformedCsv> malformed_csv_cases() {
  const std::string& g = kGood;
  return {
      {"empty input", "", 1, "ends before line 1"},
      {"UTF-16", "\xFF\xFET\0r\0", 1, "UTF-16"},
      {"title missing", g.substr(g.find('\n') + 1), 1, "Trajectories"},
      {"another block first", with_line(g, 1, "Devices"), 1, "'Devices'"},
      {"two byte-order marks", "\xEF\xBB\xBF" + g, 1, "Trajectories"},
      {"text after the title", with_line(g, 1, "Trajectories,x"), 1, "unexpected 'x'"},
      {"ends after the title", first_lines(g, 1), 2, "ends before line 2"},
      {"rate not a number", with_line(g, 2, "abc"), 2, "frame rate"},
      {"rate zero", with_line(g, 2, "0"), 2, "> 0"},
      {"rate negative", with_line(g, 2, "-100"), 2, "> 0"},
      {"rate nan", with_line(g, 2, "nan"), 2, "frame rate"},
      {"rate inf", with_line(g, 2, "inf"), 2, "frame rate"},
      {"rate overflows", with_line(g, 2, "1e999"), 2, "frame rate"},
      {"rate empty", with_line(g, 2, ""), 2, "frame rate"},
      {"rate with a second value", with_line(g, 2, "100,5"), 2, "unexpected '5'"},
      {"ends after the rate", first_lines(g, 2), 3, "ends before line 3"},
      {"no marker names", with_line(g, 3, ",,,,,"), 3, "no marker names"},
      {"zero markers, empty line", with_line(g, 3, ""), 3, "no marker names"},
      {"name in a coordinate column", with_line(g, 3, ",,A,B,,"), 3, "unexpected 'B'"},
      {"text in column 1", with_line(g, 3, "X,,A,,,B,,,"), 3, "columns 1 and 2"},
      {"a name missing", with_line(g, 3, ",,A,,,,,,C,,,"), 3, "column 6 is missing"},
      {"duplicate marker", with_line(g, 3, ",,S:A,,,T:A,,,"), 3, "'A' appears twice"},
      {"name only a prefix", with_line(g, 3, ",,S:,,,B,,,"), 3, "empty after its subject prefix"},
      {"absurd marker count", with_line(g, 3, many_markers(10'001)), 3, "10001 markers"},
      {"ends after the names", first_lines(g, 3), 4, "ends before line 4"},
      {"axis line misspelt", with_line(g, 4, "Frame,SubFrame,X,Y,Z,X,Y,Z"), 4, "axis line"},
      {"axis line short", with_line(g, 4, "Frame,Sub Frame,X,Y,Z,X,Y"), 4, "has 7 columns, expected 8"},
      {"axis line wrong axis", with_line(g, 4, "Frame,Sub Frame,X,Y,Z,X,Y,Q"), 4, "expected 'Z' in column 8"},
      {"axis line too long", with_line(g, 4, "Frame,Sub Frame,X,Y,Z,X,Y,Z,X"), 4, "more than the 8 columns"},
      {"ends after the axes", first_lines(g, 4), 5, "ends before line 5"},
      {"unknown unit", with_line(g, 5, ",,mm,mm,mm,mm,mm,in"), 5, "unknown unit 'in' in column 8"},
      {"missing unit", with_line(g, 5, ",,mm,mm,mm,mm,mm,"), 5, "unknown unit ''"},
      {"unit line short", with_line(g, 5, ",,mm,mm,mm"), 5, "has 5 columns, expected 8"},
      {"unit line too long", with_line(g, 5, ",,mm,mm,mm,mm,mm,mm,mm"), 5, "more than the 8 columns"},
      {"text in unit column 1", with_line(g, 5, "x,,mm,mm,mm,mm,mm,mm"), 5, "columns 1 and 2"},
      {"ends after the units", first_lines(g, 5), 6, "no data rows"},
      {"empty line after the units", first_lines(g, 5) + "\n1,0,1,2,3,4,5,6\n", 6, "no data rows"},
      {"non-numeric cell", with_line(g, 6, "1,0,1.5,abc,3.5,4,5,6"), 6, "column 4, found 'abc'"},
      {"number with junk", with_line(g, 6, "1,0,1.5,2.5e,3.5,4,5,6"), 6, "column 4"},
      {"hexadecimal", with_line(g, 6, "1,0,0x10,2.5,3.5,4,5,6"), 6, "column 3"},
      {"quoted number", with_line(g, 6, "1,0,\"1.5\",2.5,3.5,4,5,6"), 6, "column 3"},
      {"nan cell", with_line(g, 7, "2,0,nan,2.6,3.6,,,"), 7, "column 3, found 'nan'"},
      {"infinite cell", with_line(g, 7, "2,0,1e999,2.6,3.6,,,"), 7, "column 3"},
      {"extra value", with_line(g, 6, "1,0,1.5,2.5,3.5,4,5,6,7"), 6, "more than the 8 columns"},
      {"short row", with_line(g, 7, "2,0,1.6,2.6,3.6,,"), 7, "has 7 columns, expected 8"},
      {"row of one cell", with_line(g, 7, "2"), 7, "has 1 columns"},
      {"truncated in a row", g.substr(0, g.find("2.7,") + 4), 8, "has 5 columns"},
      {"truncated in a number", g.substr(0, g.find("4.2,5.2") + 5), 8, "has 7 columns"},
      {"frame not a number", with_line(g, 6, "x,0,1.5,2.5,3.5,4,5,6"), 6, "frame number in column 1"},
      {"frame missing", with_line(g, 6, ",0,1.5,2.5,3.5,4,5,6"), 6, "frame number"},
      {"frame negative", with_line(g, 6, "-1,0,1.5,2.5,3.5,4,5,6"), 6, "frame number"},
      {"frame fractional", with_line(g, 6, "1.5,0,1.5,2.5,3.5,4,5,6"), 6, "frame number"},
      {"sub frame not a number", with_line(g, 6, "1,a,1.5,2.5,3.5,4,5,6"), 6, "sub frame"},
      {"frame repeated", with_line(g, 8, "2,0,1.7,2.7,3.7,4.2,5.2,6.2"), 8, "does not follow frame 2"},
      {"frame going back", with_line(g, 8, "1,0,1.7,2.7,3.7,4.2,5.2,6.2"), 8, "does not follow"},
      {"absurd line length", with_line(g, 6, "1,0," + std::string((16u << 20) + 10, '1')), 6, "longer than"},
  };
}

TEST(ViconCsvMalformedTest, EveryMutationFailsNamingSourceAndLine) {
  ASSERT_NO_THROW(read_text(kGood));  // the cases are mutations of a valid text
  const std::vector<MalformedCsv> cases = malformed_csv_cases();
  EXPECT_GE(cases.size(), 50u);
  for (const MalformedCsv& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      read_text(c.text, "mutant.csv");
      ADD_FAILURE() << "no error for: " << c.name;
    } catch (const MocapFormatError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.source(), "mutant.csv");
      EXPECT_EQ(e.line(), c.line) << message;
      EXPECT_EQ(e.byte_offset(), -1);
      EXPECT_EQ(message.rfind("mutant.csv:" + std::to_string(c.line) + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(c.fragment), std::string::npos) << "'" << c.fragment << "' not in: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type for " << c.name << ": " << e.what();
    }
  }
}

TEST(ViconCsvMalformedTest, EveryTruncationFailsOrKeepsWholeRows) {
  // A cut inside the header or inside a row's cells fails; a cut that leaves
  // complete rows reads those rows. (A cut inside the last number of a row
  // cannot be told from a shorter number, as in any CSV.)
  const Trial full = read_text(kGood);
  for (std::size_t size = 0; size < kGood.size(); ++size) {
    const std::string cut = kGood.substr(0, size);
    try {
      const Trial t = read_text(cut, "cut.csv");
      ASSERT_GE(t.frames, 1);
      ASSERT_LE(t.frames, 3);
      ASSERT_EQ(t.marker_names, full.marker_names);
      for (int64_t f = 0; f + 1 < t.frames; ++f) {
        for (int64_t i = 0; i < 6; ++i) {
          const auto k = static_cast<std::size_t>(f * 6 + i);
          ASSERT_TRUE((std::isnan(t.positions[k]) && std::isnan(full.positions[k])) ||
                      t.positions[k] == full.positions[k]);
        }
      }
    } catch (const MocapFormatError& e) {
      ASSERT_EQ(e.source(), "cut.csv");
      ASSERT_GE(e.line(), 1) << e.what();
    }
  }
}

TEST(ViconCsvMalformedTest, FileErrorsNameThePath) {
  TempDir dir;
  const auto expect_file_error = [](const std::string& path, const std::string& fragment) {
    try {
      read_vicon_csv_file(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_file_error(dir.file("missing.csv"), "cannot open");
  std::filesystem::create_directory(dir.file("folder.csv"));
  expect_file_error(dir.file("folder.csv"), "not a regular file");
  // A sparse file just over the limit: rejected before anything is read.
  const std::string huge = dir.file("huge.csv");
  test::write_text_file(huge, kGood);
  std::filesystem::resize_file(huge, static_cast<std::uintmax_t>(kMaxMocapFileBytes) + 1);
  expect_file_error(huge, "more than the 2147483648");
  // A malformed file names its path and line.
  const std::string bad = dir.file("bad.csv");
  test::write_text_file(bad, with_line(kGood, 2, "fast"));
  try {
    read_vicon_csv_file(bad);
    ADD_FAILURE() << "no error";
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":2: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace motion
