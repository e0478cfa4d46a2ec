// Helpers shared by the mocap reader tests (header only, included by the
// *_test.cpp files beside it): the real Vicon exports of
// ../shared/data/vicon-ue-adl, synthetic trials, a temporary folder, and a
// trial comparison that treats NaN (a gap) as equal only to NaN.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"
#include "tests/support/golden.h"

namespace motion::test {

inline std::string vicon_ue_adl_dir() { return shared_dir() + "/data/vicon-ue-adl"; }
inline std::string vicon_ue_adl_file(const std::string& name) { return vicon_ue_adl_dir() + "/" + name; }

// A fresh folder under the system temp directory, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "motion-mocap-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline void write_text_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Positions in metres within about +-1.5 m, smooth per marker; marker m is
// missing (all NaN) in frames where (f + 3 m) % gap_period == 0 when
// gap_period > 0, and entirely when m is listed in all_gap_markers.
inline Trial synthetic_trial(std::vector<std::string> names, int64_t frames, double rate_hz, uint64_t seed,
                             int gap_period = 7, std::vector<int64_t> all_gap_markers = {}) {
  Trial t = Trial::empty(std::move(names), frames, rate_hz);
  t.id = "synthetic";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-1.2, 1.2);
  for (int64_t m = 0; m < t.markers(); ++m) {
    const double base[3] = {offset(rng), offset(rng), offset(rng)};
    bool all_gap = false;
    for (const int64_t g : all_gap_markers) all_gap = all_gap || g == m;
    for (int64_t f = 0; f < frames; ++f) {
      if (all_gap || (gap_period > 0 && (f + 3 * m) % gap_period == 0)) continue;
      for (int a = 0; a < 3; ++a) {
        t.at(f, m, a) = base[a] + 0.3 * std::sin(0.05 * static_cast<double>(f) * (a + 1) + static_cast<double>(m));
      }
    }
  }
  return t;
}

// Same names, frame count and rate (to rate_tolerance), NaN exactly where
// expected has NaN, other values within tolerance (metres).
inline ::testing::AssertionResult trials_close(const Trial& actual, const Trial& expected, double tolerance,
                                               double rate_tolerance = 0) {
  if (actual.marker_names != expected.marker_names) return ::testing::AssertionFailure() << "marker names differ";
  if (actual.frames != expected.frames) {
    return ::testing::AssertionFailure() << "frames " << actual.frames << " != " << expected.frames;
  }
  if (std::fabs(actual.frame_rate_hz - expected.frame_rate_hz) > rate_tolerance) {
    return ::testing::AssertionFailure() << "rate " << actual.frame_rate_hz << " != " << expected.frame_rate_hz;
  }
  if (actual.positions.size() != expected.positions.size()) {
    return ::testing::AssertionFailure() << "positions " << actual.positions.size()
                                         << " != " << expected.positions.size();
  }
  double worst = 0;
  for (std::size_t i = 0; i < expected.positions.size(); ++i) {
    const double a = actual.positions[i];
    const double e = expected.positions[i];
    if (std::isnan(a) != std::isnan(e)) {
      return ::testing::AssertionFailure() << "gap mismatch at value " << i << ": " << a << " vs " << e;
    }
    if (std::isnan(e)) continue;
    worst = std::max(worst, std::fabs(a - e));
    if (std::fabs(a - e) > tolerance) {
      return ::testing::AssertionFailure() << "value " << i << ": " << a << " vs " << e << " (|diff| "
                                           << std::fabs(a - e) << " > " << tolerance << ")";
    }
  }
  return ::testing::AssertionSuccess() << "max |diff| " << worst;
}

// Lengths of the runs of frames in which `marker` is not present.
inline std::vector<int64_t> gap_runs(const Trial& t, int64_t marker) {
  std::vector<int64_t> runs;
  int64_t run = 0;
  for (int64_t f = 0; f < t.frames; ++f) {
    if (!t.present(f, marker)) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  if (run > 0) runs.push_back(run);
  return runs;
}

}  // namespace motion::test
