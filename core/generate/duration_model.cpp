#include "core/generate/duration_model.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/io/metadata_numbers.h"

namespace motion {
namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

std::vector<double> parse_list(const std::map<std::string, std::string>& m, const std::string& key, std::size_t n) {
  std::vector<double> out;
  for (const auto& item : split_commas(required_metadata(m, key))) out.push_back(parse_metadata_number(item, key));
  if (out.size() != n) throw std::invalid_argument("metadata '" + key + "': expected " + std::to_string(n) + " values");
  return out;
}

}  // namespace

DurationModel DurationModel::fit(const std::vector<int64_t>& cells, const std::vector<double>& durations_s,
                                 int64_t cell_count) {
  if (cells.size() != durations_s.size() || cells.empty() || cell_count < 1) {
    throw std::invalid_argument("DurationModel::fit: need one cell per duration and at least one duration");
  }
  DurationModel m;
  const auto n = static_cast<std::size_t>(cell_count);
  std::vector<double> sum(n, 0), sum_sq(n, 0);
  m.count_.assign(n, 0);
  double all = 0, all_sq = 0;
  m.min_s_ = durations_s.front();
  m.max_s_ = durations_s.front();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!(durations_s[i] > 0) || !std::isfinite(durations_s[i])) {
      throw std::invalid_argument("DurationModel::fit: durations must be positive");
    }
    if (cells[i] < 0 || cells[i] >= cell_count) throw std::invalid_argument("DurationModel::fit: cell out of range");
    const double l = std::log(durations_s[i]);
    const auto c = static_cast<std::size_t>(cells[i]);
    sum[c] += l;
    sum_sq[c] += l * l;
    ++m.count_[c];
    all += l;
    all_sq += l * l;
    m.min_s_ = std::min(m.min_s_, durations_s[i]);
    m.max_s_ = std::max(m.max_s_, durations_s[i]);
  }
  const auto total = static_cast<double>(cells.size());
  const double pooled_mean = all / total;
  const double pooled_std = std::sqrt(std::max(0.0, all_sq / total - pooled_mean * pooled_mean));
  for (std::size_t c = 0; c < n; ++c) {
    if (m.count_[c] >= 2) {
      const auto k = static_cast<double>(m.count_[c]);
      const double mean = sum[c] / k;
      m.mean_log_.push_back(mean);
      m.std_log_.push_back(std::sqrt(std::max(0.0, sum_sq[c] / k - mean * mean)));
    } else {
      m.mean_log_.push_back(pooled_mean);
      m.std_log_.push_back(pooled_std);
    }
  }
  return m;
}

double DurationModel::mean_log(int64_t cell) const {
  if (cell < 0 || cell >= cell_count()) throw std::out_of_range("DurationModel: cell out of range");
  return mean_log_[static_cast<std::size_t>(cell)];
}

double DurationModel::predicted_log(int64_t cell, const float* motion, double distance_m) const {
  const double m = mean_log(cell) + (distance_m > 0 ? distance_.offset_log(distance_m) : 0.0);
  return motion_.active() && motion ? m + motion_.offset_log(motion) : m;
}

double DurationModel::sample(int64_t cell, double normal, const float* generated_motion, double distance_m) const {
  const bool by_distance = distance_.fitted && distance_m > 0;
  const double m = mean_log(cell) + (by_distance ? distance_.offset_log(distance_m) : 0.0);  // checks the cell
  const auto c = static_cast<std::size_t>(cell);
  if (motion_.active() && generated_motion) {
    return std::clamp(
        std::exp(m + motion_.generated_offset(generated_motion, cell) + motion_.residual_std_log * normal), min_s_,
        max_s_);
  }
  const double spread = by_distance ? distance_.residual_std_log : std_log_[c];
  return std::clamp(std::exp(m + spread * normal), min_s_, max_s_);
}

void DurationModel::set_distance_term(DurationDistanceTerm term) {
  if (term.fitted && (!std::isfinite(term.slope) || !std::isfinite(term.intercept_log) ||
                      !std::isfinite(term.ref_log_m) || !(term.residual_std_log >= 0))) {
    throw std::invalid_argument("duration distance term: needs a finite slope and reference, a non-negative spread");
  }
  distance_ = term;
}

void DurationModel::set_motion_term(DurationRegression term) {
  if (term.active() && (term.weights.size() != static_cast<std::size_t>(kDurationFeatures) ||
                        term.feature_mean.size() != static_cast<std::size_t>(kDurationFeatures) ||
                        !(term.residual_std_log >= 0) || !std::isfinite(term.intercept_log) ||
                        (!term.generated_offset_log.empty() &&
                         term.generated_offset_log.size() != static_cast<std::size_t>(cell_count())))) {
    throw std::invalid_argument("duration motion term: needs " + std::to_string(kDurationFeatures) +
                                " weights and means, a finite, non-negative spread and one generated offset per "
                                "cell (or none)");
  }
  motion_ = std::move(term);
}

double DurationModel::median_s(int64_t cell) const { return sample(cell, 0.0); }

void DurationModel::write_metadata(std::map<std::string, std::string>& metadata) const {
  metadata["duration.model"] = "lognormal-per-cell";
  metadata["duration.cells"] = std::to_string(cell_count());
  metadata["duration.mean_log"] = metadata_number_list(mean_log_);
  metadata["duration.std_log"] = metadata_number_list(std_log_);
  std::string counts;
  for (std::size_t i = 0; i < count_.size(); ++i) counts += (i ? "," : "") + std::to_string(count_[i]);
  metadata["duration.count"] = counts;
  metadata["duration.min_s"] = metadata_number_text(min_s_);
  metadata["duration.max_s"] = metadata_number_text(max_s_);
  if (distance_.fitted) {
    metadata["duration.distance.slope"] = metadata_number_text(distance_.slope);
    metadata["duration.distance.intercept_log"] = metadata_number_text(distance_.intercept_log);
    metadata["duration.distance.ref_log_m"] = metadata_number_text(distance_.ref_log_m);
    metadata["duration.distance.residual_std_log"] = metadata_number_text(distance_.residual_std_log);
  }
  if (motion_.active()) {
    metadata["duration.motion.model"] = "ridge-on-normalised-features";
    metadata["duration.motion.weights"] = metadata_number_list(motion_.weights);
    metadata["duration.motion.feature_mean"] = metadata_number_list(motion_.feature_mean);
    metadata["duration.motion.intercept_log"] = metadata_number_text(motion_.intercept_log);
    metadata["duration.motion.lambda"] = metadata_number_text(motion_.lambda);
    metadata["duration.motion.residual_std_log"] = metadata_number_text(motion_.residual_std_log);
    metadata["duration.motion.cv_rmse_log"] = metadata_number_text(motion_.cv_rmse_log);
    metadata["duration.motion.cv_rmse_log_cell_only"] = metadata_number_text(motion_.cv_rmse_log_cell_only);
    metadata["duration.motion.folds"] = std::to_string(motion_.folds);
    if (!motion_.generated_offset_log.empty()) {
      metadata["duration.motion.generated_offset_log"] = metadata_number_list(motion_.generated_offset_log);
    }
  }
}

DurationModel DurationModel::from_metadata(const std::map<std::string, std::string>& metadata) {
  if (required_metadata(metadata, "duration.model") != "lognormal-per-cell") {
    throw std::invalid_argument("metadata 'duration.model': unknown model '" + metadata.at("duration.model") + "'");
  }
  const double cells = parse_metadata_number(required_metadata(metadata, "duration.cells"), "duration.cells");
  if (!(cells >= 1 && cells <= 1e6)) throw std::invalid_argument("metadata 'duration.cells' out of range");
  const auto n = static_cast<std::size_t>(cells);
  DurationModel m;
  m.mean_log_ = parse_list(metadata, "duration.mean_log", n);
  m.std_log_ = parse_list(metadata, "duration.std_log", n);
  for (double c : parse_list(metadata, "duration.count", n)) m.count_.push_back(static_cast<int64_t>(c));
  m.min_s_ = parse_metadata_number(required_metadata(metadata, "duration.min_s"), "duration.min_s");
  m.max_s_ = parse_metadata_number(required_metadata(metadata, "duration.max_s"), "duration.max_s");
  if (!(m.min_s_ > 0 && m.max_s_ >= m.min_s_)) throw std::invalid_argument("metadata 'duration.min_s/max_s' invalid");
  if (metadata.count("duration.motion.model")) {
    if (metadata.at("duration.motion.model") != "ridge-on-normalised-features") {
      throw std::invalid_argument("metadata 'duration.motion.model': unknown model '" +
                                  metadata.at("duration.motion.model") + "'");
    }
    DurationRegression r;
    const auto features = static_cast<std::size_t>(kDurationFeatures);
    r.weights = parse_list(metadata, "duration.motion.weights", features);
    r.feature_mean = parse_list(metadata, "duration.motion.feature_mean", features);
    r.intercept_log = parse_metadata_number(required_metadata(metadata, "duration.motion.intercept_log"),
                                            "duration.motion.intercept_log");
    r.lambda = parse_metadata_number(required_metadata(metadata, "duration.motion.lambda"), "duration.motion.lambda");
    r.residual_std_log = parse_metadata_number(required_metadata(metadata, "duration.motion.residual_std_log"),
                                               "duration.motion.residual_std_log");
    r.cv_rmse_log = parse_metadata_number(required_metadata(metadata, "duration.motion.cv_rmse_log"),
                                          "duration.motion.cv_rmse_log");
    r.cv_rmse_log_cell_only = parse_metadata_number(
        required_metadata(metadata, "duration.motion.cv_rmse_log_cell_only"), "duration.motion.cv_rmse_log_cell_only");
    r.folds = static_cast<int>(
        parse_metadata_number(required_metadata(metadata, "duration.motion.folds"), "duration.motion.folds"));
    if (metadata.count("duration.motion.generated_offset_log")) {
      r.generated_offset_log = parse_list(metadata, "duration.motion.generated_offset_log", n);
    }
    m.set_motion_term(std::move(r));
  }
  if (metadata.count("duration.distance.slope")) {
    DurationDistanceTerm d;
    d.slope = parse_metadata_number(metadata.at("duration.distance.slope"), "duration.distance.slope");
    if (metadata.count("duration.distance.intercept_log")) {
      d.intercept_log =
          parse_metadata_number(metadata.at("duration.distance.intercept_log"), "duration.distance.intercept_log");
    }
    d.ref_log_m = parse_metadata_number(required_metadata(metadata, "duration.distance.ref_log_m"),
                                        "duration.distance.ref_log_m");
    d.residual_std_log = parse_metadata_number(required_metadata(metadata, "duration.distance.residual_std_log"),
                                               "duration.distance.residual_std_log");
    d.fitted = true;
    m.set_distance_term(d);
  }
  return m;
}

}  // namespace motion
