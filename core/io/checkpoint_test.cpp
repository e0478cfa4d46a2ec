// Checkpoint format: round trip, and every kind of bad file rejected with a
// message naming the file and the problem, never a half-loaded result.
#include "core/io/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/io/atomic_file.h"

namespace motion {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

Checkpoint sample_checkpoint() {
  Checkpoint c;
  c.tensors.emplace_back("branches.0.c1.weight", TensorF::from_vector({2, 1, 3}, {1, -2, 3.5f, 0, 1e-30f, -7}));
  c.tensors.emplace_back("scalar", TensorF::from_vector({}, {std::numeric_limits<float>::quiet_NaN()}));
  c.tensors.emplace_back("empty", TensorF::zeros({0, 4}));
  c.metadata["task"] = "weight";
  c.metadata["normalisation"] = std::string("{\"mean\": [0.1, 0.2]}\0binary", 28);
  return c;
}

class CheckpointFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("motion_checkpoint_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  ASSERT_EQ(a.tensors.size(), b.tensors.size());
  for (std::size_t i = 0; i < a.tensors.size(); ++i) {
    EXPECT_EQ(a.tensors[i].first, b.tensors[i].first);
    ASSERT_EQ(a.tensors[i].second.shape(), b.tensors[i].second.shape());
    EXPECT_EQ(std::memcmp(a.tensors[i].second.data(), b.tensors[i].second.data(),
                          sizeof(float) * static_cast<std::size_t>(a.tensors[i].second.numel())),
              0);
  }
  EXPECT_EQ(a.metadata, b.metadata);
}

TEST(CheckpointTest, BytesRoundTripBitIdentically) {
  const Checkpoint c = sample_checkpoint();
  const std::string bytes = serialize_checkpoint(c);
  EXPECT_EQ(bytes.substr(0, 8), "MOTNCKPT");
  expect_same(parse_checkpoint(bytes, "memory"), c);
  EXPECT_EQ(serialize_checkpoint(parse_checkpoint(bytes, "memory")), bytes);
}

TEST(CheckpointTest, Crc32MatchesZlib) {
  EXPECT_EQ(crc32_ieee("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32_ieee(""), 0u);
}

TEST(CheckpointTest, SerializeRejectsBadCheckpoints) {
  Checkpoint duplicate = sample_checkpoint();
  duplicate.tensors.emplace_back("scalar", TensorF::zeros({1}));
  EXPECT_THROW(serialize_checkpoint(duplicate), CheckpointError);
  Checkpoint unnamed;
  unnamed.tensors.emplace_back("", TensorF::zeros({1}));
  EXPECT_THROW(serialize_checkpoint(unnamed), CheckpointError);
  Checkpoint undefined;
  undefined.tensors.emplace_back("x", TensorF());
  EXPECT_THROW(serialize_checkpoint(undefined), CheckpointError);
}

// Every corruption of a valid file, each with the words its message must contain.
struct Corruption {
  const char* name;
  std::string (*mutate)(std::string);
  const char* expected_message;
};

std::string set_byte(std::string b, std::size_t at, char v) {
  b[at] = v;
  return b;
}

const Corruption kCorruptions[] = {
    {"empty file", [](std::string) { return std::string(); }, "truncated"},
    {"wrong magic", [](std::string b) { return set_byte(b, 0, 'X'); }, "magic"},
    {"future version", [](std::string b) { return set_byte(b, 8, 2); }, "version"},
    {"flags set", [](std::string b) { return set_byte(b, 12, 1); }, "flags"},
    {"truncated in the middle", [](std::string b) { return b.substr(0, b.size() / 2); }, "truncated"},
    {"truncated by one byte", [](std::string b) { return b.substr(0, b.size() - 1); }, "truncated"},
    {"trailing garbage", [](std::string b) { return b + "x"; }, "length"},
    {"flipped payload bit",
     [](std::string b) { return set_byte(b, b.size() / 2, static_cast<char>(b[b.size() / 2] ^ 0x10)); }, "checksum"},
    {"flipped checksum", [](std::string b) { return set_byte(b, b.size() - 1, static_cast<char>(b.back() ^ 1)); },
     "checksum"},
};

TEST(CheckpointTest, EveryCorruptionIsRejectedWithAClearMessage) {
  const std::string good = serialize_checkpoint(sample_checkpoint());
  for (const Corruption& c : kCorruptions) {
    SCOPED_TRACE(c.name);
    try {
      parse_checkpoint(c.mutate(good), "models/weight/1/model.ckpt");
      ADD_FAILURE() << "accepted a file with " << c.name;
    } catch (const CheckpointError& e) {
      EXPECT_THAT(e.what(), HasSubstr("models/weight/1/model.ckpt"));
      EXPECT_THAT(std::string(e.what()), HasSubstr(c.expected_message));
    }
  }
}

// Found by fuzz/checkpoint_resealed_fuzz (crash-3bcf488c...): a tensor with a zero dimension
// and huge other ones, e.g. [2^40, 2^40, 0], passed the size checks (no values) and then
// overflowed int64 computing its element count (undefined behaviour; UBSan aborted).
TEST(CheckpointTest, EmptyTensorWithHugeOtherDimensionsParsesAsEmpty) {
  Checkpoint c;
  c.tensors.emplace_back("z", TensorF::zeros({4, 4, 0}));
  std::string bytes = serialize_checkpoint(c);
  const std::size_t dims = bytes.find("z") + 1 + 4;  // past the name and the u32 rank
  const int64_t huge = kCheckpointMaxDimension;
  std::memcpy(bytes.data() + dims, &huge, 8);  // little-endian host
  std::memcpy(bytes.data() + dims + 8, &huge, 8);
  const uint32_t crc = crc32_ieee(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  const Checkpoint parsed = parse_checkpoint(bytes, "fuzz");
  ASSERT_EQ(parsed.tensors.size(), 1u);
  EXPECT_EQ(parsed.tensors[0].second.numel(), 0);
  EXPECT_EQ(parsed.tensors[0].second.shape(), (Shape{huge, huge, 0}));
  EXPECT_EQ(shape_numel({huge, huge, 0}), 0);
  EXPECT_THROW(shape_numel({huge, huge}), std::invalid_argument);
}

// A hostile count with a valid checksum must not allocate or crash.
TEST(CheckpointTest, HostileSizesWithValidChecksumAreRejected) {
  std::string bytes = serialize_checkpoint(sample_checkpoint());
  const uint32_t huge = 0xFFFFFFFFu;
  std::memcpy(bytes.data() + 28, &huge, 4);  // tensor count (little-endian host)
  const uint32_t crc = crc32_ieee(std::string_view(bytes).substr(0, bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  EXPECT_THROW(parse_checkpoint(bytes, "hostile"), CheckpointError);
}

TEST_F(CheckpointFileTest, SaveLoadRoundTripAndAtomicReplace) {
  const std::string file = path("model.ckpt");
  save_checkpoint(file, sample_checkpoint());
  expect_same(load_checkpoint(file), sample_checkpoint());
  Checkpoint second;
  second.tensors.emplace_back("w", TensorF::ones({3}));
  save_checkpoint(file, second);
  expect_same(load_checkpoint(file), second);
  for (const auto& entry : fs::directory_iterator(dir_)) EXPECT_EQ(entry.path().filename(), "model.ckpt");
}

TEST_F(CheckpointFileTest, FailedSaveLeavesThePreviousFileUntouched) {
  const std::string file = path("model.ckpt");
  save_checkpoint(file, sample_checkpoint());
  Checkpoint bad;
  bad.tensors.emplace_back("", TensorF::ones({1}));
  EXPECT_THROW(save_checkpoint(file, bad), CheckpointError);
  EXPECT_THROW(save_checkpoint(path("missing-dir/model.ckpt"), sample_checkpoint()), CheckpointError);
  expect_same(load_checkpoint(file), sample_checkpoint());
}

TEST_F(CheckpointFileTest, LoadingAMissingFileOrADirectoryFails) {
  EXPECT_THROW(load_checkpoint(path("nope.ckpt")), CheckpointError);
  EXPECT_THROW(load_checkpoint(dir_.string()), CheckpointError);
}

TEST(CheckpointTest, AssignIsAllOrNothing) {
  const Checkpoint c = sample_checkpoint();
  TensorF weight = TensorF::zeros({2, 1, 3});
  TensorF wrong_shape = TensorF::zeros({2});
  try {
    assign_named_tensors(c, {{"branches.0.c1.weight", weight}, {"scalar", wrong_shape}}, UnexpectedTensors::kIgnore);
    ADD_FAILURE() << "accepted a shape mismatch";
  } catch (const CheckpointError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scalar"));
  }
  EXPECT_EQ(weight.data()[0], 0.0f);                                                           // nothing copied
  EXPECT_THROW(assign_named_tensors(c, {{"branches.0.c1.weight", weight}}), CheckpointError);  // leftovers rejected
  assign_named_tensors(c, {{"branches.0.c1.weight", weight}}, UnexpectedTensors::kIgnore);
  EXPECT_EQ(weight.data()[2], 3.5f);
}

}  // namespace
}  // namespace motion
