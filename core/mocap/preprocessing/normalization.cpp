// Per-feature z-score statistics from the training split, apply / invert and
// the metadata round trip; see normalization.h (report chapter 5.2).
#include "core/mocap/preprocessing/normalization.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/io/metadata_numbers.h"

namespace motion {
namespace {

const std::string& require_key(const std::map<std::string, std::string>& md, const std::string& key) {
  auto it = md.find(key);
  if (it == md.end()) throw std::invalid_argument("normalization metadata: missing key '" + key + "'");
  return it->second;
}

double parse_double(const std::string& text, const std::string& key) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || text.empty())
    throw std::invalid_argument("normalization metadata: key '" + key + "': '" + text + "' is not a number");
  return v;
}

std::vector<double> parse_doubles(const std::string& text, const std::string& key) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t comma = text.find(',', pos);
    if (comma == std::string::npos) comma = text.size();
    v.push_back(parse_double(text.substr(pos, comma - pos), key));
    pos = comma + 1;
  }
  return v;
}

}  // namespace

FeatureNormalization::FeatureNormalization(std::vector<double> mean, std::vector<double> std, double std_floor)
    : mean_(std::move(mean)), std_(std::move(std)), std_floor_(std_floor) {
  if (mean_.size() != std_.size())
    throw std::invalid_argument("FeatureNormalization: " + std::to_string(mean_.size()) + " means but " +
                                std::to_string(std_.size()) + " standard deviations");
  for (std::size_t i = 0; i < mean_.size(); ++i) {
    if (!std::isfinite(mean_[i]))
      throw std::invalid_argument("FeatureNormalization: mean " + std::to_string(i) + " is not finite");
    if (!std::isfinite(std_[i]) || !(std_[i] > 0))
      throw std::invalid_argument("FeatureNormalization: std " + std::to_string(i) + " must be finite and > 0");
  }
}

FeatureNormalization FeatureNormalization::fit(const std::vector<FeatureMatrix>& samples,
                                               const std::vector<std::size_t>& train_indices, double std_floor) {
  if (!(std_floor > 0)) throw std::invalid_argument("FeatureNormalization::fit: std_floor must be > 0");
  if (train_indices.empty()) throw std::invalid_argument("FeatureNormalization::fit: no training samples");
  int64_t cols = -1;
  for (std::size_t i : train_indices) {
    if (i >= samples.size())
      throw std::out_of_range("FeatureNormalization::fit: training index " + std::to_string(i) + " of " +
                              std::to_string(samples.size()) + " samples");
    if (cols < 0) cols = samples[i].cols();
    if (samples[i].cols() != cols)
      throw std::invalid_argument("FeatureNormalization::fit: sample " + std::to_string(i) + " has " +
                                  std::to_string(samples[i].cols()) + " features, expected " + std::to_string(cols));
  }
  const auto nf = static_cast<std::size_t>(cols);
  // Two passes (mean, then squared deviations) for accuracy: coordinates can
  // be metres away from the origin while varying by millimetres.
  std::vector<double> sum(nf, 0.0);
  std::vector<int64_t> count(nf, 0);
  for (std::size_t i : train_indices) {
    const FeatureMatrix& x = samples[i];
    for (int64_t r = 0; r < x.rows(); ++r)
      for (std::size_t c = 0; c < nf; ++c) {
        const double v = x(r, static_cast<int64_t>(c));
        if (std::isfinite(v)) {
          sum[c] += v;
          ++count[c];
        }
      }
  }
  std::vector<double> mean(nf), var(nf, 0.0);
  for (std::size_t c = 0; c < nf; ++c) {
    if (count[c] == 0)
      throw std::invalid_argument("FeatureNormalization::fit: feature " + std::to_string(c) + " has no finite value");
    mean[c] = sum[c] / static_cast<double>(count[c]);
  }
  for (std::size_t i : train_indices) {
    const FeatureMatrix& x = samples[i];
    for (int64_t r = 0; r < x.rows(); ++r)
      for (std::size_t c = 0; c < nf; ++c) {
        const double v = x(r, static_cast<int64_t>(c));
        if (std::isfinite(v)) var[c] += (v - mean[c]) * (v - mean[c]);
      }
  }
  std::vector<double> sd(nf);
  for (std::size_t c = 0; c < nf; ++c) sd[c] = std::max(std::sqrt(var[c] / static_cast<double>(count[c])), std_floor);
  return FeatureNormalization(std::move(mean), std::move(sd), std_floor);
}

FeatureNormalization FeatureNormalization::fit(const std::vector<FeatureMatrix>& samples, double std_floor) {
  std::vector<std::size_t> all(samples.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return fit(samples, all, std_floor);
}

void FeatureNormalization::apply(float* data, int64_t rows) const {
  const std::size_t nf = mean_.size();
  for (int64_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < nf; ++c) {
      float& v = data[static_cast<std::size_t>(r) * nf + c];
      v = static_cast<float>((static_cast<double>(v) - mean_[c]) / std_[c]);
    }
}

void FeatureNormalization::invert(float* data, int64_t rows) const {
  const std::size_t nf = mean_.size();
  for (int64_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < nf; ++c) {
      float& v = data[static_cast<std::size_t>(r) * nf + c];
      v = static_cast<float>(static_cast<double>(v) * std_[c] + mean_[c]);
    }
}

void FeatureNormalization::apply(FeatureMatrix& x) const {
  if (x.cols() != features())
    throw std::invalid_argument("FeatureNormalization::apply: " + std::to_string(x.cols()) + " columns, expected " +
                                std::to_string(features()));
  apply(x.data(), x.rows());
}

void FeatureNormalization::invert(FeatureMatrix& x) const {
  if (x.cols() != features())
    throw std::invalid_argument("FeatureNormalization::invert: " + std::to_string(x.cols()) + " columns, expected " +
                                std::to_string(features()));
  invert(x.data(), x.rows());
}

FeatureMatrix FeatureNormalization::applied(const FeatureMatrix& x) const {
  FeatureMatrix y = x;
  apply(y);
  return y;
}

FeatureMatrix FeatureNormalization::inverted(const FeatureMatrix& x) const {
  FeatureMatrix y = x;
  invert(y);
  return y;
}

void FeatureNormalization::write_metadata(std::map<std::string, std::string>& metadata,
                                          const std::string& prefix) const {
  metadata[prefix + "features"] = std::to_string(mean_.size());
  metadata[prefix + "mean"] = metadata_number_list(mean_);
  metadata[prefix + "std"] = metadata_number_list(std_);
  metadata[prefix + "std_floor"] = metadata_number_text(std_floor_);
}

std::map<std::string, std::string> FeatureNormalization::to_metadata(const std::string& prefix) const {
  std::map<std::string, std::string> md;
  write_metadata(md, prefix);
  return md;
}

FeatureNormalization FeatureNormalization::from_metadata(const std::map<std::string, std::string>& metadata,
                                                         const std::string& prefix) {
  const std::string features_key = prefix + "features";
  const double n = parse_double(require_key(metadata, features_key), features_key);
  if (!(n >= 1) || n != std::floor(n))
    throw std::invalid_argument("normalization metadata: key '" + features_key + "' must be a positive integer");
  std::vector<double> mean = parse_doubles(require_key(metadata, prefix + "mean"), prefix + "mean");
  std::vector<double> sd = parse_doubles(require_key(metadata, prefix + "std"), prefix + "std");
  const double floor = parse_double(require_key(metadata, prefix + "std_floor"), prefix + "std_floor");
  for (const auto& [key, values] : {std::pair{prefix + "mean", &mean}, std::pair{prefix + "std", &sd}})
    if (values->size() != static_cast<std::size_t>(n))
      throw std::invalid_argument("normalization metadata: key '" + key + "' has " + std::to_string(values->size()) +
                                  " values, expected " + std::to_string(static_cast<int64_t>(n)));
  try {
    return FeatureNormalization(std::move(mean), std::move(sd), floor);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("normalization metadata: ") + e.what());
  }
}

}  // namespace motion
