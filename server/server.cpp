#include "server/server.h"

#include "server/http_gateway.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <spdlog/fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace motion::server {

MotionServer::MotionServer(ServerOptions options)
    : options_(std::move(options)),
      metrics_(std::make_shared<ServerMetrics>()),
      models_(std::make_shared<ModelRegistry>(options_.service.model_root, options_.versions)) {
  models_->on_change = [this](const std::string& name, const ServingState& before, const ServingState& after) {
    metrics_->model_versions(name, before.serving, after.serving, before.failed, after.failed);
    spdlog::info("model {}: default version {} (was {}), serving versions [{}] (were [{}])", name,
                 after.default_version, before.default_version, fmt::join(after.serving, ", "),
                 fmt::join(before.serving, ", "));
    update_health();
  };
  for (const std::string& path : models_->remove_abandoned_staging())
    spdlog::warn("removed '{}', the staging folder of a publish that did not finish", path);
  reload();
  options_.service.limits.max_message_bytes = static_cast<uint64_t>(options_.max_message_bytes);
  service_ = std::make_unique<MotionServiceImpl>(options_.service, models_, metrics_);
}

MotionServer::~MotionServer() {
  if (server_) shutdown(std::chrono::milliseconds(0));
}

std::vector<ReloadOutcome> MotionServer::reload() {
  std::vector<ReloadOutcome> outcomes = models_->reload();
  for (const auto& o : outcomes) {
    if (!o.ok) spdlog::error("model {}: {} (serving version {})", o.name, o.error, o.version);
  }
  if (!models_->ready()) spdlog::warn("no model loaded from '{}': health is NOT_SERVING", options_.service.model_root);
  update_health();
  return outcomes;
}

void MotionServer::update_health() {
  if (!server_) return;
  grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService();
  if (!health) return;
  const bool ready = models_->ready();
  health->SetServingStatus(ready);
  health->SetServingStatus(v1::MotionService::service_full_name(), ready);
}

void MotionServer::start() {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (!options_.tls_cert_pem.empty() || !options_.tls_key_pem.empty()) {
    if (options_.tls_cert_pem.empty() || options_.tls_key_pem.empty()) {
      throw std::runtime_error("TLS needs both a certificate and a key");
    }
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({options_.tls_key_pem, options_.tls_cert_pem});
    credentials = grpc::SslServerCredentials(ssl);
  } else {
    credentials = grpc::InsecureServerCredentials();
  }
  if (!options_.listen.empty()) builder.AddListeningPort(options_.listen, credentials, &port_);
  // gRPC sets SO_REUSEPORT by default, which lets a second motiond bind the same port and
  // take half its connections; without it the second one gets "cannot listen".
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(options_.max_message_bytes);
  builder.SetMaxSendMessageSize(options_.max_message_bytes);
  // Bounded threads: the sync server refuses calls beyond this with RESOURCE_EXHAUSTED.
  const int max_threads = static_cast<int>(options_.service.max_in_flight) + 8;
  grpc::ResourceQuota quota("motiond");
  quota.SetMaxThreads(max_threads);
  builder.SetResourceQuota(quota);
  const auto ms = [](int64_t v) { return static_cast<int>(std::clamp<int64_t>(v, 0, INT32_MAX)); };
  if (options_.max_connection_age_ms > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, ms(options_.max_connection_age_ms));
  }
  if (options_.max_connection_idle_ms > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, ms(options_.max_connection_idle_ms));
  }
  if (options_.keepalive_time_ms > 0) {
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, ms(options_.keepalive_time_ms));
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, ms(options_.keepalive_timeout_ms));
  }
  if (options_.max_concurrent_streams > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, options_.max_concurrent_streams);
  }
  // The sync server's thread manager ends a worker that finds more than MAX_POLLERS
  // threads polling and starts one when fewer than MIN_POLLERS are left, so with the
  // defaults (1, 2) a steady load of a few concurrent calls creates and ends a thread
  // per call (clone, a fresh stack and malloc arena, page faults). Let every thread the
  // quota allows stay polling instead (MIN_POLLERS keeps its default of 1).
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, max_threads);
  builder.RegisterService(service_.get());
  server_ = builder.BuildAndStart();
  if (!server_ || (!options_.listen.empty() && port_ == 0)) {
    server_.reset();
    throw std::runtime_error("cannot listen on '" + options_.listen + "'");
  }
  update_health();
  if (!options_.metrics_listen.empty()) start_metrics_endpoint();
  if (!options_.http_listen.empty()) start_http_gateway();
  const auto where = [](const std::string& listen, int port) {
    return listen.empty() ? std::string("off") : listen + " (port " + std::to_string(port) + ")";
  };
  spdlog::info("motiond listening on {} (port {}){}, metrics {}, http {}, model root '{}'", options_.listen, port_,
               options_.tls_cert_pem.empty() ? "" : " with TLS", where(options_.metrics_listen, metrics_port_),
               where(options_.http_listen, http_port_), options_.service.model_root);
}

namespace {

// An endpoint with its routes, started; throws std::runtime_error naming what it serves.
std::unique_ptr<HttpEndpoint> started_endpoint(const HttpEndpointOptions& options, const std::string& what,
                                               const std::function<void(HttpEndpoint&)>& add_routes) {
  auto endpoint = std::make_unique<HttpEndpoint>(options);
  add_routes(*endpoint);
  try {
    endpoint->start();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot serve " + what + " on '" + options.listen + "': " + e.what());
  }
  return endpoint;
}

}  // namespace

// GET /metrics in the Prometheus text format; every other request is answered by the endpoint (404, 405, ...).
void MotionServer::start_metrics_endpoint() {
  HttpEndpointOptions o;
  o.listen = options_.metrics_listen;
  o.threads = options_.metrics_threads;
  o.request_timeout_ms = options_.metrics_request_timeout_ms;
  o.max_body_bytes = 64 << 10;
  metrics_endpoint_ = started_endpoint(o, "metrics", [metrics = metrics_](HttpEndpoint& endpoint) {
    endpoint.route("GET", "/metrics", [metrics](const HttpRequest&) {
      HttpResponse r;
      r.content_type = "text/plain; version=0.0.4; charset=utf-8";
      r.body = metrics->serialize();
      return r;
    });
  });
  metrics_port_ = metrics_endpoint_->port();
}

void MotionServer::start_http_gateway() {
  HttpEndpointOptions o;
  o.listen = options_.http_listen;
  o.threads = options_.http_threads;
  o.request_timeout_ms = options_.http_request_timeout_ms;
  o.max_body_bytes = std::size_t{4} * static_cast<std::size_t>(options_.max_message_bytes);
  HttpGateway gateway(in_process_channel(), metrics_);
  http_endpoint_ = started_endpoint(o, "HTTP", [&gateway](HttpEndpoint& endpoint) { gateway.add_routes(endpoint); });
  http_port_ = http_endpoint_->port();
}

std::shared_ptr<grpc::Channel> MotionServer::in_process_channel() {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options_.max_message_bytes);
  args.SetMaxSendMessageSize(options_.max_message_bytes);
  return server_->InProcessChannel(args);
}

void MotionServer::shutdown(std::chrono::milliseconds grace) {
  if (!server_) return;
  spdlog::info("shutting down: draining in-flight requests for up to {} ms", grace.count());
  if (grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService()) health->Shutdown();
  const auto deadline = std::chrono::steady_clock::now() + grace;
  if (http_endpoint_) http_endpoint_->stop();  // its requests in flight finish over the still-serving channel
  service_->begin_shutdown();
  // Open streams have been told to end: let them send their last events and status
  // before the transports close (within the grace).
  while (service_->open_streams() > 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  server_->Shutdown(std::chrono::system_clock::now() +
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  server_->Wait();
  server_.reset();
  metrics_endpoint_.reset();
  http_endpoint_.reset();
  spdlog::info("motiond stopped");
}

}  // namespace motion::server
