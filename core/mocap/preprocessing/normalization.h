// Z-score normalisation of the model features (report chapter 5.2):
// z = (x - mu) / sigma "with respect to each individual feature from the
// marker coordinates, across all samples in the train sets".
//
// fit() computes, per feature column (48 for canonical sequences), the mean
// and the population standard deviation (divide by N) over every time step of
// every training sample, skipping NaN values, accumulating in double. It takes
// the whole sample list plus the training indices so that validation samples
// cannot leak into the statistics by accident. A standard deviation below
// std_floor (default 1e-6, i.e. a micrometre for coordinates in metres) is
// raised to it, so a constant feature maps to 0 instead of dividing by zero.
//
// The statistics travel with a trained model as checkpoint metadata
// (std::map<std::string, std::string>): under a key prefix (default
// "normalization."), "features" (count), "mean", "std" (comma-separated,
// shortest round-trip decimal form of each double, so values are restored
// bit-exactly) and "std_floor".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mocap/preprocessing/sampling.h"

namespace motion {

inline constexpr double kDefaultStdFloor = 1e-6;

class FeatureNormalization {
 public:
  FeatureNormalization() = default;
  // Explicit statistics; throws std::invalid_argument unless sizes match, the
  // means are finite and every std is finite and > 0.
  FeatureNormalization(std::vector<double> mean, std::vector<double> std, double std_floor = kDefaultStdFloor);

  // Statistics over samples[i] for i in train_indices (all samples need the
  // same column count; throws when a feature has no finite value).
  static FeatureNormalization fit(const std::vector<FeatureMatrix>& samples,
                                  const std::vector<std::size_t>& train_indices, double std_floor = kDefaultStdFloor);
  // Over all samples.
  static FeatureNormalization fit(const std::vector<FeatureMatrix>& samples, double std_floor = kDefaultStdFloor);

  int64_t features() const { return static_cast<int64_t>(mean_.size()); }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& stddev() const { return std_; }
  double std_floor() const { return std_floor_; }

  // In place: x = (x - mean) / std, and back. NaN stays NaN.
  void apply(FeatureMatrix& x) const;
  void invert(FeatureMatrix& x) const;
  FeatureMatrix applied(const FeatureMatrix& x) const;
  FeatureMatrix inverted(const FeatureMatrix& x) const;
  // The same on raw row-major data of `rows` x features() floats (e.g. a tensor's buffer).
  void apply(float* data, int64_t rows) const;
  void invert(float* data, int64_t rows) const;

  // Adds the statistics to `metadata` under `prefix` (overwriting those keys).
  void write_metadata(std::map<std::string, std::string>& metadata, const std::string& prefix = "normalization.") const;
  std::map<std::string, std::string> to_metadata(const std::string& prefix = "normalization.") const;
  // Throws std::invalid_argument naming the key when one is missing or malformed.
  static FeatureNormalization from_metadata(const std::map<std::string, std::string>& metadata,
                                            const std::string& prefix = "normalization.");

  bool operator==(const FeatureNormalization&) const = default;

 private:
  std::vector<double> mean_;
  std::vector<double> std_;
  double std_floor_ = kDefaultStdFloor;
};

}  // namespace motion
