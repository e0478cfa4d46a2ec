// HttpGateway: motiond's HTTP/JSON API (--http-listen). Each route decodes
// its body from protobuf's canonical JSON mapping into the RPC's request,
// calls the same MotionService through the server's in-process channel (so
// the limits, cost checks, token, queue, metrics and log line are those of
// the gRPC call, one home for each RPC's logic) and encodes the response as
// JSON. A gRPC status maps to an HTTP status as Google's API design guide
// maps them, with the body {"code": <HTTP status>, "status": "<gRPC code>",
// "message": "..."}.
//
//   POST /v1/classify                  Classify
//   POST /v1/classify:stream           ClassifyStream: {"chunks": [...]} -> {"events": [...]}
//   POST /v1/generate                  Generate
//   GET  /v1/models                    ListModels
//   POST /v1/models:reload             ReloadModels
//   PUT  /v1/models/{name}/versions    UpdateModelVersions (the body without `model`)
//   GET  /v1/health                    200 SERVING / 503 NOT_SERVING
//   GET  /v1/openapi.json              the OpenAPI 3 document of these routes
//   GET  /, /static/...                the browser playground (playground_assets.h), when built
//
// Train stays gRPC-only: it is a long server stream whose cancellation stops
// the job, which a plain HTTP response cannot carry.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "server/http_endpoint.h"
#include "server/metrics.h"

namespace motion::server {

// The HTTP status for a gRPC status code (Google's API design guide).
int http_status_for(grpc::StatusCode code);

class HttpGateway {
 public:
  // `channel` reaches the MotionService and the health service (the in-process channel).
  HttpGateway(std::shared_ptr<grpc::Channel> channel, std::shared_ptr<ServerMetrics> metrics);

  // Adds the routes above to `endpoint` (before it starts).
  void add_routes(HttpEndpoint& endpoint);

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace motion::server
