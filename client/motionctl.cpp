// motionctl: the command line of the motion service.
//
//   motionctl [--addr HOST:PORT] [--deadline S] [--token T | --token-file F] [--tls [--ca F]] COMMAND
//     classify FILE...     Vicon CSV or C3D trials; prints label and probabilities per task
//     generate             --weight W --balance B [--size S] --seed N --count K [--rate HZ] [--truncation T]
//                          [--bowl-x M --bowl-y M --facing RAD] --out DIR --format csv|c3d|json|bvh|glb|skeleton
//                          [--fps HZ] [--in-place] [--height M]; one file per motion (bvh, glb, skeleton:
//                          the server's character animation, GenerateRequest.animation),
//                          DIR/motion_0000.<format> ...; JSON: {frame_rate_hz, frames, marker_names,
//                          positions (frame-major x,y,z in metres, as the wire), duration_s, labels,
//                          seed, index, model, version}
//     train                streaming training of a classifier or (--target generator) the generator, with a
//                          live progress bar (Ctrl-C cancels; a generator job's checkpoint resumes with
//                          --resume-job)
//     models | reload      the served models (policy, labels, serving versions); rescan the model root
//     models set-label MODEL LABEL VERSION   point a label at a version (VERSION 0 removes it)
//     models set-policy MODEL POLICY         latest, latest:N, specific:V[,V...] or default
//     models rollback MODEL [--to V] [--label L]   move the label (default: "stable" when the model
//                          has it) or else the policy back to V (default: the newest older version
//                          that loads and is not unserved); durable, needs the token
//     health               the standard gRPC health check
//     watch FILE | --follow   replay a recording (or stdin frames) as a live ClassifyStream and print the
//                          carries' events as they arrive
//     bench                N concurrent workers for a duration (closed loop, or open loop at --rate
//                          calls/s) on classify, generate or health: throughput, p50/p90/p99
//
// One file per command (client/<command>_command.cpp, registered from
// client/commands.h); exit codes in client/exit_codes.h.
#include <absl/synchronization/mutex.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "client/commands.h"
#include "client/connection.h"
#include "client/exit_codes.h"

int main(int argc, char** argv) {
  namespace client = motion::client;
  // gRPC's absl::Mutex checks every lock against a graph of lock orders when the library was built
  // without NDEBUG (Debian's is): a cost on every call (bench makes many) that finds nothing here.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  CLI::App app{"motionctl: the command line of the motion service (motiond)"};
  app.require_subcommand(1);
  client::Connection connection;
  connection.add_options(app);
  int result = client::kOk;
  client::add_classify_command(app, connection, result);
  client::add_generate_command(app, connection, result);
  client::add_train_command(app, connection, result);
  client::add_models_commands(app, connection, result);
  client::add_health_command(app, connection, result);
  client::add_bench_command(app, connection, result);
  client::add_watch_command(app, connection, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "motionctl: " << e.what() << "\n";
    return client::kLocalInput;
  }
  return result;
}
