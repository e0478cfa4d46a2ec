// Vicon CSV files with a time column (a tracker's frame times): read, written,
// older files unchanged, and every malformed time refused naming its line.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/mocap/formats/vicon_csv.h"

namespace motion {
namespace {

const std::string kTimed =
    "Trajectories\n"
    "30\n"
    ",,,S:A,,,S:B,,,\n"
    "Frame,Sub Frame,Time (s),X,Y,Z,X,Y,Z\n"
    ",,s,mm,mm,mm,mm,mm,mm\n"
    "1,0,0.001,1.5,2.5,3.5,4,5,6\n"
    "2,0,0.0345,1.6,2.6,3.6,,,\n"
    "4,0,0.1,1.7,2.7,3.7,4.2,5.2,6.2\n"
    "\n";

Trial read_text(const std::string& text) {
  std::istringstream in(text);
  return read_vicon_csv(in, "timed.csv");
}

std::string with_line(const std::string& text, int line, const std::string& replacement) {
  std::istringstream in(text);
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? replacement : l) + "\n";
  return out;
}

TEST(ViconCsvTimesTest, ReadsTheTimesOfATimedFile) {
  const Trial t = read_text(kTimed);
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.frame_rate_hz, 30);
  EXPECT_EQ(t.timestamps_s, (std::vector<double>{0.001, 0.0345, 0.1}));
  EXPECT_DOUBLE_EQ(t.at(2, 1, 2), 0.0062);
  EXPECT_FALSE(t.present(1, 1));
}

TEST(ViconCsvTimesTest, AFileWithoutTimesHasNone) {
  std::istringstream in("Trajectories\n100\n,,A,,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n");
  EXPECT_TRUE(read_vicon_csv(in, "plain.csv").timestamps_s.empty());
}

TEST(ViconCsvTimesTest, WritesTimesAndLeavesOutFramesWithoutPoints) {
  Trial t = Trial::empty({"A", "B"}, 4, 30);
  t.timestamps_s = {0.0, 0.034, 0.0661, 0.1002};
  for (int64_t f = 0; f < 4; ++f)
    if (f != 2)
      for (int a = 0; a < 3; ++a) t.at(f, 0, a) = 0.001 * static_cast<double>(f + a);
  std::ostringstream out;
  write_vicon_csv(out, t);
  const std::string text = out.str();
  EXPECT_NE(text.find("Frame,Sub Frame,Time (s),X,Y,Z,X,Y,Z\n,,s,mm,"), std::string::npos) << text;
  EXPECT_EQ(text.find("\n3,0,"), std::string::npos) << text;  // frame 2 (numbered 3) had no point
  const Trial back = read_text(text);
  EXPECT_EQ(back.frames, 3);
  EXPECT_EQ(back.timestamps_s, (std::vector<double>{0.0, 0.034, 0.1002}));
  EXPECT_NEAR(back.at(2, 0, 1), 0.004, 1e-9);
}

TEST(ViconCsvTimesTest, TheWriterRefusesBadTimes) {
  Trial t = Trial::empty({"A"}, 3, 30);
  t.positions.assign(9, 0.0);
  for (const std::vector<double>& times : std::vector<std::vector<double>>{
           {0.0, 0.1}, {0.0, 0.1, 0.1}, {0.0, 0.2, 0.1}, {0.0, std::numeric_limits<double>::quiet_NaN(), 0.2}}) {
    t.timestamps_s = times;
    std::ostringstream out;
    EXPECT_THROW(write_vicon_csv(out, t), std::invalid_argument);
  }
}

TEST(ViconCsvTimesTest, MalformedTimesFailNamingTheLineAndTheColumn) {
  struct Case {
    const char* name;
    std::string text;
    int64_t line;
    const char* fragment;
  };
  const std::string& g = kTimed;
  const std::vector<Case> cases = {
      {"time missing", with_line(g, 7, "2,0,,1.6,2.6,3.6,,,"), 7, "time in column 3 is missing"},
      {"time nan", with_line(g, 7, "2,0,nan,1.6,2.6,3.6,,,"), 7, "time in seconds in column 3, found 'nan'"},
      {"time infinite", with_line(g, 7, "2,0,1e999,1.6,2.6,3.6,,,"), 7, "time in seconds in column 3"},
      {"time not a number", with_line(g, 7, "2,0,abc,1.6,2.6,3.6,,,"), 7, "found 'abc'"},
      {"time repeated", with_line(g, 7, "2,0,0.001,1.6,2.6,3.6,,,"), 7, "does not follow the previous row's 0.001"},
      {"time going back", with_line(g, 8, "4,0,0.02,1.7,2.7,3.7,4.2,5.2,6.2"), 8, "times must increase"},
      {"row without its time", with_line(g, 7, "2,0,1.6,2.6,3.6,,,"), 7, "has 8 columns, expected 9"},
      {"axis line without the time", with_line(g, 4, "Frame,Sub Frame,X,Y,Z,X,Y,Z,X"), 4, "'Time (s)' in column 3"},
      {"time unit not seconds", with_line(g, 5, ",,ms,mm,mm,mm,mm,mm,mm"), 5, "unit must be 's'"},
      {"time unit missing", with_line(g, 5, ",,,mm,mm,mm,mm,mm,mm"), 5, "unit must be 's'"},
      {"names shifted by two", with_line(g, 3, ",,,,S:A,,,S:B,,,"), 3, "columns 4, 7, 10"},
      {"a time column on a plain file's axes", with_line(g, 3, ",,S:A,,,S:B,,,"), 4, "more than the 8 columns"},
  };
  ASSERT_NO_THROW(read_text(g));
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      read_text(c.text);
      ADD_FAILURE() << "no error";
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace motion
