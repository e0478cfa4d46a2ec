// Dataset folders: manifest parsing and validation (every error names the
// manifest and its line), the atomic manifest writer, and loading trials.
#include "core/mocap/dataset/dataset.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>

#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/format_error.h"
#include "core/mocap/formats/vicon_csv.h"

namespace motion {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader = "trial_id,participant,size,weight,balance,orientation,strategy,file\n";

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() /
            ("motion_dataset_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(root_);
    fs::create_directories(root_ / "trials");
  }
  void TearDown() override { fs::remove_all(root_); }

  void write(const std::string& name, const std::string& text) const {
    std::ofstream(root_ / name, std::ios::binary) << text;
  }
  void touch(const std::string& name) const { write(name, "Trajectories\n"); }
  std::string root() const { return root_.string(); }

  // Expects Dataset::open to fail on `line` with a message containing `needle`.
  void expect_error(int64_t line, const std::string& needle) const {
    try {
      Dataset::open(root());
      ADD_FAILURE() << "expected a MocapFormatError at line " << line;
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.source(), (root_ / "manifest.csv").string());
      const std::string what = e.what();
      EXPECT_NE(what.find("manifest.csv:" + std::to_string(line) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }

  fs::path root_;
};

TEST_F(DatasetTest, OpensAValidManifest) {
  touch("trials/a.csv");
  touch("trials/b.C3D");
  write("manifest.csv", std::string("\xEF\xBB\xBF") + kHeader +
                            "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\r\n"
                            "\n"
                            " P02_7 , P02 ,XL,heaviest,unbalanced,left,G,\"trials/b.C3D\"\n");
  const Dataset ds = Dataset::open(root());
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds.root(), root());
  EXPECT_EQ(ds.entries()[0].trial_id, "P01_1");
  EXPECT_EQ(ds.entries()[0].labels, (TrialLabels{"P01", "S", "heavy", "balanced", "facing", "B"}));
  EXPECT_EQ(ds.entries()[0].file, "trials/a.csv");
  EXPECT_EQ(ds.entries()[1].trial_id, "P02_7");
  EXPECT_EQ(ds.entries()[1].labels.participant, "P02");
  EXPECT_EQ(ds.entries()[1].file, "trials/b.C3D");
}

TEST_F(DatasetTest, HeaderOnlyIsAnEmptyDataset) {
  write("manifest.csv", kHeader);
  EXPECT_EQ(Dataset::open(root()).size(), 0u);
}

TEST_F(DatasetTest, MissingOrEmptyManifest) {
  try {
    Dataset::open(root());
    ADD_FAILURE() << "expected an error";
  } catch (const MocapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.csv"), std::string::npos) << e.what();
  }
  write("manifest.csv", "");
  expect_error(1, "header");
}

TEST_F(DatasetTest, BadHeader) {
  touch("trials/a.csv");
  write("manifest.csv",
        "trial_id,participant,size,balance,weight,orientation,strategy,file\n"
        "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\n");
  expect_error(1, "expected the header");
  write("manifest.csv", "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\n");
  expect_error(1, "expected the header");
}

TEST_F(DatasetTest, UnknownLabelNamesTheLine) {
  touch("trials/a.csv");
  const std::string good = "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\n";
  write("manifest.csv", kHeader + good + "P01_2,P01,S,light,balanced,facing,B,trials/a.csv\n");
  expect_error(3, "unknown weight 'light'");
  write("manifest.csv", kHeader + good + "\n" + "P01_2,P01,XXL,heavy,balanced,facing,B,trials/a.csv\n");
  expect_error(4, "unknown size 'XXL'");  // blank lines count
  write("manifest.csv", std::string(kHeader) + "P01_2,P01,S,heavy,tilted,facing,B,trials/a.csv\n");
  expect_error(2, "unknown balance");
  write("manifest.csv", std::string(kHeader) + "P01_2,P01,S,heavy,balanced,behind,B,trials/a.csv\n");
  expect_error(2, "unknown orientation");
  write("manifest.csv", std::string(kHeader) + "P01_2,P01,S,heavy,balanced,facing,Z,trials/a.csv\n");
  expect_error(2, "unknown strategy 'Z'");
  write("manifest.csv", std::string(kHeader) + "P01_2,,S,heavy,balanced,facing,B,trials/a.csv\n");
  expect_error(2, "participant is empty");
  write("manifest.csv", std::string(kHeader) + ",P01,S,heavy,balanced,facing,B,trials/a.csv\n");
  expect_error(2, "trial_id is empty");
}

TEST_F(DatasetTest, MissingFileNamesTheLine) {
  touch("trials/a.csv");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\n" +
                            "P01_2,P01,S,heavy,balanced,facing,B,trials/missing.csv\n");
  expect_error(3, "trials/missing.csv");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,trials\n");
  expect_error(2, "neither .csv");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,trials/x.csv\n");
  fs::create_directories(root_ / "trials" / "x.csv");  // a folder is not a trial file
  expect_error(2, "does not exist");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,/etc/hosts.csv\n");
  expect_error(2, "relative");
}

TEST_F(DatasetTest, DuplicateIdNamesBothLines) {
  touch("trials/a.csv");
  touch("trials/b.csv");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv\n" +
                            "P01_2,P01,S,heavy,balanced,facing,B,trials/b.csv\n" +
                            "P01_1,P01,M,heavy,balanced,facing,B,trials/b.csv\n");
  expect_error(4, "duplicate trial_id 'P01_1' (first on line 2)");
}

TEST_F(DatasetTest, WrongColumnCountNamesTheLine) {
  touch("trials/a.csv");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B\n");
  expect_error(2, "expected 8 columns, got 7");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,trials/a.csv,\n");
  expect_error(2, "expected 8 columns, got 9");
  write("manifest.csv", std::string(kHeader) + "P01_1,P01,S,heavy,balanced,facing,B,\"trials/a.csv\n");
  expect_error(2, "unterminated");
}

TEST_F(DatasetTest, WriteManifestRoundTripsAndIsValidated) {
  touch("trials/a.csv");
  touch("trials/with, comma.csv");
  const std::vector<DatasetEntry> entries = {
      {"P01_1", {"P01", "S", "heavy", "balanced", "facing", "B"}, "trials/a.csv"},
      {"P01 \"2\"", {"P01", "L", "heaviest", "unbalanced", "right", "I"}, "trials/with, comma.csv"},
  };
  write_manifest(root(), entries);
  const Dataset ds = Dataset::open(root());
  ASSERT_EQ(ds.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(ds.entries()[i].trial_id, entries[i].trial_id);
    EXPECT_EQ(ds.entries()[i].labels, entries[i].labels);
    EXPECT_EQ(ds.entries()[i].file, entries[i].file);
  }
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(root_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);

  std::vector<DatasetEntry> bad = entries;
  bad[1].labels.weight = "light";
  EXPECT_THROW(write_manifest(root(), bad), std::invalid_argument);
  bad = entries;
  bad[1].trial_id = "P01_1";
  EXPECT_THROW(write_manifest(root(), bad), std::invalid_argument);
  EXPECT_EQ(Dataset::open(root()).size(), 2u);  // the old manifest is untouched
}

TEST_F(DatasetTest, LoadsTrialsWithIdAndLabels) {
  SyntheticCarryOptions o;
  o.duration_s = 0.5;
  o.id = "file_stem";
  const Trial t = make_synthetic_carry(o);
  write_vicon_csv_file((root_ / "trials" / "one.csv").string(), t);
  o.seed = 2;
  write_vicon_csv_file((root_ / "trials" / "two.csv").string(), make_synthetic_carry(o));
  write_manifest(root(), {{"P05_3", {"P05", "M", "heavier", "unbalanced", "left", "C"}, "trials/one.csv"},
                          {"P06_1", {"P06", "XL", "heaviest", "balanced", "right", "G"}, "trials/two.csv"}});
  const Dataset ds = Dataset::open(root());
  const Trial a = ds.load(0);
  EXPECT_EQ(a.id, "P05_3");
  EXPECT_EQ(a.labels, (TrialLabels{"P05", "M", "heavier", "unbalanced", "left", "C"}));
  EXPECT_EQ(a.frames, t.frames);
  EXPECT_EQ(a.marker_names, t.marker_names);
  EXPECT_NEAR(a.frame_rate_hz, 119.88, 1e-9);
  for (std::size_t i = 0; i < t.positions.size(); ++i) ASSERT_NEAR(a.positions[i], t.positions[i], 1e-6) << i;
  EXPECT_THROW(ds.load(2), std::out_of_range);

  std::vector<std::pair<std::size_t, std::size_t>> progress;
  const std::vector<Trial> all = ds.load_all([&](std::size_t i, std::size_t n) { progress.emplace_back(i, n); });
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].id, "P06_1");
  EXPECT_EQ(all[1].labels.size, "XL");
  EXPECT_EQ(progress, (std::vector<std::pair<std::size_t, std::size_t>>{{1, 2}, {2, 2}}));
}

// With a confining folder (the server's --data-root) no entry is read from outside it,
// neither through `..` nor through a symlink; entries in a sibling folder under it are fine.
TEST_F(DatasetTest, ConfinedManifestEntriesMustResolveUnderTheDataRoot) {
  const fs::path data = root_ / "data";
  const fs::path ds = data / "ds";
  fs::create_directories(ds);
  fs::create_directories(data / "other");
  std::ofstream(root_ / "secret.csv") << "Trajectories\n";
  std::ofstream(ds / "ok.csv") << "Trajectories\n";
  std::ofstream(data / "other" / "shared.csv") << "Trajectories\n";
  fs::create_symlink(root_ / "secret.csv", ds / "link.csv");
  const auto manifest = [&](const std::string& file) {
    std::ofstream(ds / "manifest.csv") << kHeader << "t1,P01,S,heavy,balanced,facing,B,ok.csv\n"
                                       << "t2,P01,S,heavy,balanced,facing,B," << file << "\n";
  };
  manifest("../other/shared.csv");
  EXPECT_EQ(Dataset::open(ds.string(), data.string()).size(), 2u);
  for (const std::string escape : {"../../secret.csv", "link.csv", "../ds/../../secret.csv"}) {
    manifest(escape);
    EXPECT_EQ(Dataset::open(ds.string()).size(), 2u) << escape;  // not confined: as before
    try {
      Dataset::open(ds.string(), data.string());
      ADD_FAILURE() << escape << " was accepted";
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.line(), 3) << e.what();
      EXPECT_NE(std::string(e.what()).find("resolves outside the data root"), std::string::npos) << e.what();
    }
  }
  // A symlink swapped in after open is refused by load.
  manifest("late.csv");
  std::ofstream(ds / "late.csv") << "Trajectories\n";
  const Dataset opened = Dataset::open(ds.string(), data.string());
  fs::remove(ds / "late.csv");
  fs::create_symlink(root_ / "secret.csv", ds / "late.csv");
  EXPECT_THROW(opened.load(1), MocapFormatError);
}

}  // namespace
}  // namespace motion
