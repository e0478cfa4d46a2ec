// The C3D reader on files written by real capture systems
// (../shared/data/c3d-real, README there): the points, frames, rate and
// labels other readers (BTK, ezc3d, py-c3d) report, the warnings for each
// file's quirks, and the point values of the sample02 recording stored by
// three processor types.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/trial_test_support.h"

namespace motion {
namespace {

std::string real_file(const std::string& name) { return test::shared_dir() + "/data/c3d-real/" + name; }

struct RealFile {
  const char* name;
  int64_t points;
  int64_t frames;
  int64_t first_frame;
  double rate_hz;
  std::vector<std::string> warnings;  // fragments, one per warning, in order (exactly this many)
};

const std::vector<RealFile>& real_files() {
  static const std::vector<RealFile> files = {
      {"Eb015pi.c3d", 26, 450, 1, 50, {}},
      {"pc_int.c3d", 36, 89, 1, 50, {}},
      {"dec_real.c3d", 36, 89, 1, 50, {}},
      {"sgi_int.c3d",
       36,
       89,
       1,
       50,
       {"byte 5429: the offset 16129 to the next item after 'LABELS' points outside the parameter section"}},
      {"MAC_Walk1.c3d",
       49,
       151,
       1,
       60,
       {"points 15 and 26 share the label 'RKNE'; point 26 is named 'RKNE_2'", "'RANK'", "'LKNE'", "'LANK'", "'VRKN'",
        "'VLKN'", "'VRAN'", "'VLAN'", "points 30 and 42 share the label 'VMID'",
        "points 30 and 43 share the label 'VMID'; point 43 is named 'VMID_3'", "'VRTO'", "'VLTO'"}},
      {"phasespace_sample.c3d",
       40,
       701,
       1,
       30,
       {"byte 514: the parameter section header gives 0 blocks", "holds no parameters",
        "0 point labels for 40 points"}},
      {"PiG_Motion-FlatFoot-Full.c3d", 193, 315, 148, 100, {}},
      {"badParameterOffset.c3d",
       41,
       111,
       1,
       250,
       {"parameter 'UNITS' (group 1) has 128 bytes of data, which run past its item"}},
      {"shd01.c3d", 27, 237, 91, 250, {}},
      {"rehazenter_2014001_C1_01.c3d", 52, 387, 1, 100, {}},
  };
  return files;
}

TEST(C3dRealFilesTest, EveryFileReadsAsOtherReadersReadIt) {
  for (const RealFile& f : real_files()) {
    SCOPED_TRACE(f.name);
    C3dRead read;
    ASSERT_NO_THROW(read = read_c3d_file_with_warnings(real_file(f.name)));
    const Trial& t = read.trial;
    EXPECT_EQ(t.markers(), f.points);
    EXPECT_EQ(t.frames, f.frames);
    EXPECT_EQ(read.first_frame, f.first_frame);
    EXPECT_EQ(t.frame_rate_hz, f.rate_hz);
    ASSERT_EQ(t.positions.size(), static_cast<std::size_t>(f.points * f.frames * 3));
    ASSERT_EQ(read.warnings.size(), f.warnings.size());
    for (std::size_t i = 0; i < f.warnings.size(); ++i) {
      EXPECT_NE(read.warnings[i].find(f.warnings[i]), std::string::npos) << read.warnings[i];
    }
    // Unique names, and real data: most samples present, within a lab's volume.
    std::vector<std::string> names = t.marker_names;
    std::sort(names.begin(), names.end());
    EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
    int64_t present = 0;
    for (int64_t fr = 0; fr < t.frames; ++fr) {
      for (int64_t m = 0; m < t.markers(); ++m) {
        if (!t.present(fr, m)) continue;
        ++present;
        for (int a = 0; a < 3; ++a) ASSERT_LT(std::fabs(t.at(fr, m, a)), 20.0) << fr << " " << m;
      }
    }
    EXPECT_GT(present, t.frames * t.markers() / 3);
  }
}

// sample02 of c3d.org: one recording stored as Intel int16, DEC float and
// MIPS int16. Point 3 (0-based, RSK1), frame 16 (0-based), in mm.
TEST(C3dRealFilesTest, Sample02HasTheSamePointValuesInEveryProcessorFormat) {
  struct Expected {
    const char* file;
    double x, y, z;
  };
  const std::vector<Expected> expected = {{"pc_int.c3d", 384.0944, 523.5606, 311.2683},
                                          {"dec_real.c3d", 384.0944, 523.8417, 311.2683},
                                          {"sgi_int.c3d", 384.0944, 523.5606, 311.2683}};
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.file);
    const Trial t = read_c3d_file_with_warnings(real_file(e.file)).trial;
    ASSERT_EQ(t.marker_names[3], "RSK1");
    ASSERT_TRUE(t.present(16, 3));
    EXPECT_NEAR(t.at(16, 3, 0) * 1000, e.x, 1e-4);
    EXPECT_NEAR(t.at(16, 3, 1) * 1000, e.y, 1e-4);
    EXPECT_NEAR(t.at(16, 3, 2) * 1000, e.z, 1e-4);
  }
  // The two int16 files are the same numbers; the DEC floats are within one
  // scale step (POINT:SCALE 0.2812 mm) of them, with the same gaps.
  const Trial intel = read_c3d_file_with_warnings(real_file("pc_int.c3d")).trial;
  const Trial mips = read_c3d_file_with_warnings(real_file("sgi_int.c3d")).trial;
  const Trial dec = read_c3d_file_with_warnings(real_file("dec_real.c3d")).trial;
  EXPECT_EQ(intel.marker_names, mips.marker_names);
  EXPECT_EQ(intel.marker_names, dec.marker_names);
  EXPECT_TRUE(test::trials_close(intel, mips, 0.0));
  EXPECT_TRUE(test::trials_close(intel, dec, 0.2812e-3 * 1.001));
  EXPECT_FALSE(test::trials_close(intel, dec, 1e-6));  // DEC is not simply the same values
}

TEST(C3dRealFilesTest, LabelsAreNamedAsOtherReadersNameThem) {
  const Trial pig = read_c3d_file_with_warnings(real_file("PiG_Motion-FlatFoot-Full.c3d")).trial;
  for (const char* marker :
       {"LFHD", "RFHD", "LBHD", "RBHD", "C7",   "T10",  "CLAV", "STRN", "RBAK", "LSHO", "LELB", "LWRA",
        "LWRB", "LFIN", "RSHO", "RELB", "RWRA", "RWRB", "RFIN", "LASI", "RASI", "LPSI", "RPSI", "LTHI",
        "LKNE", "LTIB", "LANK", "LHEE", "LTOE", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"}) {
    EXPECT_GE(pig.marker_index(marker), 0) << marker;
  }
  const Trial shd = read_c3d_file_with_warnings(real_file("shd01.c3d")).trial;
  EXPECT_EQ(shd.marker_names[0], "RASI");  // "AbcdeFghijk:RASI", the subject prefix stripped
  const Trial bad = read_c3d_file_with_warnings(real_file("badParameterOffset.c3d")).trial;
  EXPECT_EQ(bad.marker_names.front(), "Point    1");
  EXPECT_EQ(bad.marker_names.back(), "Point   41");
  const Trial mac = read_c3d_file_with_warnings(real_file("MAC_Walk1.c3d")).trial;
  EXPECT_EQ(mac.marker_names[14], "RKNE");
  EXPECT_EQ(mac.marker_names[25], "RKNE_2");
  const Trial phasespace = read_c3d_file_with_warnings(real_file("phasespace_sample.c3d")).trial;
  EXPECT_EQ(phasespace.marker_names.front(), "point1");
  EXPECT_EQ(phasespace.marker_names.back(), "point40");
}

}  // namespace
}  // namespace motion
