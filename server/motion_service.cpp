#include "server/motion_service.h"

#include "core/io/utc_time.h"

#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/io/atomic_file.h"
#include "core/io/comma_list.h"
#include "core/mocap/invalid_trial.h"
#include "core/mocap/naming/label_vocabulary.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/parallel/thread_pool.h"
#include "core/tensor/storage.h"
#include "server/classify_stream.h"
#include "server/client_text.h"
#include "server/convert.h"
#include "server/generate_request.h"
#include "server/generated_animation.h"
#include "server/request_cost.h"
#include "server/request_error.h"
#include "server/scene_placement.h"
#include "server/status_code_name.h"
#include "server/train_job.h"
#include "server/trial_classification.h"

namespace motion::server {
namespace {

bool constant_time_equal(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// The point set of a request's first sequence; markers when it names an unknown one (its conversion says so).
PointSet first_point_set(const v1::ClassifyRequest& request) {
  try {
    return parse_point_set(request.sequences(0).point_set());
  } catch (const std::invalid_argument&) {
    return PointSet::kMarkers;
  }
}

double seconds_between(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

grpc::Status interrupted(grpc::ServerContextBase* context) {
  if (context->deadline() <= std::chrono::system_clock::now()) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded");
  }
  return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
}

// The request's version field; throws INVALID_ARGUMENT naming `field`.
VersionSelector version_selector(const v1::ModelVersion& version, const std::string& field) {
  VersionSelector selector;
  if (version.selector_case() == v1::ModelVersion::kNumber) {
    if (version.number() < 1) {
      throw invalid_argument(field + ".number: must be >= 1 (got " + std::to_string(version.number()) + ")");
    }
    selector.version = version.number();
  } else if (version.selector_case() == v1::ModelVersion::kLabel) {
    try {
      check_label_name(version.label());
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(field + "." + e.what());
    }
    selector.label = version.label();
  }
  return selector;
}

}  // namespace

MotionServiceImpl::MotionServiceImpl(ServiceOptions options, std::shared_ptr<ModelRegistry> models,
                                     std::shared_ptr<ServerMetrics> metrics)
    : options_(std::move(options)),
      models_(std::move(models)),
      metrics_(std::move(metrics)),
      // Each open stream has at most a chunk and a cancel waiting.
      stream_workers_(std::max(1, options_.stream_workers), std::size_t{2} * options_.max_streams + 2),
      streams_(options_.max_streams, std::chrono::milliseconds(options_.stream_idle_timeout_ms)),
      queue_(options_.inline_requests
                 ? nullptr
                 : std::make_unique<RequestQueue>(
                       options_.request_workers > 0 ? options_.request_workers : num_threads(),
                       std::max<std::size_t>(1, options_.max_in_flight), options_.max_in_flight_bytes)) {}

MotionServiceImpl::~MotionServiceImpl() = default;

void MotionServiceImpl::begin_shutdown() {
  shutting_down_ = true;
  streams_.shutdown();
}

grpc::Status MotionServiceImpl::failure_status(const char* method, uint64_t id, std::exception_ptr error) const {
  try {
    std::rethrow_exception(error);
  } catch (const RequestError& e) {
    return e.status();
  } catch (const VersionNotServing& e) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, std::string("version: ") + e.what());
  } catch (const std::bad_alloc&) {
    spdlog::error("rpc id={} method={} out of memory", id, method);
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "out of memory");
  } catch (const std::exception& e) {
    spdlog::error("rpc id={} method={} internal error: {}", id, method, e.what());
  } catch (...) {
    spdlog::error("rpc id={} method={} internal error: an exception that is not std::exception", id, method);
  }
  return grpc::Status(grpc::StatusCode::INTERNAL, "internal error (request id " + std::to_string(id) +
                                                      "); the server log has the details under this id");
}

template <class Body>
grpc::Status MotionServiceImpl::handle(const char* method, const char* type, grpc::ServerContextBase* context,
                                       Body&& body, Arrival arrival, const google::protobuf::Message* response) {
  const uint64_t id = next_request_id_++;
  uint32_t now_in_flight = 0;
  if (!arrival.queued) {
    metrics_->started(method, type);
    metrics_->in_flight().Increment();
    now_in_flight = ++in_flight_;
  }
  grpc::Status status;
  try {
    if (now_in_flight > options_.max_in_flight) {
      status = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                            "server saturated: " + std::to_string(options_.max_in_flight) +
                                " requests in flight (the limit); retry later");
    } else if (context->IsCancelled()) {
      status = interrupted(context);
    } else {
      // One request's engine work stays on its thread (a request worker, or gRPC's):
      // requests run in parallel with each other instead of queueing for the shared workers.
      const SerialRegion serial;
      status = body();
    }
  } catch (...) {
    status = failure_status(method, id, std::current_exception());
  }
  return conclude(method, type, context, id, status, arrival, response);
}

grpc::Status MotionServiceImpl::conclude(const char* method, const char* type, grpc::ServerContextBase* context,
                                         uint64_t id, grpc::Status status, Arrival arrival,
                                         const google::protobuf::Message* response) {
  if (status.ok() && response) status = response_size_status(*response, options_.limits);
  status = grpc::Status(status.error_code(), bounded_status_message(status.error_message()));
  if (!arrival.queued) {
    --in_flight_;
    metrics_->in_flight().Decrement();
  }
  metrics_->buffer_cache_bytes().Set(static_cast<double>(storage_cache_bytes()));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - arrival.at).count();
  metrics_->handled(method, type, status_code_name(status.error_code()), seconds);
  log_call(method, context, id, status, seconds);
  return status;
}

void MotionServiceImpl::log_call(const char* method, grpc::ServerContextBase* context, uint64_t id,
                                 const grpc::Status& status, double seconds) const {
  std::string request_id;
  const auto meta = context->client_metadata().find("x-request-id");
  if (meta != context->client_metadata().end()) {
    request_id = " request_id=" + client_text(std::string_view(meta->second.data(), meta->second.size()));
  }
  if (status.ok()) {
    spdlog::info("rpc id={} method={} status={} latency_ms={:.3f} peer={}{}", id, method,
                 status_code_name(status.error_code()), seconds * 1e3, context->peer(), request_id);
  } else {
    spdlog::warn("rpc id={} method={} status={} latency_ms={:.3f} peer={}{} error='{}'", id, method,
                 status_code_name(status.error_code()), seconds * 1e3, context->peer(), request_id,
                 status.error_message());
  }
}

template <class Body>
grpc::ServerUnaryReactor* MotionServiceImpl::enqueue(const char* method, grpc::CallbackServerContext* context,
                                                     const google::protobuf::Message& request,
                                                     const google::protobuf::Message* response, Body&& body) {
  if (!queue_) {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(handle(method, "unary", context, body, Arrival{}, response));
    return reactor;
  }
  return submit(method, context, request,
                [this, method, context, response, body = std::forward<Body>(body)](grpc::ServerUnaryReactor* reactor,
                                                                                   Arrival arrival) mutable {
                  const auto started = std::chrono::steady_clock::now();
                  const grpc::Status status = handle(method, "unary", context, body, arrival, response);
                  metrics_->request_phases(method, seconds_between(arrival.at, started),
                                           seconds_between(started, std::chrono::steady_clock::now()));
                  metrics_->in_flight().Decrement();  // before the client can see the answer
                  reactor->Finish(status);
                });
}

template <class Work>
grpc::ServerUnaryReactor* MotionServiceImpl::submit(const char* method, grpc::CallbackServerContext* context,
                                                    const google::protobuf::Message& request, Work&& work) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  // Counted from arrival: the latency histogram and the in-flight gauge include the wait.
  const Arrival arrival{std::chrono::steady_clock::now(), true};
  metrics_->started(method, "unary");
  metrics_->in_flight().Increment();
  // The request's bytes count against the queue's budget until its work has run.
  const std::size_t bytes = request.ByteSizeLong();
  RequestQueue::Refusal why = RequestQueue::Refusal::kNone;
  ++batch_preparing_;
  const bool queued = queue_->submit(
      [reactor, arrival, work = std::forward<Work>(work)]() mutable { work(reactor, arrival); }, bytes, &why);
  if (!queued) {
    --batch_preparing_;
    const grpc::Status status = handle(
        method, "unary", context,
        [this, why, bytes] {
          if (why == RequestQueue::Refusal::kBytes) {
            return grpc::Status(
                grpc::StatusCode::RESOURCE_EXHAUSTED,
                "server saturated: requests in flight hold " + std::to_string(queue_->bytes_in_flight()) +
                    " bytes and this one " + std::to_string(bytes) + " more, over the budget of " +
                    std::to_string(queue_->byte_budget()) + " bytes (--max-in-flight-mib); retry later");
          }
          return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                              "server saturated: " + std::to_string(queue_->capacity()) +
                                  " requests waiting (the limit, --max-in-flight); retry later");
        },
        arrival);
    metrics_->in_flight().Decrement();
    reactor->Finish(status);
  }
  return reactor;
}

void MotionServiceImpl::require_token(grpc::ServerContextBase* context) const {
  if (options_.auth_token.empty()) {
    if (options_.insecure_admin) return;
    throw RequestError(grpc::StatusCode::PERMISSION_DENIED,
                       "Train and ReloadModels are disabled: the server has no --auth-token-file "
                       "(or start it with --insecure-admin to open them to anyone who reaches the port)");
  }
  const auto it = context->client_metadata().find("authorization");
  if (it == context->client_metadata().end()) {
    throw RequestError(grpc::StatusCode::UNAUTHENTICATED, "this method needs 'authorization: Bearer <token>' metadata");
  }
  const std::string value(it->second.data(), it->second.size());
  const std::string prefix = "Bearer ";
  if (value.rfind(prefix, 0) != 0 || !constant_time_equal(value.substr(prefix.size()), options_.auth_token)) {
    throw RequestError(grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token");
  }
}

// ------------------------------------------------------------------ Classify

grpc::ServerUnaryReactor* MotionServiceImpl::Classify(grpc::CallbackServerContext* context,
                                                      const v1::ClassifyRequest* request,
                                                      v1::ClassifyResponse* response) {
  if (!queue_) {
    return enqueue("Classify", context, *request, response,
                   [this, context, request, response] { return classify(context, *request, *response); });
  }
  return submit("Classify", context, *request,
                [this, context, request, response](grpc::ServerUnaryReactor* reactor, Arrival arrival) {
                  start_classify(PendingClassify{context, request, response, reactor, arrival, 0, {}});
                });
}

grpc::Status MotionServiceImpl::classify(grpc::ServerContextBase* context, const v1::ClassifyRequest& request,
                                         v1::ClassifyResponse& response) {
  const PreparedClassify prepared = prepare_classify(context, request);
  answer_classify(request, prepared, classify_windows({&prepared}).front(), response);
  metrics_->classified(request.sequences_size());
  for (const auto& c : prepared.used) metrics_->model_request(c->name, c->version);
  return grpc::Status::OK;
}

PreparedClassify MotionServiceImpl::prepare_classify(grpc::ServerContextBase* context,
                                                     const v1::ClassifyRequest& request) const {
  const Limits& limits = options_.limits;
  if (request.sequences_size() == 0) throw invalid_argument("sequences: at least one sequence is required");
  if (static_cast<uint32_t>(request.sequences_size()) > limits.max_sequences) {
    throw invalid_argument("sequences: " + std::to_string(request.sequences_size()) +
                           " sequences exceed the limit of " + std::to_string(limits.max_sequences) + " per request");
  }
  if (request.input_kind() != v1::INPUT_KIND_RAW_TRIAL && request.input_kind() != v1::INPUT_KIND_SAMPLED_WINDOW) {
    throw invalid_argument("input_kind: unknown value " + std::to_string(request.input_kind()));
  }
  const bool windows = request.input_kind() == v1::INPUT_KIND_SAMPLED_WINDOW;
  // One snapshot of the served models for the whole request.
  const VersionSelector selector = version_selector(request.version(), "version");
  // Each point set's models looked up once (the first sequence's now: an unknown task fails before the work).
  RequestClassifiers served(*models_, request.tasks(), selector);
  (void)served.of(windows ? PointSet::kMarkers : first_point_set(request));
  check_cost(classify_cost(request), limits);
  const MarkerAliases aliases = overlay_marker_aliases(options_.marker_aliases, request.marker_aliases());
  PreparedClassify prepared;
  for (int i = 0; i < request.sequences_size(); ++i) {
    if (context->IsCancelled()) {
      const grpc::Status status = interrupted(context);
      throw RequestError(status.error_code(), status.error_message());
    }
    const std::string field = "sequences[" + std::to_string(i) + "]";
    const v1::Sequence& s = request.sequences(i);
    auto& sequence = prepared.sequences.emplace_back();
    try {
      if (windows) {
        const ServedClassifiers& markers = served.of(PointSet::kMarkers);
        const int64_t frames = markers.front()->model->preprocessing.sampling.frames;
        const FeatureMatrix features = sampled_window_features(to_sampled_window(s, field, limits, frames), frames);
        for (const auto& c : markers) sequence.push_back({c, features});
      } else {
        const RawInput input = to_raw_input(s, field, limits, aliases);
        const ServedClassifiers& set = served.of(input.point_set);
        std::vector<FeatureMatrix> w = raw_trial_windows(input.trial, set, input.aliases);
        for (std::size_t k = 0; k < set.size(); ++k) sequence.push_back({set[k], std::move(w[k])});
      }
    } catch (const RequestError&) {
      throw;
    } catch (const RejectedTrial& e) {
      throw invalid_argument(field + ": " + e.what());
    } catch (const NoMotionError& e) {
      throw RequestError(grpc::StatusCode::FAILED_PRECONDITION, field + ": " + e.what());
    } catch (const InvalidTrial& e) {
      throw invalid_argument(field + ": " + e.what());
    }  // anything else is the engine's fault: INTERNAL (failure_status)
  }
  prepared.used = served.used();
  return prepared;
}

// On a request worker: the checks and the preprocessing, then the request joins (or opens) its batch.
void MotionServiceImpl::start_classify(PendingClassify call) {
  call.id = next_request_id_++;
  grpc::Status status;
  try {
    if (call.context->IsCancelled()) {
      status = interrupted(call.context);
    } else {
      const SerialRegion serial;  // the preprocessing stays on this worker
      call.prepared = prepare_classify(call.context, *call.request);
    }
  } catch (...) {
    status = failure_status("Classify", call.id, std::current_exception());
  }
  if (!status.ok()) {
    --batch_preparing_;
    return finish("Classify", call, status);
  }
  // Requests for the same models batch together (their versions may differ: each classifier runs its own windows).
  std::string key;
  for (const auto& c : call.prepared.used) key += c->name + ",";
  const BatchSettings settings = batch_settings(call.prepared.used.front()->name);
  const auto units = static_cast<uint32_t>(call.request->sequences_size());
  // The call stops counting as on its way where it joins or opens a batch (under the batcher's lock).
  classify_batcher_.add(
      key, std::move(call), units, settings, [this](std::vector<PendingClassify>& batch) { run_classify_batch(batch); },
      [this] { --batch_preparing_; });
}

// A closed batch: its cancelled and expired calls answered at once, the rest's windows one forward pass per model.
void MotionServiceImpl::run_classify_batch(std::vector<PendingClassify>& batch) {
  std::vector<PendingClassify*> live;
  std::vector<const PreparedClassify*> requests;
  uint32_t sequences = 0;
  for (PendingClassify& call : batch) {
    if (call.context->IsCancelled()) {
      finish("Classify", call, interrupted(call.context));
      continue;
    }
    live.push_back(&call);
    requests.push_back(&call.prepared);
    sequences += static_cast<uint32_t>(call.request->sequences_size());
  }
  if (live.empty()) return;
  metrics_->batch("Classify", sequences);
  const auto started = std::chrono::steady_clock::now();
  std::vector<RequestProbabilities> probabilities;
  std::exception_ptr failure;
  try {
    const SerialRegion serial;  // the batch's engine work stays on this worker
    probabilities = classify_windows(requests);
  } catch (...) {
    failure = std::current_exception();
  }
  const double compute = seconds_between(started, std::chrono::steady_clock::now());
  for (std::size_t i = 0; i < live.size(); ++i) {
    PendingClassify& call = *live[i];
    grpc::Status status;
    try {
      if (failure) std::rethrow_exception(failure);
      answer_classify(*call.request, call.prepared, probabilities[i], *call.response);
      metrics_->classified(call.request->sequences_size());
      for (const auto& c : call.prepared.used) metrics_->model_request(c->name, c->version);
    } catch (...) {
      status = failure_status("Classify", call.id, std::current_exception());
    }
    metrics_->request_phases("Classify", seconds_between(call.arrival.at, started), compute);
    finish("Classify", call, status);
  }
}

// ------------------------------------------------------------------ ClassifyStream

grpc::ServerBidiReactor<v1::ClassifyStreamRequest, v1::ClassifyStreamEvent>* MotionServiceImpl::ClassifyStream(
    grpc::CallbackServerContext* context) {
  const StreamServices services{*models_,
                                *metrics_,
                                streams_,
                                options_.limits,
                                options_.marker_aliases,
                                options_.stream_buffer_frames,
                                stream_workers_,
                                options_.stream_max_unsent_bytes,
                                std::chrono::milliseconds(options_.stream_write_grace_ms)};
  return new ClassifyStreamReactor(context, services, next_request_id_++);
}

// ------------------------------------------------------------------ Generate

grpc::ServerUnaryReactor* MotionServiceImpl::Generate(grpc::CallbackServerContext* context,
                                                      const v1::GenerateRequest* request,
                                                      v1::GenerateResponse* response) {
  if (!queue_) {
    return enqueue("Generate", context, *request, response,
                   [this, request, response] { return generate(*request, *response); });
  }
  return submit("Generate", context, *request,
                [this, context, request, response](grpc::ServerUnaryReactor* reactor, Arrival arrival) {
                  start_generate(PendingGenerate{context, request, response, reactor, arrival, 0, {}});
                });
}

grpc::Status MotionServiceImpl::generate(const v1::GenerateRequest& request, v1::GenerateResponse& response) {
  const PreparedGenerate prepared = prepare_generate(request);
  answer_generate(request, *prepared.generator, prepared.generator->generate(prepared.request), response);
  return grpc::Status::OK;
}

MotionServiceImpl::PreparedGenerate MotionServiceImpl::prepare_generate(const v1::GenerateRequest& request) const {
  const Limits& limits = options_.limits;
  check_generate_request(request, limits);
  // One snapshot of the generator for the whole request.
  std::shared_ptr<const GeneratorBackend> generator =
      models_->generator(request.model(), version_selector(request.version(), "version"));
  if (!generator) {
    if (request.model().empty() || !models_->generator()) {
      throw RequestError(grpc::StatusCode::FAILED_PRECONDITION, "no generator model is loaded");
    }
    throw RequestError(grpc::StatusCode::NOT_FOUND, "model: no generator named '" + client_text(request.model()) +
                                                        "' (serving '" + models_->generator()->name() + "')");
  }
  const double rate = request.output_frame_rate_hz();
  RequestCost cost = generate_cost(request.count(), generator->max_frames(rate), rate);
  if (request.has_animation()) {
    const double animation_rate = character_animation_options(request.animation()).frame_rate_hz;
    cost = combined_cost(cost,
                         animation_cost(request.count(), generator->max_frames(animation_rate), request.animation()));
  }
  check_cost(cost, limits);
  GenerationRequest g = generation_request(request, *generator);
  const v1::Placement& p = request.placement();
  g.scene = scene_labels(p, generator->scene_inputs(), generator->name(), limits.max_abs_position_m);
  g.face_heading = p.has_bowl_end_x_m();
  return {std::move(generator), std::move(g)};
}

void MotionServiceImpl::answer_generate(const v1::GenerateRequest& request, const GeneratorBackend& generator,
                                        const std::vector<GeneratedSequence>& generated,
                                        v1::GenerateResponse& response) {
  // The labels are checked against the schema: what the generator throws is internal.
  for (const GeneratedSequence& m : generated) {
    if (!std::all_of(m.trial.positions.begin(), m.trial.positions.end(), [](double v) { return std::isfinite(v); })) {
      throw std::runtime_error("generator " + generator.name() + " version " + std::to_string(generator.version()) +
                               ": motion " + m.trial.id + " has a non-finite position");
    }
    *response.add_sequences() = to_sequence(m.trial);
    response.add_durations_s(m.duration_s);
    if (request.has_animation()) *response.add_animations() = generated_animation(m.trial, request.animation());
  }
  response.set_model_name(generator.name());
  response.set_model_version(generator.version());
  metrics_->generated(static_cast<double>(generated.size()));
  metrics_->model_request(generator.name(), generator.version());
}

BatchSettings MotionServiceImpl::batch_settings(const std::string& model) const {
  const BatchingConfig configured = models_->batching(model);
  BatchSettings settings = options_.batching;
  if (configured.max_batch) settings.max_batch = static_cast<uint32_t>(*configured.max_batch);
  if (configured.max_delay_us) settings.max_delay = std::chrono::microseconds(*configured.max_delay_us);
  return settings;
}

// On a request worker: the checks, then the request joins (or opens) its batch.
void MotionServiceImpl::start_generate(PendingGenerate call) {
  call.id = next_request_id_++;
  grpc::Status status;
  try {
    if (call.context->IsCancelled()) {
      status = interrupted(call.context);
    } else {
      call.prepared = prepare_generate(*call.request);
    }
  } catch (...) {
    status = failure_status("Generate", call.id, std::current_exception());
  }
  if (!status.ok()) {
    --batch_preparing_;
    return finish("Generate", call, status);
  }
  const GenerationRequest& g = call.prepared.request;
  // Motions batch together when they come from the same generator snapshot (model and version) and
  // share the settings the network's call takes whole: the output rate and the truncation.
  std::ostringstream key;
  // Exact values (hexadecimal floats): two settings that differ in any bit never share a batch.
  key << static_cast<const void*>(call.prepared.generator.get()) << '/' << std::hexfloat << g.output_rate_hz << '/';
  if (g.truncation)
    key << *g.truncation;
  else
    key << "default";
  const BatchSettings settings = batch_settings(call.prepared.generator->name());
  const uint32_t units = g.count;
  // The call stops counting as on its way where it joins or opens a batch (under the batcher's lock).
  generate_batcher_.add(
      key.str(), std::move(call), units, settings,
      [this](std::vector<PendingGenerate>& batch) { run_generate_batch(batch); }, [this] { --batch_preparing_; });
}

// A closed batch: its cancelled and expired calls answered at once, the rest in one call of the network.
void MotionServiceImpl::run_generate_batch(std::vector<PendingGenerate>& batch) {
  std::vector<PendingGenerate*> live;
  std::vector<const GenerationRequest*> requests;
  uint32_t motions = 0;
  for (PendingGenerate& call : batch) {
    if (call.context->IsCancelled()) {
      finish("Generate", call, interrupted(call.context));
      continue;
    }
    live.push_back(&call);
    requests.push_back(&call.prepared.request);
    motions += call.prepared.request.count;
  }
  if (live.empty()) return;
  metrics_->batch("Generate", motions);
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::vector<GeneratedSequence>> generated;
  std::exception_ptr failure;
  try {
    const SerialRegion serial;  // the batch's engine work stays on this worker
    generated = live.front()->prepared.generator->generate_batch(requests);
  } catch (...) {
    failure = std::current_exception();
  }
  const double compute = seconds_between(started, std::chrono::steady_clock::now());
  for (std::size_t i = 0; i < live.size(); ++i) {
    PendingGenerate& call = *live[i];
    grpc::Status status;
    try {
      if (failure) std::rethrow_exception(failure);
      answer_generate(*call.request, *call.prepared.generator, generated[i], *call.response);
    } catch (...) {
      status = failure_status("Generate", call.id, std::current_exception());
    }
    metrics_->request_phases("Generate", seconds_between(call.arrival.at, started), compute);
    finish("Generate", call, status);
  }
}

template <class Call>
void MotionServiceImpl::finish(const char* method, Call& call, const grpc::Status& status) {
  const grpc::Status answered = conclude(method, "unary", call.context, call.id, status, call.arrival, call.response);
  metrics_->in_flight().Decrement();  // before the client can see the answer
  call.reactor->Finish(answered);
}

bool MotionServiceImpl::batch_more_coming() const {
  if (options_.batch_more_coming_for_testing) return options_.batch_more_coming_for_testing();
  // Calls join a batch through the request workers, the ones holding a batch open included (they run
  // the waiting calls themselves: help_batch).
  if (!queue_) return false;
  return batch_preparing_ > 0 || queue_->waiting() > 0;
}

bool MotionServiceImpl::help_batch() { return queue_ && queue_->run_one(); }

// ------------------------------------------------------------------ Train

grpc::Status MotionServiceImpl::Train(grpc::ServerContext* context, const v1::TrainRequest* request,
                                      grpc::ServerWriter<v1::TrainEvent>* writer) {
  return handle("Train", "server_stream", context, [&] { return train(context, *request, *writer); });
}

grpc::Status MotionServiceImpl::train(grpc::ServerContext* context, const v1::TrainRequest& request,
                                      grpc::ServerWriter<v1::TrainEvent>& writer) {
  require_token(context);
  if (shutting_down_) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down");
  const TrainPlan plan = plan_training(request, options_.data_root, options_.model_root);
  if (plan.publish && options_.model_root.empty()) {
    throw RequestError(grpc::StatusCode::FAILED_PRECONDITION, "publish: the server has no --model-root");
  }
  bool expected = false;
  if (!training_busy_.compare_exchange_strong(expected, true)) {
    throw RequestError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                       "a training job is already running (one at a time); retry when it has finished");
  }
  struct BusyReset {
    std::atomic<bool>& flag;
    ServerMetrics& metrics;
    ~BusyReset() {
      metrics.train_progress().Set(0);
      flag = false;
    }
  } busy_reset{training_busy_, *metrics_};

  // Unique across restarts too: a generator job's checkpoint is named by it.
  const std::string job_id = "train-" + compact_utc_time() + "-" + std::to_string(next_job_id_++);
  spdlog::info("train job={} model={} data='{}' epochs={} publish={}", job_id, plan.model_name, plan.describe,
               plan.epochs, plan.publish);

  std::mutex mutex;
  std::condition_variable ready;
  std::deque<v1::TrainEvent> queue;
  bool done = false;
  TrainJobResult result;
  auto emit = [&](v1::TrainEvent event) {
    std::lock_guard lock(mutex);
    queue.push_back(std::move(event));
    ready.notify_one();
  };
  auto ratio = [this](double r) { metrics_->train_progress().Set(r); };
  std::jthread worker([&](std::stop_token stop) {
    TrainJobResult r = run_training(plan, job_id, options_.model_root, *models_, emit, ratio, stop);
    std::lock_guard lock(mutex);
    result = std::move(r);
    done = true;
    ready.notify_one();
  });

  bool client_gone = false;
  for (;;) {
    std::deque<v1::TrainEvent> batch;
    bool finished = false;
    {
      std::unique_lock lock(mutex);
      ready.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue.empty() || done; });
      batch.swap(queue);
      finished = done;
    }
    for (auto& event : batch) {
      if (!client_gone && !writer.Write(event)) client_gone = true;
    }
    if (!client_gone && (context->IsCancelled() || shutting_down_)) client_gone = true;
    if (client_gone) worker.request_stop();
    if (finished) break;
  }
  worker.join();
  return_freed_memory_to_the_system();  // the trainer kept freed memory in the heap for its steps

  switch (result.outcome) {
    case TrainOutcome::kFinished:
      metrics_->train_job("succeeded");
      spdlog::info("train job={} finished", job_id);
      return grpc::Status::OK;
    case TrainOutcome::kCancelled:
      metrics_->train_job("cancelled");
      spdlog::info("train job={} cancelled; served models untouched", job_id);
      if (shutting_down_)
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down; training cancelled");
      return interrupted(context);
    case TrainOutcome::kFailed:
      break;
  }
  metrics_->train_job("failed");
  spdlog::warn("train job={} failed: {}", job_id, result.reason);
  return grpc::Status(result.precondition ? grpc::StatusCode::FAILED_PRECONDITION : grpc::StatusCode::INTERNAL,
                      "training failed: " + result.reason);
}

// ------------------------------------------------------------------ Models

namespace {

// A provenance value that is a number, as a metric; anything else is left out.
void add_metric(v1::ModelInfo& info, const std::string& name, const std::string& value) {
  try {
    (*info.mutable_metrics())[name] = std::stod(value);
  } catch (const std::exception&) {
  }
}

template <typename Message>
void add_generator_schema(const GeneratorBackend& generator, Message* m) {
  for (const auto& entry : generator.label_schema()) {
    v1::LabelSchema* l = m->add_labels();
    l->set_name(entry.name);
    for (const auto& v : entry.values) l->add_values(v);
    l->set_default_value(entry.default_value);
  }
  for (const SceneInput& input : generator.scene_inputs()) {
    v1::SceneInputRange* r = m->add_scene_inputs();
    r->set_name(input.name);
    r->set_min(input.lo);
    r->set_max(input.hi);
    r->set_default_value(input.default_value);
  }
}

void fill_model_info(const ModelStatus& s, v1::ModelInfo* m) {
  m->set_name(s.name);
  m->set_kind(s.kind);
  m->set_version(s.version);
  for (int64_t v : s.versions) m->add_versions(v);
  m->set_state(s.version > 0 ? v1::MODEL_STATE_AVAILABLE : v1::MODEL_STATE_FAILED);
  m->set_error(s.error);
  m->set_policy(s.policy);
  m->set_policy_from_file(s.policy_from_file);
  for (const auto& [label, v] : s.config.labels) (*m->mutable_version_labels())[label] = v;
  for (int64_t v : s.state.serving) m->add_serving_versions(v);
  for (int64_t v : s.config.unserved) m->add_unserved_versions(v);
  for (const auto& [v, error] : s.failed) (*m->mutable_failed_versions())[v] = error;
  m->set_default_generator(s.default_generator);
  if (s.classifier) {
    const ClassifierModel& c = *s.classifier->model;
    m->set_task(to_string(c.task()));
    for (const auto& name : c.classes()) m->add_classes(name);
    for (const auto& [k, v] : c.provenance) {
      (*m->mutable_provenance())[k] = v;
      if (k == "validation_accuracy" || k == "best_epoch" || k == "epochs_run") add_metric(*m, k, v);
    }
  }
  for (const auto& [version, generator] : s.generators) {
    v1::GeneratorVersionSchema* schema = m->add_version_schemas();
    schema->set_version(version);
    add_generator_schema(*generator, schema);
  }
  if (s.generator) {
    add_generator_schema(*s.generator, m);
    for (const auto& [k, v] : s.generator->provenance()) {
      (*m->mutable_provenance())[k] = v;
      // The evaluation `motion-lab publish generator` stored (eval_fid_test, eval_real_accuracy, ...).
      if (k.rfind("eval_", 0) == 0) add_metric(*m, k.substr(5), v);
    }
  }
}

}  // namespace

grpc::Status MotionServiceImpl::ListModels(grpc::ServerContext* context, const v1::ListModelsRequest*,
                                           v1::ListModelsResponse* response) {
  return handle("ListModels", "unary", context, [&] {
    for (const ModelStatus& s : models_->list()) fill_model_info(s, response->add_models());
    return grpc::Status::OK;
  });
}

grpc::Status MotionServiceImpl::ReloadModels(grpc::ServerContext* context, const v1::ReloadModelsRequest*,
                                             v1::ReloadModelsResponse* response) {
  return handle("ReloadModels", "unary", context, [&] {
    require_token(context);
    for (const ReloadOutcome& o : models_->reload()) {
      v1::ModelReload* r = response->add_models();
      r->set_name(o.name);
      r->set_previous_version(o.previous_version);
      r->set_version(o.version);
      r->set_ok(o.ok);
      r->set_error(o.error);
      if (!o.ok) spdlog::warn("model {}: {} (still serving version {})", o.name, o.error, o.version);
    }
    return grpc::Status::OK;
  });
}

namespace {

// A serve or unserve entry: a version on disk.
void check_listed_version(int64_t v, const std::vector<int64_t>& on_disk, const std::string& field) {
  if (v < 1) throw invalid_argument(field + ": " + std::to_string(v) + " is not a version number (>= 1)");
  if (!std::binary_search(on_disk.begin(), on_disk.end(), v)) {
    std::vector<std::string> listed;
    for (int64_t d : on_disk) listed.push_back(std::to_string(d));
    throw invalid_argument(field + ": version " + std::to_string(v) + " is not on disk (versions " +
                           join_list(listed, ", ") + ")");
  }
}

// Applies the request's changes to a model's version configuration (see the proto).
void apply_version_changes(const v1::UpdateModelVersionsRequest& request, const std::vector<int64_t>& on_disk,
                           VersionConfig& config) {
  constexpr std::size_t kMaxPolicyBytes = 256;
  if (request.policy().size() > kMaxPolicyBytes) {
    throw invalid_argument("policy: " + std::to_string(request.policy().size()) + " bytes exceed the limit of " +
                           std::to_string(kMaxPolicyBytes));
  }
  if (request.policy() == "default") {
    config.policy.reset();
  } else if (!request.policy().empty()) {
    try {
      config.policy = VersionPolicy::parse(request.policy());
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(e.what());  // bounded above; control characters escaped with the status
    }
  }
  for (const auto& [label, version] : request.set_labels()) {
    try {
      check_label_name(label);
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(std::string("set_labels.") + e.what());
    }
    if (version < 0) throw invalid_argument("set_labels[" + label + "]: version must be >= 0 (0 removes)");
    if (version == 0)
      config.labels.erase(label);
    else
      config.labels[label] = version;
  }
  for (int i = 0; i < request.serve_size(); ++i)
    check_listed_version(request.serve(i), on_disk, "serve[" + std::to_string(i) + "]");
  for (int i = 0; i < request.unserve_size(); ++i)
    check_listed_version(request.unserve(i), on_disk, "unserve[" + std::to_string(i) + "]");
  auto& unserved = config.unserved;
  for (int64_t v : request.serve()) unserved.erase(std::remove(unserved.begin(), unserved.end(), v), unserved.end());
  for (int64_t v : request.unserve()) {
    if (std::find(unserved.begin(), unserved.end(), v) == unserved.end()) unserved.push_back(v);
  }
  std::sort(unserved.begin(), unserved.end());
}

}  // namespace

grpc::Status MotionServiceImpl::UpdateModelVersions(grpc::ServerContext* context,
                                                    const v1::UpdateModelVersionsRequest* request,
                                                    v1::UpdateModelVersionsResponse* response) {
  return handle("UpdateModelVersions", "unary", context, [&] {
    require_token(context);
    if (request->model().empty()) throw invalid_argument("model: a model name is required");
    ModelStatus status;
    try {
      status =
          models_->update_config(request->model(), [&](VersionConfig& config, const std::vector<int64_t>& on_disk) {
            apply_version_changes(*request, on_disk, config);
          });
    } catch (const std::out_of_range& e) {
      throw RequestError(grpc::StatusCode::NOT_FOUND, e.what());
    } catch (const NothingToServe& e) {
      throw RequestError(grpc::StatusCode::FAILED_PRECONDITION, e.what());
    } catch (const AtomicWriteError& e) {
      throw RequestError(grpc::StatusCode::FAILED_PRECONDITION,
                         std::string(e.what()) +
                             " (is the model root read-only here? change versions where the "
                             "repository is writable, then reload)");
    } catch (const RequestError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(e.what());
    }
    spdlog::warn("model {}: versions changed by UpdateModelVersions ({}): policy {}, default version {}, serving [{}]",
                 status.name, client_text(request->ShortDebugString(), 512), status.policy, status.version,
                 fmt::join(status.state.serving, ", "));
    fill_model_info(status, response->mutable_model());
    return grpc::Status::OK;
  });
}

}  // namespace motion::server
