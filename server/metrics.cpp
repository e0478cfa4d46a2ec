#include "server/metrics.h"

#include <prometheus/text_serializer.h>

#include <algorithm>
#include <sstream>

namespace motion::server {
namespace {

constexpr const char* kService = "motion.v1.MotionService";

}  // namespace

ServerMetrics::ServerMetrics() : registry_(std::make_shared<prometheus::Registry>()) {
  using namespace prometheus;
  started_ = std::make_unique<MetricChildren<Counter>>(
      BuildCounter().Name("grpc_server_started_total").Help("RPCs started on the server.").Register(*registry_),
      std::vector<std::string>{"grpc_method", "grpc_type"}, Labels{{"grpc_service", kService}});
  handled_ = std::make_unique<MetricChildren<Counter>>(
      BuildCounter()
          .Name("grpc_server_handled_total")
          .Help("RPCs completed on the server, by status code.")
          .Register(*registry_),
      std::vector<std::string>{"grpc_method", "grpc_type", "grpc_code"}, Labels{{"grpc_service", kService}});
  handling_ = std::make_unique<MetricChildren<Histogram>>(
      BuildHistogram()
          .Name("grpc_server_handling_seconds")
          .Help("Latency of RPCs handled by the server, in seconds.")
          .Register(*registry_),
      std::vector<std::string>{"grpc_method", "grpc_type"}, Labels{{"grpc_service", kService}});
  model_info_family_ =
      &BuildGauge().Name("motion_model_info").Help("The model versions being served (value 1).").Register(*registry_);
  model_failed_family_ = &BuildGauge()
                              .Name("motion_model_load_failed")
                              .Help("Model versions the policy tried that failed to load (value 1).")
                              .Register(*registry_);
  model_requests_ = std::make_unique<MetricChildren<Counter>>(
      BuildCounter()
          .Name("motion_model_requests_total")
          .Help("Classify and Generate requests answered, by model and version.")
          .Register(*registry_),
      std::vector<std::string>{"model", "version"});
  train_jobs_family_ =
      &BuildCounter().Name("motion_train_jobs_total").Help("Training jobs, by result.").Register(*registry_);
  http_requests_ = std::make_unique<MetricChildren<Counter>>(
      BuildCounter()
          .Name("motion_http_requests_total")
          .Help("HTTP/JSON API requests answered, by method, route and HTTP status.")
          .Register(*registry_),
      std::vector<std::string>{"method", "route", "code"});
  http_seconds_ =
      std::make_unique<MetricChildren<Histogram>>(BuildHistogram()
                                                      .Name("motion_http_request_seconds")
                                                      .Help("Latency of HTTP/JSON API requests, in seconds.")
                                                      .Register(*registry_),
                                                  std::vector<std::string>{"method", "route"});
  batch_size_ = std::make_unique<MetricChildren<Histogram>>(
      BuildHistogram()
          .Name("motion_batch_size")
          .Help("Motions (Generate) or sequences (Classify) per batch the engine ran.")
          .Register(*registry_),
      std::vector<std::string>{"method"});
  queue_seconds_ = std::make_unique<MetricChildren<Histogram>>(
      BuildHistogram()
          .Name("motion_request_queue_seconds")
          .Help("Classify and Generate: from arrival to the start of the request's engine "
                "work (its batch's), in seconds.")
          .Register(*registry_),
      std::vector<std::string>{"method"});
  compute_seconds_ = std::make_unique<MetricChildren<Histogram>>(
      BuildHistogram()
          .Name("motion_request_compute_seconds")
          .Help("Classify and Generate: the request's engine work (its whole batch's when "
                "batched), in seconds.")
          .Register(*registry_),
      std::vector<std::string>{"method"});
  in_flight_ = &BuildGauge()
                    .Name("motion_requests_in_flight")
                    .Help("RPCs being handled right now, queued Classify and Generate calls included.")
                    .Register(*registry_)
                    .Add({});
  classified_ = &BuildCounter()
                     .Name("motion_classified_sequences_total")
                     .Help("Sequences classified.")
                     .Register(*registry_)
                     .Add({});
  generated_ = &BuildCounter()
                    .Name("motion_generated_sequences_total")
                    .Help("Sequences generated.")
                    .Register(*registry_)
                    .Add({});
  train_progress_ = &BuildGauge()
                         .Name("motion_train_progress_ratio")
                         .Help("Progress of the running training job, 0..1 (0 when none runs).")
                         .Register(*registry_)
                         .Add({});
  buffer_cache_bytes_ =
      &BuildGauge()
           .Name("motion_buffer_cache_bytes")
           .Help("Bytes of freed tensor buffers the engine keeps for reuse (--buffer-cache-mib caps it).")
           .Register(*registry_)
           .Add({});
  for (const char* result : {"succeeded", "failed", "cancelled"}) train_jobs_family_->Add({{"result", result}});
  open_streams_ = &BuildGauge()
                       .Name("motion_classify_streams_open")
                       .Help("ClassifyStream calls open right now.")
                       .Register(*registry_)
                       .Add({});
  carries_detected_ = &BuildCounter()
                           .Name("motion_stream_carries_detected_total")
                           .Help("Carries ClassifyStream has finished (final results sent).")
                           .Register(*registry_)
                           .Add({});
  // 0.1 ms to 1 s: the target is a final result within 5 ms of the completing frame.
  final_result_latency_ = &BuildHistogram()
                               .Name("motion_stream_final_result_seconds")
                               .Help(
                                   "ClassifyStream: from receiving the chunk whose frame completes a carry to "
                                   "handing its final result to gRPC, in seconds.")
                               .Register(*registry_)
                               .Add({}, Histogram::BucketBoundaries{0.0001, 0.00025, 0.0005, 0.001, 0.002, 0.003, 0.005,
                                                                    0.0075, 0.01, 0.025, 0.05, 0.1, 0.25, 1});
}

std::string ServerMetrics::serialize() const {
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, registry_->Collect());
  return out.str();
}

void ServerMetrics::started(const std::string& method, const std::string& type) {
  started_->get({method, type}).Increment();
}

void ServerMetrics::handled(const std::string& method, const std::string& type, const std::string& code,
                            double seconds) {
  handled_->get({method, type, code}).Increment();
  static const prometheus::Histogram::BucketBoundaries buckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                                  0.1,    0.25,  0.5,    1,     2.5,  5,     10};
  handling_->get({method, type}, buckets).Observe(seconds);
}

namespace {

void replace_gauges(prometheus::Family<prometheus::Gauge>& family, const std::string& model,
                    const std::vector<int64_t>& before, const std::vector<int64_t>& after) {
  for (int64_t v : before) {
    if (std::find(after.begin(), after.end(), v) != after.end()) continue;
    family.Remove(&family.Add({{"model", model}, {"version", std::to_string(v)}}));
  }
  for (int64_t v : after) family.Add({{"model", model}, {"version", std::to_string(v)}}).Set(1);
}

}  // namespace

void ServerMetrics::model_versions(const std::string& model, const std::vector<int64_t>& serving_before,
                                   const std::vector<int64_t>& serving_after, const std::vector<int64_t>& failed_before,
                                   const std::vector<int64_t>& failed_after) {
  replace_gauges(*model_info_family_, model, serving_before, serving_after);
  replace_gauges(*model_failed_family_, model, failed_before, failed_after);
}

void ServerMetrics::model_request(const std::string& model, int64_t version) {
  model_requests_->get({model, std::to_string(version)}).Increment();
}

void ServerMetrics::http_request(const std::string& method, const std::string& route, int code, double seconds) {
  http_requests_->get({method, route, std::to_string(code)}).Increment();
  static const prometheus::Histogram::BucketBoundaries buckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                                  0.1,    0.25,  0.5,    1,     2.5,  5,     10};
  http_seconds_->get({method, route}, buckets).Observe(seconds);
}

void ServerMetrics::batch(const std::string& method, double units) {
  static const prometheus::Histogram::BucketBoundaries buckets = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024};
  batch_size_->get({method}, buckets).Observe(units);
}

void ServerMetrics::request_phases(const std::string& method, double queue_seconds, double compute_seconds) {
  static const prometheus::Histogram::BucketBoundaries buckets = {
      0.00005, 0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 10};
  queue_seconds_->get({method}, buckets).Observe(queue_seconds);
  compute_seconds_->get({method}, buckets).Observe(compute_seconds);
}

void ServerMetrics::train_job(const std::string& result) { train_jobs_family_->Add({{"result", result}}).Increment(); }

}  // namespace motion::server
