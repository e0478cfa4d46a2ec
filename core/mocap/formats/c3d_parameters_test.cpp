// The parameter section walk: groups and parameters in any order, values,
// and the recovery from broken offsets and damaged parameters, each with its
// warning; the walk never leaves the section.
#include "core/mocap/formats/c3d_parameters.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/mocap/format_error.h"

namespace motion::c3d {
namespace {

// A section of items in one byte order, from byte 0 (a 4-byte header first).
class SectionBuilder {
 public:
  explicit SectionBuilder(bool big_endian = false) : big_(big_endian) { bytes_ = std::string("\x01\x50\x01\x54", 4); }

  // A group (id < 0) or parameter (id > 0); to_next -1: the real distance.
  SectionBuilder& item(int id, const std::string& name, const std::string& body, int to_next = -1) {
    bytes_ += static_cast<char>(name.size());
    bytes_ += static_cast<char>(static_cast<signed char>(id));
    bytes_ += name;
    u16(to_next < 0 ? static_cast<int>(2 + body.size()) : to_next);
    bytes_ += body;
    return *this;
  }
  SectionBuilder& int16(int group, const std::string& name, int value, int to_next = -1) {
    return item(group, name, std::string("\x02\x00", 2) + word(value) + std::string(1, '\0'), to_next);
  }
  SectionBuilder& group(int id, const std::string& name) { return item(-id, name, std::string("\x03grp", 4)); }
  SectionBuilder& raw(const std::string& s) {
    bytes_ += s;
    return *this;
  }
  std::string section(std::size_t size = 512) const {
    std::string out = bytes_;
    out.resize(size, '\0');
    return out;
  }
  std::size_t size() const { return bytes_.size(); }
  std::string word(int v) const {
    const auto w = static_cast<uint16_t>(v);
    std::string out;
    out += static_cast<char>(big_ ? w >> 8 : w & 0xff);
    out += static_cast<char>(big_ ? w & 0xff : w >> 8);
    return out;
  }

 private:
  void u16(int v) { bytes_ += word(v); }
  bool big_;
  std::string bytes_;
};

struct Read {
  std::string bytes;
  Codec codec;
  std::string source = "section.c3d";
  ParameterSection section;
  std::vector<std::string> warnings;

  explicit Read(std::string b, C3dProcessor processor = C3dProcessor::kIntel)
      : bytes(std::move(b)),
        codec(processor),
        section(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), source, codec) {
    section.read(0, bytes.size(), warnings);
  }
  int64_t value(const std::string& group, const std::string& name) const {
    const Parameter* p = section.find(group, name);
    return p == nullptr ? -1 : static_cast<int64_t>(section.count_value(*p));
  }
};

TEST(C3dParametersTest, ReadsGroupsAndParametersInAnyOrder) {
  SectionBuilder b;
  b.int16(1, "USED", 7).group(1, "POINT").group(2, "ANALOG").int16(2, "used", 3);
  b.item(1, "LABELS", std::string("\xff\x02\x02\x02", 4) + "A B " + std::string(1, '\0'), 0);
  const Read r(b.section());
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_EQ(r.value("ANALOG", "USED"), 3);  // names are upper-cased
  const Parameter* labels = r.section.find("POINT", "LABELS");
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(r.section.strings(*labels), (std::vector<std::string>{"A ", "B "}));
  EXPECT_EQ(r.section.qualified(*labels), "POINT:LABELS");
  EXPECT_EQ(r.section.find("POINT", "RATE"), nullptr);
  EXPECT_EQ(r.section.find("TRIAL", "USED"), nullptr);
}

TEST(C3dParametersTest, AnOffsetOutsideTheSectionIsReplacedByTheItemsEnd) {
  SectionBuilder b;
  b.group(1, "POINT").int16(1, "USED", 7, 0x3f01).int16(1, "FRAMES", 9);
  const Read r(b.section());
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_EQ(r.value("POINT", "FRAMES"), 9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "byte 23: the offset 16129 to the next item after 'USED' points outside the parameter section (bytes 0 to "
            "512); read on at byte 30, where the item's content ends");
}

TEST(C3dParametersTest, AMipsOffsetStoredLittleEndianIsRecovered) {
  SectionBuilder b(/*big_endian=*/true);
  b.group(1, "POINT");
  const std::size_t at = b.size();
  b.int16(1, "USED", 7).int16(1, "FRAMES", 9).int16(1, "SCALE", 2, 0);
  std::string bytes = b.section();
  bytes[at + 6] = 7;  // the offset word 7, little-endian: 0x0700 when read big-endian
  bytes[at + 7] = 0;
  const Read r(bytes, C3dProcessor::kMips);
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_EQ(r.value("POINT", "FRAMES"), 9);
  EXPECT_EQ(r.value("POINT", "SCALE"), 2);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("the offset 1792 to the next item after 'USED'"), std::string::npos) << r.warnings[0];
}

TEST(C3dParametersTest, AnOffsetIntoTheMiddleOfAnItemIsRecovered) {
  SectionBuilder b;
  b.group(1, "POINT").int16(1, "USED", 7, 9).int16(1, "FRAMES", 9);  // 9: 2 bytes short of FRAMES
  const Read r(b.section());
  EXPECT_EQ(r.value("POINT", "FRAMES"), 9);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("points to byte 32, where no group or parameter starts"), std::string::npos)
      << r.warnings[0];
}

TEST(C3dParametersTest, WhenNoItemCanBeFoundTheWalkStopsKeepingWhatItRead) {
  SectionBuilder b;
  b.group(1, "POINT").int16(1, "USED", 7).int16(1, "FRAMES", 9, 0x3f01).raw("\x05\x01\x01\x02");  // binary junk
  b.int16(1, "RATE", 50);
  const Read r(b.section());
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_EQ(r.value("POINT", "FRAMES"), 9);
  EXPECT_EQ(r.value("POINT", "RATE"), -1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no item starts where its content ends; the parameters after it are not read"),
            std::string::npos)
      << r.warnings[0];
}

TEST(C3dParametersTest, ADamagedParameterIsSkippedAndTheWalkGoesOn) {
  SectionBuilder b;
  b.group(1, "POINT");
  b.item(1, "UNITS", std::string("\xff\x02\x04\x20", 4) + "mm  " + std::string(1, '\0'));  // 128 bytes declared
  b.item(1, "ODD", std::string("\x03\x00\x00\x00", 4));                                    // type 3
  b.item(1, "DEEP", std::string("\x02\x09", 2) + std::string(9, '\x01'));                  // 9 dimensions
  b.int16(1, "USED", 7).int16(1, "USED", 8);                                               // defined twice
  b.group(1, "OTHER").int16(1, "FRAMES", 9, 0);
  const Read r(b.section());
  EXPECT_EQ(r.section.find("POINT", "UNITS"), nullptr);
  EXPECT_EQ(r.section.find("POINT", "ODD"), nullptr);
  EXPECT_EQ(r.section.find("POINT", "DEEP"), nullptr);
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_EQ(r.value("POINT", "FRAMES"), 9);
  EXPECT_EQ(r.section.find("OTHER", "FRAMES"), nullptr);
  ASSERT_EQ(r.warnings.size(), 5u);
  EXPECT_NE(r.warnings[0].find("'UNITS' (group 1) has 128 bytes of data, which run past its item"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("'ODD' (group 1) has data type 3"), std::string::npos);
  EXPECT_NE(r.warnings[2].find("'DEEP' (group 1) has 9 dimensions"), std::string::npos);
  EXPECT_NE(r.warnings[3].find("'USED' is defined twice in group 1; the first is kept"), std::string::npos);
  EXPECT_NE(r.warnings[4].find("group id 1 is named 'POINT' and 'OTHER'; the first is kept"), std::string::npos);
}

TEST(C3dParametersTest, TheWalkEndsAtAZeroOffsetAZeroNameOrTheSectionEnd) {
  SectionBuilder b;
  b.group(1, "POINT").int16(1, "USED", 7, 0).int16(1, "FRAMES", 9);  // after the last item: not read
  EXPECT_EQ(Read(b.section()).value("POINT", "FRAMES"), -1);
  SectionBuilder c;
  c.group(1, "POINT").int16(1, "USED", 7).raw(std::string(4, '\0')).int16(1, "FRAMES", 9);
  EXPECT_EQ(Read(c.section()).value("POINT", "FRAMES"), -1);
  // The last item's offset points to the end of the section exactly.
  SectionBuilder d;
  d.group(1, "POINT").int16(1, "USED", 7);
  const Read r(d.section(d.size()));
  EXPECT_EQ(r.value("POINT", "USED"), 7);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(C3dParametersTest, ASectionThatDoesNotStartWithAnItemReadsAsEmpty) {
  const Read r(std::string("\x01\x50\x01\x54\x05\x01\x01\x02", 8) + std::string(504, '\0'));
  EXPECT_TRUE(r.section.empty());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no group or parameter starts at the beginning"), std::string::npos);
  const Read empty(std::string("\x01\x50\x01\x54", 4) + std::string(508, '\0'));
  EXPECT_TRUE(empty.section.empty());
  EXPECT_TRUE(empty.warnings.empty());
}

TEST(C3dParametersTest, ValuesOfTheWrongKindAreFormatErrors) {
  SectionBuilder b;
  b.group(1, "POINT").item(1, "LABELS", std::string("\xff\x01\x02", 3) + "AB" + std::string(1, '\0'));
  b.item(1, "EMPTY", std::string("\x02\x01\x00\x00", 4));
  b.item(1, "NEG", std::string("\x04\x00\x00\x00\x80\xbf\x00", 7));
  const Read r(b.section());
  EXPECT_THROW(r.section.count_value(*r.section.find("POINT", "LABELS")), MocapFormatError);  // text
  EXPECT_THROW(r.section.count_value(*r.section.find("POINT", "EMPTY")), MocapFormatError);   // no value
  EXPECT_THROW(r.section.count_value(*r.section.find("POINT", "NEG")), MocapFormatError);     // -1.0f
  EXPECT_EQ(r.section.real_value(*r.section.find("POINT", "NEG")), -1.0);
}

}  // namespace
}  // namespace motion::c3d
