// The served models, loaded from a TF Serving style repository:
//   <model root>/<model name>/<version>/model.ckpt
// Every folder whose latest version holds a classifier checkpoint
// (model.kind = classifier) is loaded; the classifiers are named
// classifier-weight, classifier-balance and classifier-strategy by
// convention, and a task is served by the folder classifier-<task> when it
// exists, else by the first folder (by name) holding a model of that task.
// Folders whose latest version holds a generator (model.kind = generator,
// e.g. generator-cond) are loaded as GeneratorModel and served through
// make_generator_backend, under the same reload rules. Generate without a
// model name uses the generator plugged in with set_generator if any, else
// the folder "generator" if it serves, else the first serving generator
// folder by name.
//
// Models are immutable and held by shared_ptr: a request takes a snapshot
// and finishes on it even when a reload or a publish swaps in a new version.
// A version that fails to load leaves the previous one serving; the error
// is kept for ListModels and returned by reload().
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "server/generator_backend.h"

namespace motion::server {

struct ServedClassifier {
  std::string name;
  int64_t version = 0;
  std::string path;
  std::shared_ptr<const ClassifierModel> model;
};

struct ModelStatus {
  std::string name;
  std::string kind;  // classifier | generator | "" (unreadable)
  int64_t version = 0;
  std::vector<int64_t> versions;
  std::string error;
  std::shared_ptr<const ServedClassifier> classifier;
  std::shared_ptr<const GeneratorBackend> generator;
};

struct ReloadOutcome {
  std::string name;
  int64_t previous_version = 0;
  int64_t version = 0;
  bool ok = true;
  std::string error;
};

class ModelRegistry {
 public:
  explicit ModelRegistry(std::string root);

  const std::string& root() const { return root_; }

  // Rescans the root; loads new versions; keeps the old version of a model
  // whose newest version fails. Serialised (one reload at a time).
  std::vector<ReloadOutcome> reload();

  // The classifier serving `task`, or null.
  std::shared_ptr<const ServedClassifier> classifier(Task task) const;
  // The default generator (see above), or null.
  std::shared_ptr<const GeneratorBackend> generator() const;
  // The generator named `name` (empty: the default), or null.
  std::shared_ptr<const GeneratorBackend> generator(const std::string& name) const;
  // Plugs in a generator outside the model root (null removes it).
  void set_generator(std::shared_ptr<const GeneratorBackend> generator);

  // Installs a freshly published classifier version (after publish_model_version).
  void install(const std::string& name, int64_t version, const std::string& path,
               std::shared_ptr<const ClassifierModel> model);

  std::vector<ModelStatus> list() const;
  bool ready() const;  // at least one model is serving

  // Called (outside the lock) after the served set changed: (name, old version, new version).
  std::function<void(const std::string&, int64_t, int64_t)> on_version_change;

 private:
  struct Entry {
    std::string kind;
    std::shared_ptr<const ServedClassifier> classifier;
    std::shared_ptr<const GeneratorBackend> generator;
    int64_t served_version() const { return classifier ? classifier->version : generator ? generator->version() : 0; }
    std::vector<int64_t> versions;
    std::string error;
  };

  std::string root_;
  std::mutex reload_mutex_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::shared_ptr<const GeneratorBackend> generator_;

  std::shared_ptr<const GeneratorBackend> generator_locked(const std::string& name) const;
};

}  // namespace motion::server
