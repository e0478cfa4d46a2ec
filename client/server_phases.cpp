#include "client/server_phases.h"

#include <cstdio>
#include <limits>
#include <sstream>

namespace motion::client {

MetricSamples parse_metric_samples(const std::string& text) {
  MetricSamples out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.rfind(' ');
    if (space == std::string::npos) continue;
    try {
      out[line.substr(0, space)] = std::stod(line.substr(space + 1));
    } catch (const std::exception&) {
    }
  }
  return out;
}

namespace {

double sample_or_zero(const MetricSamples& samples, const std::string& series) {
  const auto it = samples.find(series);
  return it == samples.end() ? 0.0 : it->second;
}

// Whether `series` is prefix + X + suffix, with X the bucket's upper bound (+Inf: infinity) into `bound`.
bool bucket_bound(const std::string& series, const std::string& prefix, const std::string& suffix, double& bound) {
  if (series.rfind(prefix, 0) != 0 || series.size() < prefix.size() + suffix.size() ||
      series.compare(series.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return false;
  }
  const std::string le = series.substr(prefix.size(), series.size() - prefix.size() - suffix.size());
  bound = le == "+Inf" ? std::numeric_limits<double>::infinity() : std::stod(le);
  return true;
}

}  // namespace

HistogramChange histogram_change(const MetricSamples& before, const MetricSamples& after, const std::string& name,
                                 const std::string& method) {
  const std::string labels = "{method=\"" + method + "\"}";
  HistogramChange h;
  h.count = sample_or_zero(after, name + "_count" + labels) - sample_or_zero(before, name + "_count" + labels);
  h.sum = sample_or_zero(after, name + "_sum" + labels) - sample_or_zero(before, name + "_sum" + labels);
  // prometheus-cpp writes the histogram's own labels first, then le.
  const std::string prefix = name + "_bucket{method=\"" + method + "\",le=\"", suffix = "\"}";
  for (const auto& [series, value] : after) {
    double bound = 0;
    if (bucket_bound(series, prefix, suffix, bound)) h.buckets[bound] = value - sample_or_zero(before, series);
  }
  return h;
}

double HistogramChange::quantile(double p) const {
  if (count <= 0 || buckets.empty()) return 0;
  const double rank = p * count;
  double lower = 0, below = 0;
  for (const auto& [bound, cumulative] : buckets) {
    if (cumulative >= rank) {
      if (bound == std::numeric_limits<double>::infinity()) return lower;
      const double in_bucket = cumulative - below;
      return in_bucket > 0 ? lower + (bound - lower) * (rank - below) / in_bucket : bound;
    }
    lower = bound;
    below = cumulative;
  }
  return lower;
}

ServerPhases server_phases(const MetricSamples& before, const MetricSamples& after, const std::string& method) {
  return {histogram_change(before, after, "motion_request_queue_seconds", method),
          histogram_change(before, after, "motion_request_compute_seconds", method),
          histogram_change(before, after, "motion_batch_size", method)};
}

std::string describe(const ServerPhases& phases, const std::string& unit) {
  if (phases.queue.count <= 0) return "";
  char text[512];
  const auto ms = [](double s) { return s * 1e3; };
  std::snprintf(text, sizeof text,
                "server, per request: queue mean %.3f ms (p50 %.3f, p99 %.3f), compute mean %.3f ms (p50 %.3f, "
                "p99 %.3f)\nserver: %.0f batches, mean %.2f %s per batch (p50 %.1f, p99 %.1f)\n",
                ms(phases.queue.mean()), ms(phases.queue.quantile(0.5)), ms(phases.queue.quantile(0.99)),
                ms(phases.compute.mean()), ms(phases.compute.quantile(0.5)), ms(phases.compute.quantile(0.99)),
                phases.batch.count, phases.batch.mean(), unit.c_str(), phases.batch.quantile(0.5),
                phases.batch.quantile(0.99));
  return text;
}

}  // namespace motion::client
