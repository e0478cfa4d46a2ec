// motionctl watch: a recording replayed as a live ClassifyStream, or frames
// read from standard input (--follow), with the server's carry events printed
// as they arrive; --streams N replays N concurrent streams (a load test of
// real-time streaming).
#pragma once

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>

namespace motion::client {

struct WatchHooks {
  std::function<std::shared_ptr<grpc::Channel>(int index)> channel;  // a channel of its own per index
  std::function<void(grpc::ClientContext&)> prepare;                 // token and deadline
  std::function<int(const grpc::Status&)> report;                    // prints a failure, gives the exit code
};

void add_watch_command(CLI::App& app, WatchHooks hooks, int& result);

}  // namespace motion::client
