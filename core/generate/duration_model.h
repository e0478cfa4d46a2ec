// The duration of a generated carry, which synthesis sampling otherwise loses
// (the study's "pinching"), modelled separately from the networks and simply:
// per condition cell (every combination of the schema's values) a log-normal
// fitted to the durations of the genuine training trials (mean and population
// standard deviation of log(duration_s)); a cell with fewer than two trials
// uses the pooled fit. A generated motion's duration is drawn from its cell's
// log-normal with the same seeded generator as its z (generator_model.h),
// clamped to the observed [min, max].
//
// Motion term (duration_regression.h): a ridge regression, fitted on the real
// training trials, of how much longer or shorter than its cell's mean a carry
// with this bowl path lasts, centred per cell on the generator's own motions.
// With it a generated duration follows the generated motion (its normal's
// spread is the regression's out-of-fold residual) while each cell's mean
// stays the real one. Distance term (duration_distance.h): for generators with
// scene inputs, the offset of a carry as long as its request asks for.
//
// Metadata (in the generator's checkpoint): duration.model =
// lognormal-per-cell, duration.cells, duration.mean_log, duration.std_log,
// duration.count, duration.min_s, duration.max_s; duration.motion.* for the
// motion term and duration.distance.* for the distance term (each absent:
// no such term).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/generate/duration_distance.h"
#include "core/generate/duration_regression.h"

namespace motion {

// Per-cell log-normal of the motion duration (see the header comment).
class DurationModel {
 public:
  DurationModel() = default;
  // cells[i] in [0, cell_count), durations_s[i] > 0.
  static DurationModel fit(const std::vector<int64_t>& cells, const std::vector<double>& durations_s,
                           int64_t cell_count);
  bool fitted() const { return !mean_log_.empty(); }
  int64_t cell_count() const { return static_cast<int64_t>(mean_log_.size()); }
  // exp(mean_log + std_log * normal), clamped to [min_s, max_s]. With an
  // active motion term and a generated motion (kDurationMotionValues
  // normalised values): exp(mean_log + generated_offset + residual_std_log *
  // normal). With a distance term and a carry distance > 0 (metres) its
  // offset is added too, and without a motion term the distance term's
  // residual spread replaces std_log.
  double sample(int64_t cell, double normal, const float* generated_motion = nullptr, double distance_m = 0) const;
  double median_s(int64_t cell) const;
  // The longest duration sample() returns (its clamp; 0 when not fitted).
  double max_s() const { return max_s_; }
  // The cell's mean log-duration (the fit's; the pooled one for a sparse cell).
  double mean_log(int64_t cell) const;
  // The expected log-duration of a real, normalised motion: the cell mean plus
  // the motion term's offset_log (when active and a motion is given).
  // Plus the distance term's offset for a distance > 0.
  double predicted_log(int64_t cell, const float* motion, double distance_m = 0) const;

  // The distance term (duration_distance.h); unfitted: none, as in older checkpoints.
  void set_distance_term(DurationDistanceTerm term);
  const DurationDistanceTerm& distance_term() const { return distance_; }

  // The motion term (duration_regression.h); an inactive one leaves the
  // cell model as it is.
  void set_motion_term(DurationRegression term);
  const DurationRegression& motion_term() const { return motion_; }

  void write_metadata(std::map<std::string, std::string>& metadata) const;                 // "duration.*"
  static DurationModel from_metadata(const std::map<std::string, std::string>& metadata);  // std::invalid_argument
  bool operator==(const DurationModel&) const = default;

 private:
  std::vector<double> mean_log_, std_log_;
  std::vector<int64_t> count_;
  double min_s_ = 0, max_s_ = 0;
  DurationRegression motion_;
  DurationDistanceTerm distance_;
};

}  // namespace motion
