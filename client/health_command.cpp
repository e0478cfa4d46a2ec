// motionctl health: the standard gRPC health check; exit 10 unless SERVING.
#include <iostream>
#include <memory>
#include <string>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace motion::client {
namespace {

namespace health = grpc::health::v1;

int check_health(const Connection& connection, const std::string& service) {
  auto stub = health::Health::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  health::HealthCheckRequest request;
  request.set_service(service);
  health::HealthCheckResponse response;
  const grpc::Status s = stub->Check(&ctx, request, &response);
  if (!s.ok()) return report(s);
  std::cout << health::HealthCheckResponse::ServingStatus_Name(response.status()) << "\n";
  return response.status() == health::HealthCheckResponse::SERVING ? kOk : kNotServing;
}

}  // namespace

void add_health_command(CLI::App& app, const Connection& connection, int& result) {
  auto service = std::make_shared<std::string>();
  auto* command = app.add_subcommand("health", "gRPC health check (exit 10 unless SERVING)");
  command->add_option("--service", *service, "service name (default: the server as a whole)");
  command->callback([service, &connection, &result] { result = check_health(connection, *service); });
}

}  // namespace motion::client
