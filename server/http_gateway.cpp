#include "server/http_gateway.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <optional>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "motion/v1/motion.grpc.pb.h"
#include "server/client_text.h"
#include "server/openapi_document.h"
#include "server/playground_assets.h"
#include "server/proto_json.h"
#include "server/status_code_name.h"

namespace motion::server {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kDeadlineSeconds = 300;
// Events one POST /v1/classify:stream collects before it gives up (the answer is one message).
constexpr std::size_t kMaxStreamEventBytes = std::size_t{16} << 20;

HttpResponse json_reply(int status, std::string body) {
  HttpResponse r;
  r.status = status;
  r.content_type = "application/json";
  r.body = std::move(body);
  return r;
}

HttpResponse status_reply(const grpc::Status& s) {
  return http_error(http_status_for(s.error_code()), s.error_message(), status_code_enum_name(s.error_code()));
}

HttpResponse message_reply(const google::protobuf::Message& message) {
  return json_reply(200, to_canonical_json(message));
}

// The request's body into `message`; an error reply when it is not JSON of that message.
std::optional<HttpResponse> parse_body(const HttpRequest& http, google::protobuf::Message& message) {
  if (http.body.empty()) return std::nullopt;  // every field at its default
  const std::string type = http.header("content-type");
  if (type.rfind("application/json", 0) != 0) {
    return http_error(415, "content type " + (type.empty() ? std::string("(none)") : "'" + client_text(type) + "'") +
                               ": the body must be application/json");
  }
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(http.body, &message, options);
  if (!status.ok()) {
    const std::string why(status.message().data(), status.message().size());
    return status_reply(
        grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                     "body: not a " + message.GetDescriptor()->name() + " in JSON: " + client_text(why, 256)));
  }
  return std::nullopt;
}

// The call's metadata from the HTTP request: the bearer token and the request id.
void prepare(const HttpRequest& http, grpc::ClientContext& ctx) {
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(kDeadlineSeconds));
  for (const char* name : {"authorization", "x-request-id"}) {
    const std::string value = http.header(name);
    if (!value.empty()) ctx.AddMetadata(name, value);
  }
}

}  // namespace

int http_status_for(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return 200;
    case grpc::StatusCode::CANCELLED:
      return 499;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::OUT_OF_RANGE:
      return 400;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return 504;
    case grpc::StatusCode::NOT_FOUND:
      return 404;
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::ABORTED:
      return 409;
    case grpc::StatusCode::PERMISSION_DENIED:
      return 403;
    case grpc::StatusCode::UNAUTHENTICATED:
      return 401;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return 429;
    case grpc::StatusCode::UNIMPLEMENTED:
      return 501;
    case grpc::StatusCode::UNAVAILABLE:
      return 503;
    default:  // UNKNOWN, INTERNAL, DATA_LOSS
      return 500;
  }
}

struct HttpGateway::Impl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::MotionService::Stub> stub;
  std::unique_ptr<grpc::health::v1::Health::Stub> health;
  std::shared_ptr<ServerMetrics> metrics;

  // A unary RPC: JSON body -> Request -> call -> Response -> JSON.
  template <class Request, class Response, class Call>
  HttpResponse unary(const HttpRequest& http, Call call, const std::function<void(Request&)>& adjust = {}) {
    Request request;
    if (auto error = parse_body(http, request)) return *error;
    if (adjust) adjust(request);
    grpc::ClientContext ctx;
    prepare(http, ctx);
    Response response;
    const grpc::Status s = call(ctx, request, response);
    return s.ok() ? message_reply(response) : status_reply(s);
  }

  HttpResponse classify_stream(const HttpRequest& http);
  HttpResponse check_health();
};

HttpResponse HttpGateway::Impl::classify_stream(const HttpRequest& http) {
  v1::ClassifyStreamChunks chunks;
  if (auto error = parse_body(http, chunks)) return *error;
  grpc::ClientContext ctx;
  prepare(http, ctx);
  auto stream = stub->ClassifyStream(&ctx);
  v1::ClassifyStreamEvents events;
  bool too_large = false;
  std::thread reader([&] {
    std::size_t bytes = 0;
    v1::ClassifyStreamEvent e;
    while (stream->Read(&e)) {
      bytes += e.ByteSizeLong();
      if (bytes > kMaxStreamEventBytes) {
        too_large = true;
        ctx.TryCancel();
        break;
      }
      *events.add_events() = std::move(e);
    }
  });
  for (const auto& chunk : chunks.chunks())
    if (!stream->Write(chunk)) break;
  stream->WritesDone();
  reader.join();
  const grpc::Status s = stream->Finish();
  if (too_large) {
    return status_reply(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                     "the stream's events exceed " + std::to_string(kMaxStreamEventBytes) +
                                         " bytes, the limit of one answer; use gRPC ClassifyStream for long sessions"));
  }
  if (!s.ok()) return status_reply(s);
  return message_reply(events);
}

HttpResponse HttpGateway::Impl::check_health() {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status s = health->Check(&ctx, {}, &response);
  const bool serving = s.ok() && response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  return json_reply(serving ? 200 : 503, serving ? R"({"status":"SERVING"})" : R"({"status":"NOT_SERVING"})");
}

HttpGateway::HttpGateway(std::shared_ptr<grpc::Channel> channel, std::shared_ptr<ServerMetrics> metrics)
    : impl_(std::make_shared<Impl>()) {
  impl_->stub = v1::MotionService::NewStub(channel);
  impl_->health = grpc::health::v1::Health::NewStub(channel);
  impl_->channel = std::move(channel);
  impl_->metrics = std::move(metrics);
}

void HttpGateway::add_routes(HttpEndpoint& endpoint) {
  const std::shared_ptr<Impl> impl = impl_;
  // Every route counted and logged with its template (bounded label values).
  const auto add = [&](const std::string& method, const std::string& route,
                       std::function<HttpResponse(const HttpRequest&)> body) {
    endpoint.route(method, route, [impl, method, route, body = std::move(body)](const HttpRequest& http) {
      const auto t0 = Clock::now();
      HttpResponse r = body(http);
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      impl->metrics->http_request(method, route, r.status, seconds);
      spdlog::info("http method={} route={} status={} latency_ms={:.3f} peer={}", method, route, r.status,
                   seconds * 1e3, http.remote);
      return r;
    });
  };
  using v1::MotionService;
  add("POST", "/v1/classify", [impl](const HttpRequest& http) {
    return impl->unary<v1::ClassifyRequest, v1::ClassifyResponse>(
        http, [&](auto& ctx, auto& req, auto& res) { return impl->stub->Classify(&ctx, req, &res); });
  });
  add("POST", "/v1/classify:stream", [impl](const HttpRequest& http) { return impl->classify_stream(http); });
  add("POST", "/v1/generate", [impl](const HttpRequest& http) {
    return impl->unary<v1::GenerateRequest, v1::GenerateResponse>(
        http, [&](auto& ctx, auto& req, auto& res) { return impl->stub->Generate(&ctx, req, &res); });
  });
  add("GET", "/v1/models", [impl](const HttpRequest& http) {
    return impl->unary<v1::ListModelsRequest, v1::ListModelsResponse>(
        http, [&](auto& ctx, auto& req, auto& res) { return impl->stub->ListModels(&ctx, req, &res); });
  });
  add("POST", "/v1/models:reload", [impl](const HttpRequest& http) {
    return impl->unary<v1::ReloadModelsRequest, v1::ReloadModelsResponse>(
        http, [&](auto& ctx, auto& req, auto& res) { return impl->stub->ReloadModels(&ctx, req, &res); });
  });
  add("PUT", "/v1/models/{name}/versions", [impl](const HttpRequest& http) {
    const std::string name = http.parameters.at("name");
    return impl->unary<v1::UpdateModelVersionsRequest, v1::UpdateModelVersionsResponse>(
        http, [&](auto& ctx, auto& req, auto& res) { return impl->stub->UpdateModelVersions(&ctx, req, &res); },
        [&](v1::UpdateModelVersionsRequest& req) { req.set_model(name); });
  });
  add("GET", "/v1/health", [impl](const HttpRequest&) { return impl->check_health(); });
  add("GET", "/v1/openapi.json", [](const HttpRequest&) { return json_reply(200, openapi_document()); });
  for (const PlaygroundAsset& asset : playground_assets()) {
    endpoint.route("GET", std::string(asset.path), [asset](const HttpRequest&) {
      HttpResponse r;
      r.content_type = std::string(asset.content_type);
      r.body = std::string(asset.body);
      return r;
    });
  }
}

}  // namespace motion::server
