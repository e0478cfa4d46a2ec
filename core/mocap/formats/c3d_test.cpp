// The C3D reader and writer: round trips in float and integer storage and all
// three processor types, a real Vicon export converted to C3D, files
// assembled byte by byte from the standard (independently of the writer),
// and a table of malformed files that must each fail with MocapFormatError
// naming the source and the byte offset.
#include "core/mocap/formats/c3d.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/reader_limits.h"

namespace motion {
namespace {

using test::TempDir;
using test::trials_close;

const std::vector<std::string> kNames = {"LFHD", "RFHD", "C7", "LHND", "RHND", "BOWL"};

// float32 holds ~7 significant digits: 1.5 m = 1500 mm to about 1e-4 mm.
constexpr double kFloatTolerance = 2e-7;  // metres, for |coordinates| < 2 m

unsigned char byte_at(const std::string& s, std::size_t at) { return static_cast<unsigned char>(s.at(at)); }

// Little-endian (Intel) field access for the mutation tests.
uint16_t get_u16(const std::string& s, std::size_t at) {
  return static_cast<uint16_t>(byte_at(s, at) | (byte_at(s, at + 1) << 8));
}
void set_u16(std::string& s, std::size_t at, int v) {
  s.at(at) = static_cast<char>(v & 0xff);
  s.at(at + 1) = static_cast<char>((v >> 8) & 0xff);
}
void set_f32(std::string& s, std::size_t at, float v) {
  const auto bits = std::bit_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) s.at(at + static_cast<std::size_t>(i)) = static_cast<char>((bits >> (8 * i)) & 0xff);
}

// Walks an Intel file's parameter section as the standard lays it out.
struct ItemLocation {
  std::size_t offset = 0;       // name-length byte
  std::size_t offset_word = 0;  // offset to the next item
  std::size_t data = 0;         // parameter data (after type, rank and dimensions)
};

ItemLocation find_item(const std::string& c3d, const std::string& group, const std::string& name) {
  const std::size_t start = (byte_at(c3d, 0) - 1) * 512u;
  std::map<int, std::string> groups;
  std::vector<std::pair<int, ItemLocation>> parameters;
  std::vector<std::string> parameter_names;
  for (std::size_t pos = start + 4;;) {
    const int length = std::abs(static_cast<int>(static_cast<signed char>(c3d.at(pos))));
    const int id = static_cast<signed char>(c3d.at(pos + 1));
    if (length == 0 || id == 0) break;
    const std::string item_name = c3d.substr(pos + 2, static_cast<std::size_t>(length));
    ItemLocation location;
    location.offset = pos;
    location.offset_word = pos + 2 + static_cast<std::size_t>(length);
    const std::size_t body = location.offset_word + 2;
    if (id < 0) {
      groups[-id] = item_name;
      if (name.empty() && item_name == group) return location;
    } else {
      location.data = body + 2 + byte_at(c3d, body + 1);
      parameters.emplace_back(id, location);
      parameter_names.push_back(item_name);
    }
    const uint16_t to_next = get_u16(c3d, location.offset_word);
    if (to_next == 0) break;
    pos = location.offset_word + to_next;
  }
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if (groups[parameters[i].first] == group && parameter_names[i] == name) return parameters[i].second;
  }
  throw std::runtime_error("test: no parameter " + group + ":" + name);
}

std::size_t data_of(const std::string& c3d, const std::string& group, const std::string& name) {
  return find_item(c3d, group, name).data;
}

Trial example_trial(int64_t frames = 50) {
  Trial t = test::synthetic_trial(kNames, frames, 119.88, 11, 9, {5});
  t.id = "example";
  return t;
}

// The trial's first `frames` frames.
Trial first_frames(const Trial& t, int64_t frames) {
  Trial out = t;
  out.frames = frames;
  out.positions.resize(static_cast<std::size_t>(frames * t.markers() * 3));
  return out;
}

// The value a float32 file holds for a coordinate (in mm), back in metres.
double through_float_mm(double metres) { return static_cast<double>(static_cast<float>(metres * 1000.0)) * 1e-3; }

TEST(C3dRoundTripTest, FloatStorageKeepsFloat32ValuesGapsLabelsAndRate) {
  const Trial t = example_trial();
  const std::string bytes = write_c3d(t);
  EXPECT_EQ(bytes.size() % 512, 0u);
  const Trial back = read_c3d(bytes, "memory.c3d");
  EXPECT_EQ(back.marker_names, kNames);
  EXPECT_EQ(back.frames, t.frames);
  EXPECT_EQ(back.frame_rate_hz, 119.88);  // the float 119.88f read as its shortest decimal
  EXPECT_TRUE(trials_close(back, t, kFloatTolerance));
  // Exactly the float32 values, not just close to them.
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    if (std::isnan(t.positions[i])) continue;
    ASSERT_DOUBLE_EQ(back.positions[i], through_float_mm(t.positions[i])) << i;
  }
  EXPECT_EQ(test::gap_runs(back, 5), std::vector<int64_t>{t.frames});  // BOWL: all gap
  EXPECT_FALSE(back.present(0, 0));                                    // every 9th frame of the others
  // A tolerance below float precision must fail (the comparison is not vacuous).
  EXPECT_FALSE(trials_close(back, t, 1e-12));
}

TEST(C3dRoundTripTest, IntegerStorageIsWithinHalfAScaleStep) {
  const Trial t = example_trial();
  C3dWriteOptions options;
  options.storage = C3dStorage::kInteger;
  const std::string bytes = write_c3d(t, options);
  const Trial back = read_c3d(bytes, "int.c3d");
  double max_abs_mm = 0;
  for (const double v : t.positions)
    if (!std::isnan(v)) max_abs_mm = std::max(max_abs_mm, std::fabs(v) * 1000);
  const double step_m = max_abs_mm / 32000 * 1e-3;
  EXPECT_TRUE(trials_close(back, t, 0.5 * step_m * 1.0001));
  EXPECT_FALSE(trials_close(back, t, 0.05 * step_m));  // quantised: clearly coarser than float
  EXPECT_EQ(back.frame_rate_hz, 119.88);
  // Integer storage is half the size of float storage (plus the same header and parameters).
  EXPECT_LT(bytes.size(), write_c3d(t).size());
}

TEST(C3dRoundTripTest, AllProcessorTypesReadBackTheSameTrial) {
  const Trial t = example_trial(20);
  for (const C3dStorage storage : {C3dStorage::kFloat, C3dStorage::kInteger}) {
    C3dWriteOptions intel;
    intel.storage = storage;
    const Trial reference = read_c3d(write_c3d(t, intel), "intel.c3d");
    for (const C3dProcessor processor : {C3dProcessor::kDec, C3dProcessor::kMips}) {
      SCOPED_TRACE(static_cast<int>(processor));
      C3dWriteOptions options = intel;
      options.processor = processor;
      const std::string bytes = write_c3d(t, options);
      EXPECT_EQ(byte_at(bytes, 512 + 3), static_cast<int>(processor));
      EXPECT_TRUE(trials_close(read_c3d(bytes, "other.c3d"), reference, 0.0));
    }
  }
}

TEST(C3dRoundTripTest, MetresSubjectPrefixAndFirstFrame) {
  const Trial t = example_trial(10);
  C3dWriteOptions options;
  options.millimetres = false;
  options.subject = "P04";
  options.first_frame = 100;
  const std::string bytes = write_c3d(t, options);
  EXPECT_NE(bytes.find("P04:LFHD"), std::string::npos);
  EXPECT_EQ(get_u16(bytes, 6), 100);  // header word 4: first frame
  EXPECT_EQ(get_u16(bytes, 8), 109);  // word 5: last frame
  const Trial back = read_c3d(bytes, "m.c3d");
  EXPECT_EQ(back.marker_names, kNames);  // prefix stripped
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    if (std::isnan(t.positions[i])) continue;
    ASSERT_EQ(back.positions[i], static_cast<double>(static_cast<float>(t.positions[i])));
  }
}

TEST(C3dRoundTripTest, MoreThan255MarkersUseLabels2) {
  std::vector<std::string> names;
  for (int i = 0; i < 300; ++i) names.push_back("M" + std::to_string(1000 + i));
  const Trial t = test::synthetic_trial(names, 3, 60, 2);
  const std::string bytes = write_c3d(t);
  EXPECT_NO_THROW(find_item(bytes, "POINT", "LABELS2"));
  const Trial back = read_c3d(bytes, "many.c3d");
  EXPECT_EQ(back.marker_names, names);
  EXPECT_TRUE(trials_close(back, t, kFloatTolerance));
}

TEST(C3dRoundTripTest, MoreThan65535FramesUseAFloatFrameCount) {
  const Trial t = test::synthetic_trial({"A"}, 70'000, 1000, 4, 0);
  const std::string bytes = write_c3d(t);
  EXPECT_EQ(get_u16(bytes, 8), 65535);  // the header's last frame saturates
  const Trial back = read_c3d(bytes, "long.c3d");
  EXPECT_EQ(back.frames, 70'000);
  EXPECT_TRUE(trials_close(back, t, kFloatTolerance));
}

TEST(C3dRoundTripTest, FilesAreWrittenAtomicallyAndReadWithTheStemAsId) {
  TempDir dir;
  const std::string path = dir.file("P02_T07.c3d");
  const Trial t = example_trial(12);
  write_c3d_file(path, t);
  const Trial back = read_c3d_file(path);
  EXPECT_EQ(back.id, "P02_T07");
  EXPECT_TRUE(trials_close(back, t, kFloatTolerance));
}

TEST(C3dRealDataTest, AViconExportConvertedToC3dReadsBackEqual) {
  const Trial csv = read_vicon_csv_file(test::vicon_ue_adl_file("ADL001DL1.csv"));
  ASSERT_EQ(csv.markers(), 49);
  TempDir dir;
  for (const C3dStorage storage : {C3dStorage::kFloat, C3dStorage::kInteger}) {
    SCOPED_TRACE(storage == C3dStorage::kFloat ? "float" : "integer");
    C3dWriteOptions options;
    options.storage = storage;
    options.subject = "ADL001";
    const std::string path = dir.file("ADL001DL1.c3d");
    write_c3d_file(path, csv, options);
    const Trial c3d = read_c3d_file(path);
    EXPECT_EQ(c3d.id, "ADL001DL1");
    EXPECT_EQ(c3d.frame_rate_hz, 100.0);
    EXPECT_EQ(c3d.frames, 836);
    EXPECT_TRUE(trials_close(c3d, csv, 1e-4));  // gaps (the calibration markers) included
    EXPECT_EQ(test::gap_runs(c3d, c3d.marker_index("RGTH")), std::vector<int64_t>{836});
  }
}

// ---------------------------------------------------------------------------
// Files assembled byte by byte from the standard, without the writer.

class Assembler {
 public:
  Assembler(bool big_endian, bool vax_floats) : big_endian_(big_endian), vax_(vax_floats) {}

  Assembler& u8(int v) {
    bytes_ += static_cast<char>(v & 0xff);
    return *this;
  }
  Assembler& u16(int v) {
    const auto w = static_cast<uint16_t>(v);
    if (big_endian_) return u8(w >> 8).u8(w & 0xff);
    return u8(w & 0xff).u8(w >> 8);
  }
  Assembler& f32(float v) {
    if (vax_) {
      // VAX F encodings, by hand: exponent biased by 128 for a mantissa in [0.5, 1).
      const std::map<float, std::string> vax = {{0.5f, std::string("\x00\x40\x00\x00", 4)},
                                                {3.0f, std::string("\x40\x41\x00\x00", 4)},
                                                {50.0f, std::string("\x48\x43\x00\x00", 4)},
                                                {100.0f, std::string("\xC8\x43\x00\x00", 4)}};
      bytes_ += vax.at(v);
      return *this;
    }
    const auto bits = std::bit_cast<uint32_t>(v);
    if (big_endian_) return u16(static_cast<int>(bits >> 16)).u16(static_cast<int>(bits & 0xffff));
    return u16(static_cast<int>(bits & 0xffff)).u16(static_cast<int>(bits >> 16));
  }
  Assembler& text(std::string_view s) {
    bytes_ += s;
    return *this;
  }
  Assembler& pad_to(std::size_t size, int fill = 0) {
    bytes_.resize(size, static_cast<char>(fill));
    return *this;
  }
  // A group (id < 0) or parameter (id > 0): name length (negative = locked),
  // id, name, offset to the next item (0 = last), body.
  Assembler& item(int id, const std::string& name, const std::string& body, bool locked = false, bool last = false) {
    u8(locked ? -static_cast<int>(name.size()) : static_cast<int>(name.size()));
    u8(id);
    text(name);
    u16(last ? 0 : static_cast<int>(2 + body.size()));
    return text(body);
  }
  Assembler sub() const { return Assembler(big_endian_, vax_); }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  bool vax_;
  std::string bytes_;
};

struct HandMadeOptions {
  int processor = 84;
  bool float_frame_count = false;
  float frame_count = 3;
  int header_last_frame = 12;
};

// Two points LFHD and C7 (labels "Sub:LFHD", "Sub:C7" and an unused third),
// 3 frames numbered 10-12, integer storage with scale 0.5 in metres, 50 Hz,
// 2 analog channels x 2 samples per frame, the data in block 4 after an
// unused block 3, parameters before their group, a locked name, a byte
// parameter in a third group, and no padding after the data.
std::string hand_made_c3d(const HandMadeOptions& o = {}) {
  const bool big = o.processor == 86;
  const bool vax = o.processor == 85;
  Assembler file(big, vax);
  file.u8(2).u8(0x50);
  file.u16(2).u16(4).u16(10).u16(o.header_last_frame).u16(0).f32(0.5f).u16(4).u16(2).f32(50.0f);
  file.pad_to(512);

  file.u8(0xAB).u8(0xCD).u8(1).u8(o.processor);  // the first two bytes are to be ignored
  const auto body = [&]() { return file.sub(); };
  file.item(1, "USED", body().u8(2).u8(0).u16(2).u8(0).bytes(), /*locked=*/true);
  file.item(-1, "POINT", body().u8(4).text("pnts").bytes());
  file.item(1, "LABELS", body().u8(-1).u8(2).u8(8).u8(3).text("Sub:LFHDSub:C7  EXTRA   ").u8(0).bytes());
  file.item(1, "SCALE", body().u8(4).u8(0).f32(0.5f).u8(0).bytes());
  file.item(1, "RATE", body().u8(4).u8(0).f32(50.0f).u8(0).bytes());
  file.item(1, "DATA_START", body().u8(2).u8(0).u16(4).u8(0).bytes());
  if (o.float_frame_count) {
    file.item(1, "FRAMES", body().u8(4).u8(0).f32(o.frame_count).u8(0).bytes());
  } else {
    file.item(1, "FRAMES", body().u8(2).u8(0).u16(static_cast<int>(o.frame_count)).u8(0).bytes());
  }
  file.item(1, "UNITS", body().u8(-1).u8(1).u8(1).text("m").u8(6).text("metres").bytes());
  file.item(-3, "TRIAL", body().u8(0).bytes());
  file.item(3, "FLAGS", body().u8(1).u8(1).u8(3).u8(7).u8(8).u8(9).u8(0).bytes());
  file.item(-2, "ANALOG", body().u8(0).bytes());
  file.item(2, "USED", body().u8(2).u8(0).u16(2).u8(0).bytes());
  file.item(2, "RATE", body().u8(4).u8(0).f32(100.0f).u8(0).bytes(), false, /*last=*/true);
  file.pad_to(1024);
  file.pad_to(1536, 0xEE);  // block 3: not data

  for (int f = 0; f < 3; ++f) {
    file.u16(100 + f).u16(-200).u16(300).u16(0x0503);  // cameras 1 and 3, residual 3 x scale
    if (f == 1) {
      file.u16(999).u16(999).u16(999).u16(-1);  // invalid
    } else {
      file.u16(10).u16(20).u16(30 * f).u16(0);
    }
    for (int a = 0; a < 4; ++a) file.u16(0x7777);  // analog samples, skipped
  }
  return file.bytes();
}

void expect_hand_made_trial(const Trial& t) {
  EXPECT_EQ(t.marker_names, (std::vector<std::string>{"LFHD", "C7"}));
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.frame_rate_hz, 50.0);
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(t.present(f, 0));
    EXPECT_DOUBLE_EQ(t.at(f, 0, 0), 0.5 * (100 + f));  // int16 x 0.5, in metres
    EXPECT_DOUBLE_EQ(t.at(f, 0, 1), -100.0);
    EXPECT_DOUBLE_EQ(t.at(f, 0, 2), 150.0);
    if (f == 1) {
      EXPECT_FALSE(t.present(f, 1));
      for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isnan(t.at(f, 1, a)));
    } else {
      EXPECT_DOUBLE_EQ(t.at(f, 1, 0), 5.0);
      EXPECT_DOUBLE_EQ(t.at(f, 1, 1), 10.0);
      EXPECT_DOUBLE_EQ(t.at(f, 1, 2), 15.0 * f);
    }
  }
}

TEST(C3dHandMadeFileTest, ReadsIntegerDataWithAnalogSamplesOnEveryProcessor) {
  for (const int processor : {84, 85, 86}) {
    SCOPED_TRACE(processor);
    HandMadeOptions options;
    options.processor = processor;
    const std::string bytes = hand_made_c3d(options);
    EXPECT_EQ(bytes.size(), 1536u + 3 * 24);
    expect_hand_made_trial(read_c3d(bytes, "hand.c3d"));
  }
}

TEST(C3dHandMadeFileTest, ReadsAFloatFrameCount) {
  HandMadeOptions options;
  options.float_frame_count = true;
  expect_hand_made_trial(read_c3d(hand_made_c3d(options), "hand.c3d"));
}

TEST(C3dHandMadeFileTest, RejectsAbsurdFrameCounts) {
  HandMadeOptions options;
  options.float_frame_count = true;
  options.frame_count = 2e7f;
  options.header_last_frame = 65535;  // saturated: the parameter is believed, up to the limit
  try {
    read_c3d(hand_made_c3d(options), "hand.c3d");
    ADD_FAILURE() << "no error";
  } catch (const MocapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the 10000000"), std::string::npos) << e.what();
    EXPECT_GT(e.byte_offset(), 512);
  }
  // Within the limit but beyond the file: the 3 frames stored, with a warning.
  options.frame_count = 1000;
  const C3dRead read = read_c3d_with_warnings(hand_made_c3d(options), "hand.c3d");
  expect_hand_made_trial(read.trial);
  ASSERT_EQ(read.warnings.size(), 1u);
  EXPECT_NE(read.warnings[0].find("1000 frames of 24 bytes"), std::string::npos) << read.warnings[0];
}

// ---------------------------------------------------------------------------
// Quirks of real files, made in a valid one: each is read with a warning.

struct ToleratedC3d {
  const char* name;
  std::function<void(std::string&)> mutate;
  const char* warning;                      // must appear in one warning
  std::function<void(const Trial&)> check;  // the trial read
};

std::vector<ToleratedC3d> tolerated_c3d_cases(const std::string& good, const Trial& written) {
  const std::size_t labels = data_of(good, "POINT", "LABELS");
  const std::size_t width = byte_at(good, labels - 2);
  const auto same = [written](const Trial& t) { EXPECT_TRUE(trials_close(t, written, kFloatTolerance)); };
  const auto same_data = [written](const Trial& t) {
    Trial renamed = t;
    renamed.marker_names = written.marker_names;
    EXPECT_TRUE(trials_close(renamed, written, kFloatTolerance));
  };
  const auto named = [same_data](std::vector<std::string> names) {
    return [same_data, names](const Trial& t) {
      EXPECT_EQ(t.marker_names, names);
      same_data(t);
    };
  };
  const std::size_t point_group = find_item(good, "POINT", "").offset_word;
  return {
      {"next-item offset outside the section", [=](std::string& s) { set_u16(s, point_group, 0x7fff); },
       "points outside the parameter section", same},
      {"next-item offset too small", [=](std::string& s) { set_u16(s, point_group, 1); },
       "points outside the parameter section", same},
      {"next-item offset to the middle of an item",
       [=](std::string& s) { set_u16(s, point_group, get_u16(good, point_group) + 3); }, "where no group or parameter",
       same},
      {"next-item offset byte-swapped (a MIPS writer's)",
       [&good](std::string& s) {
         const std::size_t at = find_item(good, "POINT", "LABELS").offset_word;
         set_u16(s, at, ((get_u16(good, at) & 0xff) << 8) | (get_u16(good, at) >> 8));
       },
       "where the item's content ends", same},
      {"unknown parameter type: the header's point count",
       [&good](std::string& s) { s[find_item(good, "POINT", "USED").offset_word + 2] = 3; }, "data type 3", same},
      {"too many dimensions", [&good](std::string& s) { s[find_item(good, "POINT", "USED").offset_word + 3] = 9; },
       "9 dimensions", same},
      {"parameter block count 0", [](std::string& s) { s[514] = 0; }, "gives 0 blocks", same},
      {"parameter block count running into the data: the header's data start wins",
       [](std::string& s) { s[514] = static_cast<char>(200); }, "run into the data section at block", same},
      {"POINT:DATA_START 0: the header's data block",
       [&good](std::string& s) { set_u16(s, data_of(good, "POINT", "DATA_START"), 0); }, "POINT:DATA_START is 0", same},
      {"frame count disagrees: the header wins",
       [&good](std::string& s) { set_u16(s, data_of(good, "POINT", "FRAMES"), 5); },
       "POINT:FRAMES is 5 frames but the header's frames 1 to 10 are 10", same},
      {"duplicate labels", [=](std::string& s) { s.replace(labels + width, width, s.substr(labels, width)); },
       "points 1 and 2 share the label 'LFHD'", named({"LFHD", "LFHD_2", "C7", "LHND", "RHND", "BOWL"})},
      {"three equal labels",
       [=](std::string& s) {
         for (int k = 1; k < 3; ++k) s.replace(labels + k * width, width, s.substr(labels, width));
       },
       "point 3 is named 'LFHD_3'", named({"LFHD", "LFHD_2", "LFHD_3", "LHND", "RHND", "BOWL"})},
      {"empty label", [=](std::string& s) { s.replace(labels + 2 * width, width, std::string(width, ' ')); },
       "the label of point 3 is empty; it is named 'point3'",
       named({"LFHD", "RFHD", "point3", "LHND", "RHND", "BOWL"})},
      {"labels missing",
       [&good](std::string& s) { s.replace(find_item(good, "POINT", "LABELS").offset + 2, 6, "LABELX"); },
       "0 point labels for 6 points", named({"point1", "point2", "point3", "point4", "point5", "point6"})},
      {"label data runs past its item", [=](std::string& s) { s[labels - 1] = static_cast<char>(250); },
       "run past its item", named({"point1", "point2", "point3", "point4", "point5", "point6"})},
      {"POINT group renamed: the header alone",
       [&good](std::string& s) { s.replace(find_item(good, "POINT", "").offset + 2, 5, "POINX"); },
       "are named by their index", named({"point1", "point2", "point3", "point4", "point5", "point6"})},
      {"no parameters at all: the header alone", [](std::string& s) { s[516] = 0; }, "holds no parameters",
       named({"point1", "point2", "point3", "point4", "point5", "point6"})},
  };
}

TEST(C3dToleratedTest, EveryQuirkIsReadWithAWarning) {
  const Trial written = example_trial(10);
  const std::string good = write_c3d(written);
  ASSERT_TRUE(read_c3d_with_warnings(good, "good.c3d").warnings.empty());
  for (const ToleratedC3d& c : tolerated_c3d_cases(good, written)) {
    SCOPED_TRACE(c.name);
    std::string bytes = good;
    c.mutate(bytes);
    ASSERT_NE(bytes, good);
    C3dRead read;
    ASSERT_NO_THROW(read = read_c3d_with_warnings(bytes, "quirk.c3d"));
    std::string all;
    for (const std::string& w : read.warnings) all += w + "\n";
    EXPECT_NE(all.find(c.warning), std::string::npos) << "'" << c.warning << "' not in:\n" << all;
    EXPECT_EQ(all.rfind("byte ", 0) == 0 || all.rfind("the file has", 0) == 0, true) << all;
    c.check(read.trial);
  }
}

TEST(C3dToleratedTest, DataCutShortKeepsTheCompleteFrames) {
  const Trial written = example_trial(10);
  const std::string good = write_c3d(written);
  const std::size_t data_start = (get_u16(good, 16) - 1) * 512u;
  const std::string cut = good.substr(0, data_start + 6 * 16 * 3 + 20);  // 3 frames and part of a 4th
  const C3dRead read = read_c3d_with_warnings(cut, "cut.c3d");
  EXPECT_EQ(read.trial.frames, 3);
  EXPECT_TRUE(trials_close(read.trial, first_frames(written, 3), kFloatTolerance));
  ASSERT_EQ(read.warnings.size(), 1u);
  EXPECT_NE(read.warnings[0].find("the 3 complete frames it stores are read"), std::string::npos) << read.warnings[0];
}

TEST(C3dToleratedTest, ASaturatedHeaderFrameRangeGivesWayToTheParameter) {
  HandMadeOptions options;
  options.header_last_frame = 65535;  // saturated: POINT:FRAMES (3) is read
  options.frame_count = 3;
  const C3dRead read = read_c3d_with_warnings(hand_made_c3d(options), "hand.c3d");
  expect_hand_made_trial(read.trial);
  EXPECT_TRUE(read.warnings.empty());
  EXPECT_EQ(read.first_frame, 10);
}

TEST(C3dToleratedTest, AnEmptyHeaderFrameRangeGivesWayToTheParameter) {
  HandMadeOptions options;
  options.header_last_frame = 9;  // before the first frame, 10
  const C3dRead read = read_c3d_with_warnings(hand_made_c3d(options), "hand.c3d");
  expect_hand_made_trial(read.trial);
  ASSERT_EQ(read.warnings.size(), 1u);
  EXPECT_NE(read.warnings[0].find("the header's frames 10 to 9 are none"), std::string::npos) << read.warnings[0];
}

TEST(C3dToleratedTest, WarningsOfTheReadersWithoutAListGoToTheLog) {
  std::string bytes = write_c3d(example_trial(4));
  bytes[514] = 0;  // 0 blocks
  std::ostringstream log;
  std::streambuf* saved = std::clog.rdbuf(log.rdbuf());
  const Trial t = read_c3d(bytes, "logged.c3d");
  std::clog.rdbuf(saved);
  EXPECT_EQ(t.frames, 4);
  EXPECT_EQ(log.str().rfind("logged.c3d: warning: byte 514: the parameter section header gives 0 blocks", 0), 0u)
      << log.str();
}

// ---------------------------------------------------------------------------
// Malformed files: mutations of a valid one.

struct MalformedC3d {
  const char* name;
  std::function<void(std::string&)> mutate;
  const char* fragment;  // must appear in the message
  int64_t offset = -2;   // expected byte offset; -2: any >= 0
};

std::vector<MalformedC3d> malformed_c3d_cases(const std::string& good) {
  const std::size_t data_start = (get_u16(good, 16) - 1) * 512u;
  const auto point_param = [&good](const char* name) { return data_of(good, "POINT", name); };
  const auto set_points = [point_param](std::string& s, int n) {
    set_u16(s, 2, n);
    set_u16(s, point_param("USED"), n);
  };
  const auto set_data_start = [point_param](std::string& s, int block) {
    set_u16(s, 16, block);
    set_u16(s, point_param("DATA_START"), block);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  return {
      {"empty file", [](std::string& s) { s.clear(); }, "512-byte header", 0},
      {"cut in the header", [](std::string& s) { s.resize(100); }, "512-byte header", 100},
      {"one byte short of a header", [](std::string& s) { s.resize(511); }, "512-byte header", 511},
      {"cut in the parameter header", [](std::string& s) { s.resize(514); }, "parameter section header", 514},
      {"cut in the parameters", [](std::string& s) { s.resize(700); }, "parameter section (", 700},
      {"cut before the data", [=](std::string& s) { s.resize(data_start); }, "truncated data", -2},
      {"bad magic", [](std::string& s) { s[1] = 0x51; }, "not a C3D file", 1},
      {"processor type 83", [](std::string& s) { s[515] = 83; }, "unknown processor type 83", 515},
      {"processor type 87", [](std::string& s) { s[515] = 87; }, "unknown processor type 87", 515},
      {"parameter pointer 0", [](std::string& s) { s[0] = 0; }, "parameter section pointer", 0},
      {"parameter pointer 1", [](std::string& s) { s[0] = 1; }, "parameter section pointer", 0},
      {"parameter pointer past the end", [](std::string& s) { s[0] = static_cast<char>(200); },
       "parameter section header", -2},
      {"parameter block count past the end, no data block in the header",
       [](std::string& s) {
         s[514] = static_cast<char>(200);
         set_u16(s, 16, 0);
       },
       "parameter section (200 blocks", -2},
      {"no points", [=](std::string& s) { set_points(s, 0); }, "no 3-D points (POINT:USED is 0)", 2},
      {"analog only",
       [=](std::string& s) {
         set_points(s, 0);
         set_u16(s, data_of(good, "ANALOG", "USED"), 3);
       },
       "no 3-D points; 3 analog channels", 2},
      {"analog only, no parameters",
       [=](std::string& s) {
         set_points(s, 0);
         set_u16(s, 4, 8);   // header word 3: 8 analog samples per frame
         set_u16(s, 18, 2);  // word 10: 2 per channel
         s.replace(find_item(good, "POINT", "").offset + 2, 5, "POINX");
         s.replace(find_item(good, "ANALOG", "").offset + 2, 6, "ANALOX");
       },
       "no 3-D points; 4 analog channels", 2},
      {"cut in the first frame", [=](std::string& s) { s.resize(data_start + 6 * 16 - 1); }, "frame 1 is incomplete",
       -2},
      {"header point count disagrees", [](std::string& s) { set_u16(s, 2, 5); }, "POINT:USED is 6 but the header", -2},
      {"absurd point count", [=](std::string& s) { set_points(s, 20'000); }, "more than the 10000", 2},
      {"data start past the end", [=](std::string& s) { set_data_start(s, 200); }, "beyond the end of the file", -2},
      {"data start inside the parameters", [=](std::string& s) { set_data_start(s, 2); },
       "does not start after the parameter section", -2},
      {"data start disagrees with the header",
       [=](std::string& s) { set_u16(s, point_param("DATA_START"), get_u16(s, 16) + 1); }, "but the header", -2},
      {"rate zero", [=](std::string& s) { set_f32(s, point_param("RATE"), 0); }, "frame rate", -2},
      {"rate negative", [=](std::string& s) { set_f32(s, point_param("RATE"), -100); }, "frame rate", -2},
      {"rate NaN", [=](std::string& s) { set_f32(s, point_param("RATE"), nan); }, "frame rate", -2},
      {"scale zero",
       [=](std::string& s) {
         set_f32(s, 12, 0);
         set_f32(s, point_param("SCALE"), 0);
       },
       "non-zero", -2},
      {"scale NaN",
       [=](std::string& s) {
         set_f32(s, 12, nan);
         set_f32(s, point_param("SCALE"), nan);
       },
       "non-zero", -2},
      {"scale sign disagrees with the header", [=](std::string& s) { set_f32(s, point_param("SCALE"), 0.1f); },
       "disagree", -2},
      {"unknown units", [=](std::string& s) { s.replace(point_param("UNITS"), 2, "in"); }, "unknown POINT:UNITS 'in'",
       -2},
      {"no frames",
       [=](std::string& s) {
         set_u16(s, 8, 0);
         set_u16(s, point_param("FRAMES"), 0);
       },
       "no frames", -2},
  };
}

TEST(C3dMalformedTest, EveryMutationFailsNamingSourceAndByteOffset) {
  const std::string good = write_c3d(example_trial(10));
  ASSERT_NO_THROW(read_c3d(good, "good.c3d"));  // the cases are mutations of a valid file
  const std::vector<MalformedC3d> cases = malformed_c3d_cases(good);
  EXPECT_GE(cases.size(), 28u);
  for (const MalformedC3d& c : cases) {
    SCOPED_TRACE(c.name);
    std::string bytes = good;
    c.mutate(bytes);
    ASSERT_NE(bytes, good);
    try {
      read_c3d(bytes, "mutant.c3d");
      ADD_FAILURE() << "no error for: " << c.name;
    } catch (const MocapFormatError& e) {
      const std::string message = e.what();
      EXPECT_EQ(e.source(), "mutant.c3d");
      EXPECT_EQ(e.line(), -1);
      EXPECT_GE(e.byte_offset(), 0) << message;
      EXPECT_LE(e.byte_offset(), static_cast<int64_t>(bytes.size())) << message;
      if (c.offset != -2) {
        EXPECT_EQ(e.byte_offset(), c.offset) << message;
      }
      EXPECT_EQ(message.rfind("mutant.c3d (byte " + std::to_string(e.byte_offset()) + "): ", 0), 0u) << message;
      EXPECT_NE(message.find(c.fragment), std::string::npos) << "'" << c.fragment << "' not in: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type for " << c.name << ": " << e.what();
    }
  }
}

TEST(C3dMalformedTest, EveryTruncationFailsOrKeepsTheCompleteFrames) {
  const Trial t = example_trial(10);
  const std::string good = write_c3d(t);
  const std::size_t data_start = (get_u16(good, 16) - 1) * 512u;
  const std::size_t frame_bytes = 6 * 16;
  for (std::size_t size = 0; size < good.size(); ++size) {
    try {
      const C3dRead back = read_c3d_with_warnings(std::string_view(good).substr(0, size), "cut.c3d");
      ASSERT_GE(size, data_start + frame_bytes) << "a file cut at " << size << " was read";
      const auto complete = static_cast<int64_t>(std::min<std::size_t>(10, (size - data_start) / frame_bytes));
      ASSERT_EQ(back.trial.frames, complete);
      ASSERT_TRUE(trials_close(back.trial, first_frames(t, complete), kFloatTolerance));
      if (complete < 10) {
        ASSERT_EQ(back.warnings.size(), 1u);
        ASSERT_NE(back.warnings[0].find("the " + std::to_string(complete) + " complete frames it stores are read"),
                  std::string::npos)
            << back.warnings[0];
      } else {
        ASSERT_TRUE(back.warnings.empty()) << back.warnings[0];
      }
    } catch (const MocapFormatError& e) {
      ASSERT_LT(size, data_start + frame_bytes) << e.what();
      ASSERT_EQ(e.byte_offset(), static_cast<int64_t>(size)) << e.what();  // the first byte missing
    }
  }
}

TEST(C3dMalformedTest, RandomCorruptionGivesATrialOrAFormatErrorNeverAnythingElse) {
  const std::string good = write_c3d(example_trial(10));
  std::mt19937_64 rng(20260101);
  std::uniform_int_distribution<std::size_t> where(0, good.size() - 1);
  std::uniform_int_distribution<int> value(0, 255);
  std::uniform_int_distribution<int> flips(1, 4);
  int rejected = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::string bytes = good;
    // Most flips land in the header and parameters, where the structure is.
    for (int k = flips(rng); k > 0; --k)
      bytes[where(rng) % (trial % 2 == 0 ? 1024 : bytes.size())] = static_cast<char>(value(rng));
    try {
      const Trial back = read_c3d_with_warnings(bytes, "fuzz.c3d").trial;
      ASSERT_EQ(back.positions.size(), static_cast<std::size_t>(back.frames * back.markers() * 3));
    } catch (const MocapFormatError& e) {
      ASSERT_GE(e.byte_offset(), 0) << e.what();
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "corruption " << trial << " threw a " << typeid(e).name() << ": " << e.what();
    }
  }
  EXPECT_GT(rejected, 100);  // the corruptions do hit the structure
}

TEST(C3dMalformedTest, ATextFileIsNotAC3dFile) {
  EXPECT_THROW(read_c3d(test::read_text_file(test::vicon_ue_adl_file("ADL001_static.csv")), "static.csv"),
               MocapFormatError);
}

TEST(C3dMalformedTest, FileErrorsNameThePath) {
  TempDir dir;
  const std::string missing = dir.file("missing.c3d");
  try {
    read_c3d_file(missing);
    ADD_FAILURE() << "no error";
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(e.source(), missing);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  const std::string huge = dir.file("huge.c3d");
  test::write_text_file(huge, write_c3d(example_trial(3)));
  std::filesystem::resize_file(huge, static_cast<std::uintmax_t>(kMaxMocapFileBytes) + 1);  // sparse
  EXPECT_THROW(read_c3d_file(huge), MocapFormatError);
}

}  // namespace
}  // namespace motion
