// The served models, loaded from a TF Serving style repository:
//   <model root>/<model name>/<version>/model.ckpt
//   <model root>/<model name>/versions.json   (core/io/version_policy.h)
// Every folder with versions is a model. Which versions serve follows the
// folder's version policy (versions.json, else the server's default policy,
// "latest" unless --version-policy says otherwise), plus every version a
// label names; versions are tried newest first, so under latest:N a version
// that fails to load is replaced by the next older one that loads (at start
// as at a reload), and the failure is kept for ListModels and metrics. When
// nothing in the policy loads, what served before keeps serving.
//
// A request without a version gets the model's default version: the one
// labelled with the default label (--default-label, "stable") when it
// serves, else the newest version the policy serves. A request may name a
// version or a label; one that does not serve is VersionNotServing.
//
// Classifier folders (model.kind = classifier) are named
// classifier-weight, classifier-balance and classifier-strategy by
// convention; a task is served by the folder classifier-<task> when it
// exists, else by the first folder (by name) serving a model of that task.
// A model trained on a tracker's point set (its preprocessing.point_set)
// serves that set only, from classifier-<task>-<set> (classifier-balance-
// kinect-v2) by convention; a set without a model of its own is served by the
// markers' model, through the set's virtual markers.
// Generator folders (model.kind = generator) serve through
// make_generator_backend. Generate without a model name uses the generator
// plugged in with set_generator if any, else the folder "generator", else
// the first serving generator folder by name.
//
// Models are immutable and held by shared_ptr: a request takes a snapshot
// and finishes on it even when a reload or a publish swaps in a new version.
// Reloads, publishes and version-configuration changes are serialised.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/io/version_policy.h"
#include "server/generator_backend.h"

namespace motion::server {

struct ServedClassifier {
  std::string name;
  int64_t version = 0;
  std::string path;
  std::shared_ptr<const ClassifierModel> model;
};

// A version number or a label (both empty: the default version).
struct VersionSelector {
  int64_t version = 0;
  std::string label;
  bool empty() const { return version == 0 && label.empty(); }
};

// A request named a version or label that does not serve; the message
// names the model, what was asked and the serving versions and labels.
class VersionNotServing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A configuration change would leave a model with no version to serve.
class NothingToServe : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What serves (for metrics and logs).
struct ServingState {
  int64_t default_version = 0;
  std::vector<int64_t> serving;  // ascending
  std::vector<int64_t> failed;   // versions that failed to load, ascending
  bool operator==(const ServingState&) const = default;
};

struct ModelStatus {
  std::string name;
  std::string kind;               // classifier | generator | "" (unreadable)
  int64_t version = 0;            // the default version
  std::vector<int64_t> versions;  // on disk
  std::string error;              // load and configuration errors, if any
  std::string policy;             // the policy in force, e.g. "latest"
  bool policy_from_file = false;  // from versions.json (else the server's default)
  VersionConfig config;
  ServingState state;
  std::map<int64_t, std::string> failed;  // version -> load error
  std::map<int64_t, std::shared_ptr<const ServedClassifier>> classifiers;
  std::map<int64_t, std::shared_ptr<const GeneratorBackend>> generators;
  std::shared_ptr<const ServedClassifier> classifier;  // the default version's
  std::shared_ptr<const GeneratorBackend> generator;
  bool default_generator = false;  // a Generate request without a model name reaches this one
};

struct ReloadOutcome {
  std::string name;
  int64_t previous_version = 0;
  int64_t version = 0;  // the default version after the reload
  bool ok = true;       // every version the policy tried loaded
  std::string error;
};

struct RegistryOptions {
  VersionPolicy default_policy;          // for folders without a policy in versions.json
  std::string default_label = "stable";  // the version requests without one get, when it serves
};

class ModelRegistry {
 public:
  explicit ModelRegistry(std::string root, RegistryOptions options = {});

  const std::string& root() const { return root_; }
  const RegistryOptions& options() const { return options_; }

  // Rescans the root and applies each folder's policy (see above).
  std::vector<ReloadOutcome> reload();
  // Removes the staging folders publishes left behind (at start, before serving).
  std::vector<std::string> remove_abandoned_staging();

  // The classifier serving `task` for input of `point_set` (the version
  // `selector` asks for), or null when no model serves the task. Throws
  // VersionNotServing.
  std::shared_ptr<const ServedClassifier> classifier(Task task, const VersionSelector& selector = {},
                                                     PointSet point_set = PointSet::kMarkers) const;
  // The generator named `name` (empty: the default generator), or null. Throws VersionNotServing.
  std::shared_ptr<const GeneratorBackend> generator(const std::string& name = "",
                                                    const VersionSelector& selector = {}) const;
  // The batching settings of model `name`'s versions.json (each absent: the server's default).
  BatchingConfig batching(const std::string& name) const;
  // Plugs in a generator outside the model root (null removes it).
  void set_generator(std::shared_ptr<const GeneratorBackend> generator);

  // Runs `publish` (which writes a new version of model `name` into the
  // repository and returns its number) with the default classifier serving
  // that model now (null: none), then reloads the model; serialised with
  // reloads and configuration changes.
  int64_t publish(const std::string& name,
                  const std::function<int64_t(std::shared_ptr<const ServedClassifier> serving)>& publish);

  // Changes model `name`'s versions.json (durably) and applies it; `change`
  // gets the versions on disk (ascending). Throws std::out_of_range (no such
  // model), std::invalid_argument (a label or a policy naming a version that
  // is not on disk, a malformed file) or NothingToServe (the policy would
  // serve none of the versions on disk); the file is then left as it was.
  ModelStatus update_config(const std::string& name,
                            const std::function<void(VersionConfig&, const std::vector<int64_t>& on_disk)>& change);

  std::vector<ModelStatus> list() const;
  bool ready() const;  // at least one model is serving

  // Called (outside the lock) after what a model serves changed.
  std::function<void(const std::string& name, const ServingState& before, const ServingState& after)> on_change;
  // Tests only: runs inside reload() after the scan, before the result is installed.
  std::function<void()> during_reload_for_testing;

  struct Entry;  // one model folder's loaded state (model_registry.cpp)

 private:
  using Change = std::tuple<std::string, ServingState, ServingState>;

  Entry load_entry(const std::string& name, const Entry* current) const;
  ReloadOutcome reload_one_locked(const std::string& name, std::vector<Change>& changes);
  void notify(const std::vector<Change>& changes) const;
  std::shared_ptr<const GeneratorBackend> default_generator_locked() const;

  std::string root_;
  RegistryOptions options_;
  std::mutex reload_mutex_;  // held by reload, publish and update_config
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Entry>> entries_;
  std::shared_ptr<const GeneratorBackend> generator_;
};

}  // namespace motion::server
