// motiond's server: the gRPC server with MotionService, the standard health
// service (SERVING once a model is loaded) and reflection, the Prometheus
// metrics endpoint (an HttpEndpoint serving GET /metrics), model loading and
// reload, and graceful shutdown.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "server/http_endpoint.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/motion_service.h"

namespace motion::server {

struct ServerOptions {
  std::string listen = "0.0.0.0:50051";  // HOST:PORT; port 0 picks a free one
  std::string metrics_listen;            // HOST:PORT; empty: no metrics endpoint
  std::string http_listen;               // HOST:PORT; empty: no HTTP/JSON API (http_gateway.h)
  ServiceOptions service;                // limits, roots, token
  RegistryOptions versions;              // default version policy and label
  int max_message_bytes = 16 << 20;
  std::string tls_cert_pem, tls_key_pem;  // both set: TLS
  // > 0: a connection gets GOAWAY after this long (gRPC adds +-10 % jitter), so
  // clients that balance over several replicas reconnect and find new ones.
  // Calls in flight on the old connection run to their end (no grace limit).
  int64_t max_connection_age_ms = 0;
  // Connection hygiene: the server pings a connection idle for keepalive_time_ms and
  // drops it when no answer comes within keepalive_timeout_ms (a vanished client);
  // a connection without calls for max_connection_idle_ms gets GOAWAY (0: never);
  // at most max_concurrent_streams calls at once per connection.
  int64_t keepalive_time_ms = 60000;
  int64_t keepalive_timeout_ms = 20000;
  int64_t max_connection_idle_ms = 300000;
  int max_concurrent_streams = 32;
  // The metrics endpoint: threads serving scrapes, and how long one connection may
  // take to send a request before it is closed (so idle connections cannot hold
  // every thread: each is freed within the timeout).
  int metrics_threads = 8;
  int metrics_request_timeout_ms = 5000;
  // The HTTP/JSON API: connections served at once and the request timeout (its bodies may be
  // up to 4 x max_message_bytes: JSON numbers take about three times their binary size).
  int http_threads = 8;
  int http_request_timeout_ms = 10000;
};

class MotionServer {
 public:
  // Loads the models (failures are logged and kept in ListModels).
  explicit MotionServer(ServerOptions options);
  ~MotionServer();

  // Binds and starts serving; throws std::runtime_error when it cannot bind.
  void start();
  int port() const { return port_; }                  // the bound gRPC port
  int metrics_port() const { return metrics_port_; }  // 0 without metrics
  int http_port() const { return http_port_; }        // 0 without the HTTP/JSON API
  std::shared_ptr<grpc::Channel> in_process_channel();

  // Reloads the model root (SIGHUP); returns the per-model outcomes.
  std::vector<ReloadOutcome> reload();
  // Stops accepting, cancels training, ends open ClassifyStreams (waiting for
  // them to send their status), waits up to `grace` in all for in-flight calls
  // (then cancels them), and returns when the server has stopped.
  void shutdown(std::chrono::milliseconds grace);

  ModelRegistry& models() { return *models_; }
  ServerMetrics& metrics() { return *metrics_; }
  MotionServiceImpl& service() { return *service_; }

 private:
  void update_health();
  void start_metrics_endpoint();
  void start_http_gateway();

  ServerOptions options_;
  std::shared_ptr<ServerMetrics> metrics_;
  std::shared_ptr<ModelRegistry> models_;
  std::unique_ptr<MotionServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<HttpEndpoint> metrics_endpoint_;
  std::unique_ptr<HttpEndpoint> http_endpoint_;
  int port_ = 0;
  int metrics_port_ = 0;
  int http_port_ = 0;
};

}  // namespace motion::server
