// motionctl classify FILE...: one Classify call per trial file (Vicon CSV or
// C3D), so one unusable trial (e.g. without C7) does not hide the answers for
// the others; the exit code is that of the last failure.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/model_version_flags.h"
#include "client/point_set_flag.h"
#include "client/wire_sequence.h"
#include "core/mocap/formats/trial_file.h"
#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

namespace v1 = motion::v1;

struct ClassifyOptions {
  std::vector<std::string> files;
  std::vector<std::string> tasks;
  bool as_json = false;
  std::string point_set;  // Sequence.point_set; empty: markers
  ModelVersionFlags version;
};

void print_result(const std::string& file, const v1::SequenceResult& r, bool as_json) {
  if (as_json) {
    nlohmann::json j;
    j["file"] = file;
    for (const auto& t : r.results()) {
      nlohmann::json p;
      for (int c = 0; c < t.classes_size(); ++c) p[t.classes(c)] = t.probabilities(c);
      j["results"][t.task()] = {
          {"label", t.label()}, {"probabilities", p}, {"model", t.model_name()}, {"version", t.model_version()}};
    }
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << file << "\n";
  for (const auto& t : r.results()) {
    std::printf("  %-9s %-11s", t.task().c_str(), t.label().c_str());
    for (int c = 0; c < t.classes_size(); ++c) std::printf(" %s=%.3f", t.classes(c).c_str(), t.probabilities(c));
    std::printf("  (%s v%lld)\n", t.model_name().c_str(), static_cast<long long>(t.model_version()));
  }
}

// Classifies one file; gives its exit code.
int classify_file(v1::MotionService::Stub& stub, const Connection& connection, const ClassifyOptions& o,
                  const std::string& file) {
  v1::ClassifyRequest request;
  o.version.fill(*request.mutable_version());
  try {
    *request.add_sequences() = to_sequence(read_trial_file(file), o.point_set);
  } catch (const std::exception& e) {
    std::cerr << "motionctl: " << e.what() << "\n";
    return kLocalInput;
  }
  for (const auto& t : o.tasks) request.add_tasks(t);
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::ClassifyResponse response;
  const grpc::Status s = stub.Classify(&ctx, request, &response);
  if (!s.ok()) {
    std::cerr << file << ": ";
    return report(s);
  }
  for (const auto& r : response.results()) print_result(file, r, o.as_json);
  return kOk;
}

}  // namespace

void add_classify_command(CLI::App& app, const Connection& connection, int& result) {
  auto o = std::make_shared<ClassifyOptions>();
  auto* classify = app.add_subcommand("classify", "classify recorded carries (Vicon CSV or C3D)");
  classify->add_option("files", o->files, "trial files")->required();
  classify->add_option("--task", o->tasks, "weight, balance, strategy (default: all served)");
  classify->add_flag("--json", o->as_json, "one JSON object per file");
  add_point_set_option(*classify, o->point_set, "the files'");
  o->version.add_options(*classify);
  classify->callback([o, &connection, &result] {
    auto stub = v1::MotionService::NewStub(connection.channel());
    for (const auto& file : o->files) {
      const int rc = classify_file(*stub, connection, *o, file);
      if (rc != kOk) result = rc;
    }
  });
}

}  // namespace motion::client
