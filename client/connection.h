// How motionctl reaches motiond: address, per-call deadline, bearer token and
// TLS, from the global options every command shares.
#pragma once

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <mutex>
#include <string>

namespace motion::client {

// The gRPC service config of motionctl's channels: motion.v1.MotionService's
// calls that end UNAVAILABLE (a replica stopping or restarting behind a load
// balancer, a connection refused) are sent again, up to 5 attempts in all
// with exponential backoff from 50 ms to 1 s. Train is not retried (it starts
// a job); the health check is not either (it reports the state as it is).
const std::string& retry_service_config();

class Connection {
 public:
  // --addr, --deadline, --token, --token-file, --tls, --ca, --no-retry on the app.
  void add_options(CLI::App& app);

  // A channel to the server; index >= 0: a channel of its own (its own
  // connection), for concurrent streams and load-test workers. Its service
  // config (retry_service_config) retries calls that end UNAVAILABLE, unless
  // --no-retry.
  std::shared_ptr<grpc::Channel> channel(int index = -1) const;

  // The token (--token, or the first line of --token-file, read once: bench
  // calls this from every worker for every call); empty without one.
  std::string bearer() const;

  // Sets the call's deadline (override_s > 0: that many seconds, else
  // --deadline) and the token. A deadline is always set.
  void prepare(grpc::ClientContext& ctx, double override_s = 0) const;

  // Whether --deadline was given (train and watch have longer defaults).
  bool deadline_given() const;

 private:
  std::string addr_ = "localhost:50051";
  double deadline_s_ = 30;
  std::string token_, token_file_;
  bool tls_ = false;
  bool no_retry_ = false;
  std::string ca_file_;
  const CLI::Option* deadline_option_ = nullptr;
  mutable std::once_flag token_file_read_;
  mutable std::string token_from_file_;
};

}  // namespace motion::client
