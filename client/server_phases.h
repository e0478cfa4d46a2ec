// What motiond's own metrics say about a load test: the change, between a
// scrape before and one after, of its per-request queue and compute
// histograms (motion_request_queue_seconds, motion_request_compute_seconds)
// and of its batch sizes (motion_batch_size) for one method, as means and
// estimated percentiles (linear within a bucket, as Prometheus's
// histogram_quantile).
#pragma once

#include <map>
#include <string>

namespace motion::client {

// A scrape in the Prometheus text format: series (name{labels}) -> value.
using MetricSamples = std::map<std::string, double>;
MetricSamples parse_metric_samples(const std::string& text);

struct HistogramChange {
  double count = 0, sum = 0;
  std::map<double, double> buckets;  // upper bound -> cumulative count (+Inf as infinity)
  double mean() const { return count > 0 ? sum / count : 0; }
  // The estimated p-quantile, p in [0, 1] (0 when empty).
  double quantile(double p) const;
};

// The histogram `name` with label method="<method>" in `after` minus `before`.
HistogramChange histogram_change(const MetricSamples& before, const MetricSamples& after, const std::string& name,
                                 const std::string& method);

struct ServerPhases {
  HistogramChange queue, compute, batch;
};
ServerPhases server_phases(const MetricSamples& before, const MetricSamples& after, const std::string& method);

// The lines motionctl bench prints for them ("" when the server recorded no request).
std::string describe(const ServerPhases& phases, const std::string& unit);

}  // namespace motion::client
