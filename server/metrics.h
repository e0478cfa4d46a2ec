// The server's Prometheus metrics (prometheus-cpp), served on their own
// HTTP port by motiond (--metrics-listen). Names follow the Prometheus
// conventions and go-grpc-prometheus for the grpc_server_* series.
#pragma once

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "server/metric_children.h"

namespace motion::server {

class ServerMetrics {
 public:
  ServerMetrics();

  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }
  // The current values in the Prometheus text format.
  std::string serialize() const;

  void started(const std::string& method, const std::string& type);
  void handled(const std::string& method, const std::string& type, const std::string& code, double seconds);
  prometheus::Gauge& in_flight() { return *in_flight_; }
  // motion_batch_size{method}: units (motions, sequences) per batch the engine ran.
  void batch(const std::string& method, double units);
  // motion_request_queue_seconds{method} (arrival to the start of its engine work) and
  // motion_request_compute_seconds{method} (its engine work: its batch's, when batched).
  void request_phases(const std::string& method, double queue_seconds, double compute_seconds);
  void classified(double sequences) { classified_->Increment(sequences); }
  void generated(double sequences) { generated_->Increment(sequences); }
  // motion_model_info{model, version} = 1 for every serving version, and
  // motion_model_load_failed{model, version} = 1 for every version that failed to load.
  void model_versions(const std::string& model, const std::vector<int64_t>& serving_before,
                      const std::vector<int64_t>& serving_after, const std::vector<int64_t>& failed_before,
                      const std::vector<int64_t>& failed_after);
  // motion_model_requests_total{model, version}: requests answered by a model version.
  void model_request(const std::string& model, int64_t version);
  void train_job(const std::string& result);  // succeeded | failed | cancelled
  prometheus::Gauge& train_progress() { return *train_progress_; }
  prometheus::Gauge& buffer_cache_bytes() { return *buffer_cache_bytes_; }
  // ClassifyStream: open streams, carries finished, and the final result's latency.
  prometheus::Gauge& open_streams() { return *open_streams_; }
  void carry_detected() { carries_detected_->Increment(); }
  void final_result_latency(double seconds) { final_result_latency_->Observe(seconds); }
  // The HTTP/JSON API: motion_http_requests_total{method, route, code} and
  // motion_http_request_seconds{method, route} (route: the template, e.g. /v1/models/{name}/versions).
  void http_request(const std::string& method, const std::string& route, int code, double seconds);

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  template <class Metric>
  using Children = std::unique_ptr<MetricChildren<Metric>>;
  Children<prometheus::Counter> started_, handled_, model_requests_, http_requests_;
  Children<prometheus::Histogram> handling_, http_seconds_, batch_size_, queue_seconds_, compute_seconds_;
  prometheus::Family<prometheus::Gauge>* model_info_family_;
  prometheus::Family<prometheus::Gauge>* model_failed_family_;
  prometheus::Family<prometheus::Counter>* train_jobs_family_;
  prometheus::Gauge* in_flight_;
  prometheus::Counter* classified_;
  prometheus::Counter* generated_;
  prometheus::Gauge* train_progress_;
  prometheus::Gauge* buffer_cache_bytes_;
  prometheus::Gauge* open_streams_;
  prometheus::Counter* carries_detected_;
  prometheus::Histogram* final_result_latency_;
};

}  // namespace motion::server
