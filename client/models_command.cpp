// motionctl models: the served models (policy, labels, serving versions);
// models set-label / set-policy / rollback change which versions serve,
// durably; reload rescans the server's model root.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/model_listing.h"
#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

namespace v1 = motion::v1;

int list_models(const Connection& connection, bool as_json) {
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::ListModelsResponse response;
  const grpc::Status s = stub->ListModels(&ctx, v1::ListModelsRequest{}, &response);
  if (!s.ok()) return report(s);
  for (const auto& m : response.models()) std::cout << (as_json ? model_json(m).dump() : model_line(m)) << "\n";
  return kOk;
}

// Sends one UpdateModelVersions call and prints the model after it.
int update_versions(const Connection& connection, const v1::UpdateModelVersionsRequest& request) {
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::UpdateModelVersionsResponse response;
  const grpc::Status s = stub->UpdateModelVersions(&ctx, request, &response);
  if (!s.ok()) return report(s);
  std::cout << model_line(response.model()) << "\n";
  return kOk;
}

// rollback: the label (given, or "stable" when the model has it) moves to the
// target, else the policy becomes specific:target.
int rollback(const Connection& connection, const std::string& model, int64_t to, std::string label) {
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::ListModelsResponse models;
  const grpc::Status s = stub->ListModels(&ctx, v1::ListModelsRequest{}, &models);
  if (!s.ok()) return report(s);
  const auto it = std::find_if(models.models().begin(), models.models().end(),
                               [&](const v1::ModelInfo& m) { return m.name() == model; });
  if (it == models.models().end()) {
    std::cerr << "motionctl: no model named '" << model << "'\n";
    return kNotFound;
  }
  if (label.empty() && it->version_labels().count("stable")) label = "stable";
  const int64_t from = label.empty()                       ? it->version()
                       : it->version_labels().count(label) ? it->version_labels().at(label)
                                                           : it->version();
  if (to == 0) to = previous_version(*it, from);
  if (to == 0) {
    std::cerr << "motionctl: " << model << " has no version older than " << from << " to roll back to\n";
    return kFailedPrecondition;
  }
  v1::UpdateModelVersionsRequest request;
  request.set_model(model);
  if (label.empty()) {
    request.set_policy("specific:" + std::to_string(to));
  } else {
    (*request.mutable_set_labels())[label] = to;
  }
  const int rc = update_versions(connection, request);
  if (rc == kOk) {
    std::cerr << model << ": " << (label.empty() ? "policy" : "label " + label) << " moved from version " << from
              << " back to " << to << "\n";
  }
  return rc;
}

struct VersionOptions {
  std::string model, label, policy;
  int64_t version = 0;
};

void add_version_commands(CLI::App& models, const Connection& connection, int& result) {
  auto o = std::make_shared<VersionOptions>();
  auto* set_label = models.add_subcommand("set-label", "point a label at a version, durably (needs the token)");
  set_label->add_option("model", o->model, "model name")->required();
  set_label->add_option("label", o->label, "label, e.g. stable or canary")->required();
  set_label->add_option("version", o->version, "version (0 removes the label)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  set_label->callback([&connection, &result, o] {
    v1::UpdateModelVersionsRequest request;
    request.set_model(o->model);
    (*request.mutable_set_labels())[o->label] = o->version;
    result = update_versions(connection, request);
  });
  auto* set_policy = models.add_subcommand("set-policy", "set a model's version policy, durably (needs the token)");
  set_policy->add_option("model", o->model, "model name")->required();
  set_policy->add_option("policy", o->policy, "latest, latest:N, specific:V[,V...] or default")->required();
  set_policy->callback([&connection, &result, o] {
    v1::UpdateModelVersionsRequest request;
    request.set_model(o->model);
    request.set_policy(o->policy);
    result = update_versions(connection, request);
  });
  auto* back = models.add_subcommand("rollback", "serve an older version again, durably (needs the token)");
  back->add_option("model", o->model, "model name")->required();
  back->add_option("--to", o->version, "the version (default: the newest older one that loads)")
      ->check(CLI::PositiveNumber);
  back->add_option("--label", o->label, "the label to move (default: stable when the model has it, else the policy)");
  back->callback([&connection, &result, o] { result = rollback(connection, o->model, o->version, o->label); });
}

int reload(const Connection& connection) {
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  v1::ReloadModelsResponse response;
  const grpc::Status s = stub->ReloadModels(&ctx, v1::ReloadModelsRequest{}, &response);
  if (!s.ok()) return report(s);
  bool all_ok = true;
  for (const auto& m : response.models()) {
    std::printf("%-22s v%lld -> v%lld %s%s\n", m.name().c_str(), static_cast<long long>(m.previous_version()),
                static_cast<long long>(m.version()), m.ok() ? "ok" : "FAILED: ", m.error().c_str());
    all_ok = all_ok && m.ok();
  }
  return all_ok ? kOk : kFailedPrecondition;
}

}  // namespace

void add_models_commands(CLI::App& app, const Connection& connection, int& result) {
  auto as_json = std::make_shared<bool>(false);
  auto* models = app.add_subcommand("models", "list the served models");
  models->add_flag("--json", *as_json, "as JSON");
  models->callback([models, as_json, &connection, &result] {
    if (!models->get_subcommands().empty()) return;  // set-label, set-policy, rollback
    result = list_models(connection, *as_json);
  });
  add_version_commands(*models, connection, result);
  auto* reload_command = app.add_subcommand("reload", "rescan the server's model root (needs the token)");
  reload_command->callback([&connection, &result] { result = reload(connection); });
}

}  // namespace motion::client
