// motion.v1.MotionService on the engine: request validation, classification
// with snapshots of the served models, the generator seam, streaming
// training jobs (one at a time) and model management. Every handler goes
// through one wrapper that applies the in-flight limit, maps exceptions to
// statuses, and records metrics and one log line.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/mocap/naming/marker_mapping.h"

#include "motion/v1/motion.grpc.pb.h"
#include "server/classify_batch.h"
#include "server/dynamic_batcher.h"
#include "server/generator_backend.h"
#include "server/limits.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/request_queue.h"
#include "server/stream_registry.h"

namespace motion::server {

struct ServiceOptions {
  Limits limits;
  std::string model_root;       // where Train publishes (the registry's root)
  std::string data_root;        // Train datasets live under it; empty: datasets refused
  std::string auth_token;       // required for Train and ReloadModels when not empty
  bool insecure_admin = false;  // without a token: Train and ReloadModels open to anyone (else refused)
  uint32_t max_in_flight = 64;  // requests being handled at once (sync methods and queued work)
  // Bytes of Classify and Generate requests waiting or running (0: unbounded).
  std::size_t max_in_flight_bytes = std::size_t{256} << 20;
  int request_workers = 0;       // threads running Classify and Generate (0: the engine's thread count)
  bool inline_requests = false;  // run them on gRPC's callback threads instead (no queue, no hand-off)
  // Dynamic batching of Classify and Generate for models whose versions.json sets none
  // (--max-batch, --max-batch-delay-us); with inline_requests every request runs alone.
  BatchSettings batching;
  // Tests only: replaces the batcher's "more requests are coming" (see DynamicBatcher).
  std::function<bool()> batch_more_coming_for_testing;
  MarkerAliases marker_aliases;  // lab name -> canonical name for Classify (--marker-aliases)
  // ClassifyStream: streams open at once, frames one stream may buffer (a carry
  // with its pre-roll), and how long a stream may go without a chunk.
  uint32_t max_streams = 64;
  int64_t stream_buffer_frames = 24000;  // 200 s at 120 Hz, 9 MiB per stream
  int64_t stream_idle_timeout_ms = 30000;
  int stream_workers = 2;  // threads running the streams' chunks (off gRPC's callback threads)
  // Bytes of events one stream may hold for a client that does not read them.
  std::size_t stream_max_unsent_bytes = std::size_t{1} << 20;
  // How long a stream that has ended waits for a client to take a pending write before it is cancelled.
  int64_t stream_write_grace_ms = 500;
};

// Classify and Generate use gRPC's callback API: their handlers put the work
// on a bounded RequestQueue and return, and the queue's workers run the
// engine and finish the call (measured against the sync server in
// docs/benchmarks.md). ClassifyStream is a callback reactor
// (classify_stream.h) whose chunks run on the stream workers, a queue of
// their own. The rest are sync methods.
class MotionServiceImpl final
    : public v1::MotionService::WithCallbackMethod_Classify<v1::MotionService::WithCallbackMethod_Generate<
          v1::MotionService::WithCallbackMethod_ClassifyStream<v1::MotionService::Service>>> {
 public:
  MotionServiceImpl(ServiceOptions options, std::shared_ptr<ModelRegistry> models,
                    std::shared_ptr<ServerMetrics> metrics);
  ~MotionServiceImpl() override;

  grpc::ServerUnaryReactor* Classify(grpc::CallbackServerContext* context, const v1::ClassifyRequest* request,
                                     v1::ClassifyResponse* response) override;
  grpc::ServerBidiReactor<v1::ClassifyStreamRequest, v1::ClassifyStreamEvent>* ClassifyStream(
      grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* Generate(grpc::CallbackServerContext* context, const v1::GenerateRequest* request,
                                     v1::GenerateResponse* response) override;
  grpc::Status Train(grpc::ServerContext* context, const v1::TrainRequest* request,
                     grpc::ServerWriter<v1::TrainEvent>* writer) override;
  grpc::Status ListModels(grpc::ServerContext* context, const v1::ListModelsRequest* request,
                          v1::ListModelsResponse* response) override;
  grpc::Status ReloadModels(grpc::ServerContext* context, const v1::ReloadModelsRequest* request,
                            v1::ReloadModelsResponse* response) override;
  grpc::Status UpdateModelVersions(grpc::ServerContext* context, const v1::UpdateModelVersionsRequest* request,
                                   v1::UpdateModelVersionsResponse* response) override;

  // Cancels a running training job, ends open streams and refuses new ones (SIGTERM).
  void begin_shutdown();
  std::size_t open_streams() const { return streams_.open(); }
  bool training() const { return training_busy_; }
  // The queue Classify and Generate wait in (null with inline_requests).
  RequestQueue* request_queue() { return queue_.get(); }

 private:
  // When and how a call reached its handler: on a sync-server thread (started, counted
  // against --max-in-flight and the in-flight gauge by handle) or through the request
  // queue (by enqueue, at arrival).
  struct Arrival {
    std::chrono::steady_clock::time_point at = std::chrono::steady_clock::now();
    bool queued = false;
  };
  // Runs body and answers its status; a `response` larger than the message limit is
  // answered RESOURCE_EXHAUSTED here, so the logged and counted status is the client's.
  template <class Body>
  grpc::Status handle(const char* method, const char* type, grpc::ServerContextBase* context, Body&& body,
                      Arrival arrival = {}, const google::protobuf::Message* response = nullptr);
  // Queues body for the request workers (RESOURCE_EXHAUSTED when the queue is full); the
  // reactor finishes with its status.
  template <class Body>
  grpc::ServerUnaryReactor* enqueue(const char* method, grpc::CallbackServerContext* context,
                                    const google::protobuf::Message& request, const google::protobuf::Message* response,
                                    Body&& body);
  // Queues work(reactor, arrival) for the request workers; the work answers the call
  // (RESOURCE_EXHAUSTED here when the queue is full). A batched call counts in batch_preparing_ from
  // here until its work has joined or opened a batch (or been answered), so no batch closes while a
  // worker holds it between the queue and the batcher.
  template <class Work>
  grpc::ServerUnaryReactor* submit(const char* method, grpc::CallbackServerContext* context,
                                   const google::protobuf::Message& request, Work&& work);
  // The end of every call: the response size limit, metrics and the log line; returns the client's status.
  grpc::Status conclude(const char* method, const char* type, grpc::ServerContextBase* context, uint64_t id,
                        grpc::Status status, Arrival arrival, const google::protobuf::Message* response);
  void log_call(const char* method, grpc::ServerContextBase* context, uint64_t id, const grpc::Status& status,
                double seconds) const;
  // Maps what body threw to the client's status (internal failures: INTERNAL with the request id).
  grpc::Status failure_status(const char* method, uint64_t id, std::exception_ptr error) const;
  void require_token(grpc::ServerContextBase* context) const;

  grpc::Status classify(grpc::ServerContextBase* context, const v1::ClassifyRequest& request,
                        v1::ClassifyResponse& response);
  // Generate: the checks and the engine's request (prepare), the answer from the motions.
  struct PreparedGenerate {
    std::shared_ptr<const GeneratorBackend> generator;
    GenerationRequest request;
  };
  // A queued call on its way through a batcher.
  template <class Request, class Response, class Prepared>
  struct PendingCall {
    grpc::CallbackServerContext* context;
    const Request* request;
    Response* response;
    grpc::ServerUnaryReactor* reactor;
    Arrival arrival;
    uint64_t id = 0;
    Prepared prepared;
  };
  using PendingGenerate = PendingCall<v1::GenerateRequest, v1::GenerateResponse, PreparedGenerate>;
  using PendingClassify = PendingCall<v1::ClassifyRequest, v1::ClassifyResponse, PreparedClassify>;
  // Answers a queued call: conclude, the in-flight gauge, Finish.
  template <class Call>
  void finish(const char* method, Call& call, const grpc::Status& status);
  grpc::Status generate(const v1::GenerateRequest& request, v1::GenerateResponse& response);
  PreparedGenerate prepare_generate(const v1::GenerateRequest& request) const;
  void answer_generate(const v1::GenerateRequest& request, const GeneratorBackend& generator,
                       const std::vector<GeneratedSequence>& generated, v1::GenerateResponse& response);
  BatchSettings batch_settings(const std::string& model) const;
  void start_generate(PendingGenerate call);
  void run_generate_batch(std::vector<PendingGenerate>& batch);
  PreparedClassify prepare_classify(grpc::ServerContextBase* context, const v1::ClassifyRequest& request) const;
  void start_classify(PendingClassify call);
  void run_classify_batch(std::vector<PendingClassify>& batch);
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
  // Whether a request that could join an open batch may still come: one waits in the queue or a
  // request worker has taken one and not yet added it to a batch (batch_preparing_).
  bool batch_more_coming() const;
  // A worker holding a batch open runs the next waiting call itself (false when none waits).
  bool help_batch();
  std::atomic<int> batch_preparing_{0};
  DynamicBatcher<PendingGenerate> generate_batcher_{[this] { return batch_more_coming(); },
                                                    [this] { return help_batch(); }};
  DynamicBatcher<PendingClassify> classify_batcher_{[this] { return batch_more_coming(); },
                                                    [this] { return help_batch(); }};
  RequestQueue stream_workers_;  // before streams_: the registry's watchdog hands them work
  StreamRegistry streams_;
  std::unique_ptr<RequestQueue>
      queue_;  // null with inline_requests; last: its workers use the members above until it is destroyed
};

}  // namespace motion::server
