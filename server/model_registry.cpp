#include "server/model_registry.h"

#include <algorithm>
#include <filesystem>

#include "core/io/model_repository.h"

namespace motion::server {
namespace fs = std::filesystem;

ModelRegistry::ModelRegistry(std::string root) : root_(std::move(root)) {}

std::vector<ReloadOutcome> ModelRegistry::reload() {
  std::lock_guard reload_lock(reload_mutex_);
  std::vector<ReloadOutcome> outcomes;
  std::vector<std::tuple<std::string, int64_t, int64_t>> changes;
  std::error_code ec;
  std::vector<std::string> names;
  if (!root_.empty() && fs::is_directory(root_, ec)) {
    for (const auto& entry : fs::directory_iterator(root_, ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory(ec) && !name.empty() && name[0] != '.') names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());

  std::map<std::string, Entry> current;
  {
    std::lock_guard lock(mutex_);
    current = entries_;
  }
  std::map<std::string, Entry> next;
  for (const std::string& name : names) {
    const std::string dir = (fs::path(root_) / name).string();
    Entry entry = current.count(name) ? current[name] : Entry{};
    entry.versions = model_versions(dir);
    if (entry.versions.empty()) continue;  // not a model folder
    const int64_t latest = entry.versions.back();
    ReloadOutcome outcome;
    outcome.name = name;
    outcome.previous_version = entry.served_version();
    outcome.version = outcome.previous_version;
    if (outcome.previous_version == latest) {
      entry.error.clear();
      next[name] = entry;
      outcomes.push_back(outcome);
      continue;
    }
    const std::string path = (fs::path(dir) / std::to_string(latest) / kModelFileName).string();
    std::string kind;
    try {
      const Checkpoint checkpoint = load_checkpoint(path);
      const auto found = checkpoint.metadata.find("model.kind");
      kind = found == checkpoint.metadata.end() ? "" : found->second;
      if (kind == "classifier") {
        auto served = std::make_shared<ServedClassifier>();
        served->name = name;
        served->version = latest;
        served->path = path;
        served->model = std::make_shared<const ClassifierModel>(ClassifierModel::from_checkpoint(checkpoint, path));
        entry.classifier = std::move(served);
        entry.generator.reset();
      } else if (kind == "generator") {
        auto model = std::make_shared<const GeneratorModel>(GeneratorModel::from_checkpoint(checkpoint, path));
        entry.generator = make_generator_backend(name, latest, std::move(model));
        entry.classifier.reset();
      } else {
        // Other kinds are listed only; a served older version keeps serving.
        entry.error =
            "version " + std::to_string(latest) + " holds a '" + kind + "' model, not one the server can serve";
        if (entry.served_version() == 0) entry.kind = kind;
        next[name] = entry;
        continue;
      }
      entry.kind = kind;
      entry.error.clear();
      outcome.version = latest;
      changes.emplace_back(name, outcome.previous_version, latest);
    } catch (const std::exception& e) {
      entry.error = "version " + std::to_string(latest) + " failed to load: " + e.what();
      if (entry.classifier)
        entry.kind = "classifier";
      else if (entry.generator)
        entry.kind = "generator";
      else
        entry.kind = kind;
      outcome.ok = false;
      outcome.error = entry.error;
    }
    next[name] = entry;
    outcomes.push_back(outcome);
  }
  for (const auto& [name, entry] : current) {
    if (!next.count(name) && entry.served_version() > 0) changes.emplace_back(name, entry.served_version(), 0);
  }
  {
    std::lock_guard lock(mutex_);
    entries_ = std::move(next);
  }
  if (on_version_change) {
    for (const auto& [name, from, to] : changes) on_version_change(name, from, to);
  }
  return outcomes;
}

std::shared_ptr<const ServedClassifier> ModelRegistry::classifier(Task task) const {
  std::lock_guard lock(mutex_);
  const auto preferred = entries_.find("classifier-" + to_string(task));
  if (preferred != entries_.end() && preferred->second.classifier &&
      preferred->second.classifier->model->task() == task) {
    return preferred->second.classifier;
  }
  for (const auto& [name, entry] : entries_) {
    if (entry.classifier && entry.classifier->model->task() == task) return entry.classifier;
  }
  return nullptr;
}

std::shared_ptr<const GeneratorBackend> ModelRegistry::generator() const { return generator(""); }

std::shared_ptr<const GeneratorBackend> ModelRegistry::generator(const std::string& name) const {
  std::lock_guard lock(mutex_);
  return generator_locked(name);
}

std::shared_ptr<const GeneratorBackend> ModelRegistry::generator_locked(const std::string& name) const {
  if (name.empty()) {
    if (generator_) return generator_;
    const auto preferred = entries_.find("generator");
    if (preferred != entries_.end() && preferred->second.generator) return preferred->second.generator;
    for (const auto& [n, entry] : entries_)
      if (entry.generator) return entry.generator;
    return nullptr;
  }
  if (generator_ && generator_->name() == name) return generator_;
  const auto it = entries_.find(name);
  return it != entries_.end() ? it->second.generator : nullptr;
}

void ModelRegistry::set_generator(std::shared_ptr<const GeneratorBackend> generator) {
  int64_t from = 0, to = 0;
  std::string name;
  {
    std::lock_guard lock(mutex_);
    if (generator_) from = generator_->version(), name = generator_->name();
    generator_ = std::move(generator);
    if (generator_) to = generator_->version(), name = generator_->name();
  }
  if (on_version_change && !name.empty()) on_version_change(name, from, to);
}

void ModelRegistry::install(const std::string& name, int64_t version, const std::string& path,
                            std::shared_ptr<const ClassifierModel> model) {
  auto served = std::make_shared<ServedClassifier>();
  served->name = name;
  served->version = version;
  served->path = path;
  served->model = std::move(model);
  int64_t from = 0;
  {
    std::lock_guard lock(mutex_);
    Entry& entry = entries_[name];
    from = entry.served_version();
    entry.kind = "classifier";
    entry.classifier = std::move(served);
    entry.generator.reset();
    entry.error.clear();
    if (std::find(entry.versions.begin(), entry.versions.end(), version) == entry.versions.end()) {
      entry.versions.push_back(version);
      std::sort(entry.versions.begin(), entry.versions.end());
    }
  }
  if (on_version_change) on_version_change(name, from, version);
}

std::vector<ModelStatus> ModelRegistry::list() const {
  std::lock_guard lock(mutex_);
  std::vector<ModelStatus> out;
  for (const auto& [name, entry] : entries_) {
    ModelStatus s;
    s.name = name;
    s.kind = entry.kind;
    s.version = entry.served_version();
    s.versions = entry.versions;
    s.error = entry.error;
    s.classifier = entry.classifier;
    s.generator = entry.generator;
    out.push_back(std::move(s));
  }
  if (generator_) {
    ModelStatus s;
    s.name = generator_->name();
    s.kind = "generator";
    s.version = generator_->version();
    s.versions = {s.version};
    s.generator = generator_;
    out.push_back(std::move(s));
  }
  return out;
}

bool ModelRegistry::ready() const {
  std::lock_guard lock(mutex_);
  if (generator_) return true;
  for (const auto& [name, entry] : entries_)
    if (entry.classifier || entry.generator) return true;
  return false;
}

}  // namespace motion::server
