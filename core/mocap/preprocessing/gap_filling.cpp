// Gap filling and rejection of incomplete trials; the method is described in
// gap_filling.h (report chapters 4.1 and 5.2).
#include "core/mocap/preprocessing/gap_filling.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

// Value at x of the polynomial through the points (xs[k], ys[k]) (Lagrange form).
double lagrange(const double* xs, const double* ys, int n, double x) {
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    double w = 1;
    for (int j = 0; j < n; ++j)
      if (j != k) w *= (x - xs[j]) / (xs[k] - xs[j]);
    sum += w * ys[k];
  }
  return sum;
}

bool gap_fits(int64_t missing_frames, double rate_hz, double max_gap_s) {
  return static_cast<double>(missing_frames) / rate_hz <= max_gap_s + 1e-9;
}

}  // namespace

int64_t GapFillReport::filled() const {
  int64_t n = 0;
  for (const auto& m : markers) n += m.filled;
  return n;
}

int64_t GapFillReport::unfilled() const {
  int64_t n = 0;
  for (const auto& m : markers) n += m.missing - m.filled;
  return n;
}

MarkerGapReport fill_marker_gaps(Trial& trial, int64_t marker, const GapFillOptions& options) {
  if (marker < 0 || marker >= trial.markers()) throw std::out_of_range("fill_marker_gaps: marker index out of range");
  if (!(trial.frame_rate_hz > 0))
    throw std::invalid_argument("fill_marker_gaps: trial '" + trial.id + "' has no frame rate");
  MarkerGapReport report;
  report.marker = trial.marker_names[static_cast<std::size_t>(marker)];
  const int64_t n = trial.frames;
  std::vector<char> present(static_cast<std::size_t>(n));
  for (int64_t f = 0; f < n; ++f) present[static_cast<std::size_t>(f)] = trial.present(f, marker) ? 1 : 0;
  auto is_present = [&](int64_t f) { return f >= 0 && f < n && present[static_cast<std::size_t>(f)] != 0; };

  int64_t f = 0;
  while (f < n) {
    if (is_present(f)) {
      ++f;
      continue;
    }
    const int64_t g0 = f;  // first missing frame
    while (f < n && !is_present(f)) ++f;
    const int64_t g1 = f - 1;  // last missing frame
    const int64_t len = g1 - g0 + 1;
    report.missing += len;
    ++report.gaps;
    const int64_t a = g0 - 1;  // last present before, or -1
    const int64_t b = g1 + 1;  // first present after, or n
    const bool interior = a >= 0 && b < n;
    const bool edge = !interior && (a >= 0 || b < n);
    const bool fill =
        gap_fits(len, trial.frame_rate_hz, options.max_gap_s) && (interior || (edge && options.fill_edges));
    if (!fill) {
      ++report.unfilled_gaps;
      report.longest_unfilled_frames = std::max(report.longest_unfilled_frames, len);
      continue;
    }
    if (!interior) {
      const int64_t src = a >= 0 ? a : b;
      for (int64_t g = g0; g <= g1; ++g)
        for (int ax = 0; ax < 3; ++ax) trial.at(g, marker, ax) = trial.at(src, marker, ax);
    } else {
      // Support points, in frame units (time is proportional).
      double xs[4];
      int64_t idx[4];
      int count = 0;
      if (options.method == GapMethod::kCubic && is_present(a - 1)) idx[count++] = a - 1;
      idx[count++] = a;
      idx[count++] = b;
      if (options.method == GapMethod::kCubic && is_present(b + 1)) idx[count++] = b + 1;
      for (int k = 0; k < count; ++k) xs[k] = static_cast<double>(idx[k]);
      for (int ax = 0; ax < 3; ++ax) {
        double ys[4];
        for (int k = 0; k < count; ++k) ys[k] = trial.at(idx[k], marker, ax);
        for (int64_t g = g0; g <= g1; ++g) trial.at(g, marker, ax) = lagrange(xs, ys, count, static_cast<double>(g));
      }
    }
    report.filled += len;
  }
  return report;
}

GapFillReport fill_gaps(Trial& trial, const GapFillOptions& options) {
  GapFillReport report;
  for (int64_t m = 0; m < trial.markers(); ++m) report.markers.push_back(fill_marker_gaps(trial, m, options));
  return report;
}

RejectedTrial::RejectedTrial(std::string trial_id, std::string marker, const std::string& reason)
    : std::runtime_error("trial '" + trial_id + "' rejected: marker " + marker + " " + reason),
      trial_id_(std::move(trial_id)),
      marker_(std::move(marker)) {}

std::vector<std::string> canonical_marker_names() { return {kMarkerNames.begin(), kMarkerNames.end()}; }

void require_markers(const Trial& trial, const std::vector<std::string>& required) {
  for (const std::string& name : required) {
    const int64_t m = trial.marker_index(name);
    if (m < 0) throw RejectedTrial(trial.id, name, "has no column in the trial");
    bool any = false;
    for (int64_t f = 0; f < trial.frames && !any; ++f) any = trial.present(f, m);
    if (!any)
      throw RejectedTrial(trial.id, name,
                          "is missing entirely (no present sample in " + std::to_string(trial.frames) + " frames)");
  }
}

std::vector<Trial> drop_incomplete_trials(std::vector<Trial> trials, const std::vector<std::string>& required,
                                          std::vector<Rejection>* rejected) {
  std::vector<Trial> kept;
  kept.reserve(trials.size());
  for (Trial& t : trials) {
    try {
      require_markers(t, required);
    } catch (const RejectedTrial& e) {
      if (rejected) rejected->push_back({e.trial_id(), e.marker(), e.what()});
      continue;
    }
    kept.push_back(std::move(t));
  }
  return kept;
}

}  // namespace motion
