// motion.v1.MotionService on the engine: request validation, classification
// with snapshots of the served models, the generator seam, streaming
// training jobs (one at a time) and model management. Every handler goes
// through one wrapper that applies the in-flight limit, maps exceptions to
// statuses, and records metrics and one log line.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "core/mocap/marker_mapping.h"

#include "motion/v1/motion.grpc.pb.h"
#include "server/limits.h"
#include "server/metrics.h"
#include "server/model_registry.h"

namespace motion::server {

struct ServiceOptions {
  Limits limits;
  std::string model_root;  // where Train publishes (the registry's root)
  std::string data_root;   // Train datasets live under it; empty: datasets refused
  std::string auth_token;  // required for Train and ReloadModels when not empty
  uint32_t max_in_flight = 64;
  MarkerAliases marker_aliases;  // lab name -> canonical name for Classify (--marker-aliases)
};

class MotionServiceImpl final : public v1::MotionService::Service {
 public:
  MotionServiceImpl(ServiceOptions options, std::shared_ptr<ModelRegistry> models,
                    std::shared_ptr<ServerMetrics> metrics);
  ~MotionServiceImpl() override;

  grpc::Status Classify(grpc::ServerContext* context, const v1::ClassifyRequest* request,
                        v1::ClassifyResponse* response) override;
  grpc::Status Generate(grpc::ServerContext* context, const v1::GenerateRequest* request,
                        v1::GenerateResponse* response) override;
  grpc::Status Train(grpc::ServerContext* context, const v1::TrainRequest* request,
                     grpc::ServerWriter<v1::TrainEvent>* writer) override;
  grpc::Status ListModels(grpc::ServerContext* context, const v1::ListModelsRequest* request,
                          v1::ListModelsResponse* response) override;
  grpc::Status ReloadModels(grpc::ServerContext* context, const v1::ReloadModelsRequest* request,
                            v1::ReloadModelsResponse* response) override;

  // Cancels a running training job and refuses new ones (SIGTERM).
  void begin_shutdown() { shutting_down_ = true; }
  bool training() const { return training_busy_; }

 private:
  template <class Body>
  grpc::Status handle(const char* method, const char* type, grpc::ServerContext* context, Body&& body);
  void require_token(grpc::ServerContext* context) const;

  MarkerAliases request_marker_aliases(const v1::ClassifyRequest& request) const;
  grpc::Status classify(grpc::ServerContext* context, const v1::ClassifyRequest& request,
                        v1::ClassifyResponse& response);
  grpc::Status generate(const v1::GenerateRequest& request, v1::GenerateResponse& response);
  grpc::Status train(grpc::ServerContext* context, const v1::TrainRequest& request,
                     grpc::ServerWriter<v1::TrainEvent>& writer);

  ServiceOptions options_;
  std::shared_ptr<ModelRegistry> models_;
  std::shared_ptr<ServerMetrics> metrics_;
  std::atomic<uint32_t> in_flight_{0};
  std::atomic<uint64_t> next_request_id_{1};
  std::atomic<uint64_t> next_job_id_{1};
  std::atomic<bool> training_busy_{false};
  std::atomic<bool> shutting_down_{false};
};

}  // namespace motion::server
