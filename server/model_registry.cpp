#include "server/model_registry.h"

#include <algorithm>
#include <filesystem>

#include "core/io/comma_list.h"
#include "core/io/model_repository.h"
#include "server/client_text.h"

namespace motion::server {
namespace fs = std::filesystem;

struct ModelRegistry::Entry {
  std::string kind;
  std::vector<int64_t> versions;  // on disk
  VersionConfig config;
  VersionPolicy policy;
  bool policy_from_file = false;
  std::map<int64_t, std::shared_ptr<const ServedClassifier>> classifiers;
  std::map<int64_t, std::shared_ptr<const GeneratorBackend>> generators;
  std::map<int64_t, std::string> failed;
  std::string config_error;
  int64_t default_version = 0;

  bool serves(int64_t v) const { return classifiers.count(v) || generators.count(v); }
  std::vector<int64_t> serving() const {
    std::vector<int64_t> out;
    for (const auto& [v, c] : classifiers) out.push_back(v);
    for (const auto& [v, g] : generators) out.push_back(v);
    std::sort(out.begin(), out.end());
    return out;
  }
  ServingState state() const {
    ServingState s{default_version, serving(), {}};
    for (const auto& [v, e] : failed) s.failed.push_back(v);
    return s;
  }
  std::string error() const {
    std::vector<std::string> parts;
    if (!config_error.empty()) parts.push_back(config_error);
    for (const auto& [v, e] : failed) parts.push_back(e);
    return join_list(parts, "; ");
  }
};

namespace {

std::string version_list(const std::vector<int64_t>& versions) {
  std::vector<std::string> items;
  for (int64_t v : versions) items.push_back(std::to_string(v));
  return items.empty() ? "none" : join_list(items, ", ");
}

// Why `policy` with `config` serves none of the versions on disk, or "" when it serves one.
std::string serves_nothing(const VersionPolicy& policy, const VersionConfig& config,
                           const std::vector<int64_t>& on_disk) {
  if (on_disk.empty() || !policy_candidates(policy, config, on_disk).empty()) return "";
  return "version policy " + policy.to_string() + " serves none of the versions on disk (" + version_list(on_disk) +
         "; unserved: " + version_list(config.unserved) + ")";
}

// Loads `version` of folder `dir` into `entry` (a classifier or a generator)
// or records why it cannot serve.
void load_version(const std::string& name, const std::string& dir, int64_t version, ModelRegistry::Entry& entry) {
  const std::string path = (fs::path(dir) / std::to_string(version) / kModelFileName).string();
  try {
    const Checkpoint checkpoint = load_checkpoint(path);
    const auto found = checkpoint.metadata.find("model.kind");
    const std::string kind = found == checkpoint.metadata.end() ? "" : found->second;
    if (kind == "classifier") {
      auto served = std::make_shared<ServedClassifier>();
      served->name = name;
      served->version = version;
      served->path = path;
      served->model = std::make_shared<const ClassifierModel>(ClassifierModel::from_checkpoint(checkpoint, path));
      entry.classifiers[version] = std::move(served);
    } else if (kind == "generator") {
      auto model = std::make_shared<const GeneratorModel>(GeneratorModel::from_checkpoint(checkpoint, path));
      entry.generators[version] = make_generator_backend(name, version, std::move(model));
    } else {
      entry.failed[version] =
          "version " + std::to_string(version) + " holds a '" + kind + "' model, not one the server can serve";
    }
    if (entry.kind.empty()) entry.kind = kind;
  } catch (const std::exception& e) {
    entry.failed[version] = "version " + std::to_string(version) + " failed to load: " + e.what();
  }
}

std::string labels_text(const VersionConfig& config) {
  std::vector<std::string> items;
  for (const auto& [label, v] : config.labels) items.push_back(label + "=" + std::to_string(v));
  return items.empty() ? "none" : join_list(items, ", ");
}

// The version of `entry` that `selector` names (the default version when empty).
int64_t resolve(const std::string& name, const ModelRegistry::Entry& entry, const VersionSelector& selector) {
  if (selector.empty()) return entry.default_version;
  int64_t v = selector.version;
  std::string asked = "version " + std::to_string(v);
  if (!selector.label.empty()) {
    asked = "label '" + selector.label + "'";
    const auto it = entry.config.labels.find(selector.label);
    v = it == entry.config.labels.end() ? 0 : it->second;
    if (v > 0) asked += " (version " + std::to_string(v) + ")";
  }
  if (v > 0 && entry.serves(v)) return v;
  throw VersionNotServing("model " + name + ": " + asked + " is not serving (serving versions " +
                          version_list(entry.serving()) + "; labels " + labels_text(entry.config) + ")");
}

// Takes version `v` over from `current` when it was loaded there.
bool reuse_version(const ModelRegistry::Entry* current, int64_t v, ModelRegistry::Entry& entry) {
  if (!current) return false;
  if (auto it = current->classifiers.find(v); it != current->classifiers.end()) {
    entry.classifiers[v] = it->second;
    return true;
  }
  if (auto it = current->generators.find(v); it != current->generators.end()) {
    entry.generators[v] = it->second;
    return true;
  }
  return false;
}

}  // namespace

ModelRegistry::ModelRegistry(std::string root, RegistryOptions options)
    : root_(std::move(root)), options_(std::move(options)) {}

ModelRegistry::Entry ModelRegistry::load_entry(const std::string& name, const Entry* current) const {
  const std::string dir = (fs::path(root_) / name).string();
  Entry e;
  e.versions = model_versions(dir);
  try {
    e.config = read_version_config(dir);
  } catch (const std::exception& error) {
    e.config_error = std::string(error.what()) + " (the previous configuration stays in force)";
    if (current) e.config = current->config;
  }
  e.policy_from_file = e.config.policy.has_value();
  e.policy = e.config.policy.value_or(options_.default_policy);
  if (const std::string why = serves_nothing(e.policy, e.config, e.versions); !why.empty()) {
    e.config_error += (e.config_error.empty() ? "" : "; ") + std::string("versions.json: ") + why;
  }
  const auto load = [&](int64_t v) {
    if (e.serves(v) || e.failed.count(v)) return;
    if (!reuse_version(current, v, e)) load_version(name, dir, v, e);
  };
  std::size_t from_policy = 0;
  int64_t newest_in_policy = 0;
  for (int64_t v : policy_candidates(e.policy, e.config, e.versions)) {
    if (from_policy >= policy_wanted(e.policy)) break;
    load(v);
    if (e.serves(v)) {
      ++from_policy;
      newest_in_policy = std::max(newest_in_policy, v);
    }
  }
  if (from_policy == 0 && current) {
    // Nothing in the policy loads: what served before keeps serving (if still on disk).
    for (int64_t v : current->serving()) {
      if (std::binary_search(e.versions.begin(), e.versions.end(), v) && reuse_version(current, v, e)) {
        newest_in_policy = std::max(newest_in_policy, v);
      }
    }
  }
  for (const auto& [label, v] : e.config.labels)
    if (std::binary_search(e.versions.begin(), e.versions.end(), v)) load(v);
  const auto label = e.config.labels.find(options_.default_label);
  e.default_version = label != e.config.labels.end() && e.serves(label->second) ? label->second : newest_in_policy;
  if (!e.classifiers.empty()) e.kind = "classifier";
  if (!e.generators.empty()) e.kind = "generator";
  if (e.kind.empty() && current) e.kind = current->kind;
  return e;
}

ReloadOutcome ModelRegistry::reload_one_locked(const std::string& name, std::vector<Change>& changes) {
  std::shared_ptr<const Entry> current;
  {
    std::lock_guard lock(mutex_);
    if (auto it = entries_.find(name); it != entries_.end()) current = it->second;
  }
  auto next = std::make_shared<const Entry>(load_entry(name, current.get()));
  ReloadOutcome outcome{name, current ? current->default_version : 0, next->default_version,
                        next->failed.empty() && next->config_error.empty(), next->error()};
  const ServingState before = current ? current->state() : ServingState{};
  if (!(before == next->state())) changes.emplace_back(name, before, next->state());
  std::lock_guard lock(mutex_);
  if (next->versions.empty())
    entries_.erase(name);
  else
    entries_[name] = std::move(next);
  return outcome;
}

std::vector<ReloadOutcome> ModelRegistry::reload() {
  std::lock_guard reload_lock(reload_mutex_);
  std::vector<std::string> names;
  std::error_code ec;
  if (!root_.empty() && fs::is_directory(root_, ec)) {
    for (const auto& entry : fs::directory_iterator(root_, ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory(ec) && !name.empty() && name[0] != '.') names.push_back(name);
    }
  }
  {
    std::lock_guard lock(mutex_);
    for (const auto& [name, entry] : entries_)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);  // removed folders
  }
  std::sort(names.begin(), names.end());
  std::vector<ReloadOutcome> outcomes;
  std::vector<Change> changes;
  if (during_reload_for_testing) during_reload_for_testing();
  for (const std::string& name : names) {
    ReloadOutcome o = reload_one_locked(name, changes);
    if (model_versions((fs::path(root_) / name).string()).empty()) continue;  // not a model folder
    outcomes.push_back(std::move(o));
  }
  notify(changes);
  return outcomes;
}

std::vector<std::string> ModelRegistry::remove_abandoned_staging() {
  std::lock_guard reload_lock(reload_mutex_);
  std::vector<std::string> removed;
  std::error_code ec;
  if (root_.empty() || !fs::is_directory(root_, ec)) return removed;
  for (const auto& entry : fs::directory_iterator(root_, ec)) {
    if (!entry.is_directory(ec)) continue;
    for (std::string& path : motion::remove_abandoned_staging(entry.path().string())) removed.push_back(path);
  }
  return removed;
}

void ModelRegistry::notify(const std::vector<Change>& changes) const {
  if (!on_change) return;
  for (const auto& [name, before, after] : changes) on_change(name, before, after);
}

int64_t ModelRegistry::publish(const std::string& name,
                               const std::function<int64_t(std::shared_ptr<const ServedClassifier>)>& publish) {
  std::lock_guard reload_lock(reload_mutex_);
  std::shared_ptr<const ServedClassifier> serving;
  {
    std::lock_guard lock(mutex_);
    if (auto it = entries_.find(name);
        it != entries_.end() && it->second->classifiers.count(it->second->default_version))
      serving = it->second->classifiers.at(it->second->default_version);
  }
  const int64_t version = publish(std::move(serving));
  std::vector<Change> changes;
  reload_one_locked(name, changes);
  notify(changes);
  return version;
}

ModelStatus ModelRegistry::update_config(
    const std::string& name, const std::function<void(VersionConfig&, const std::vector<int64_t>&)>& change) {
  std::lock_guard reload_lock(reload_mutex_);
  const bool plain_name =
      !name.empty() && name[0] != '.' && name.find('/') == std::string::npos && name.find('\0') == std::string::npos;
  const std::string dir = (fs::path(root_) / name).string();
  const std::vector<int64_t> versions = plain_name ? model_versions(dir) : std::vector<int64_t>{};
  if (versions.empty()) {
    throw std::out_of_range("model: no model folder named '" + client_text(name) + "' under the model root");
  }
  VersionConfig config = read_version_config(dir);
  change(config, versions);
  const auto on_disk = [&](int64_t v, const std::string& what) {
    if (!std::binary_search(versions.begin(), versions.end(), v)) {
      throw std::invalid_argument(what + ": version " + std::to_string(v) + " is not on disk (versions " +
                                  version_list(versions) + ")");
    }
  };
  check_config_size(config);
  for (const auto& [label, v] : config.labels) on_disk(v, "labels[" + label + "]");
  if (config.policy && config.policy->kind == VersionPolicy::Kind::kSpecific)
    for (int64_t v : config.policy->versions) on_disk(v, "policy");
  if (const std::string why = serves_nothing(config.policy.value_or(options_.default_policy), config, versions);
      !why.empty()) {
    throw NothingToServe("model " + client_text(name) + ": the change is refused: " + why);
  }
  write_version_config(dir, config);
  std::vector<Change> changes;
  reload_one_locked(name, changes);
  notify(changes);
  for (ModelStatus& s : list())
    if (s.name == name) return s;
  throw std::out_of_range("model: '" + client_text(name) + "' has no version that serves");
}

std::shared_ptr<const ServedClassifier> ModelRegistry::classifier(Task task, const VersionSelector& selector,
                                                                  PointSet point_set) const {
  std::shared_ptr<const Entry> found;
  std::string name;
  {
    std::lock_guard lock(mutex_);
    const auto serves_task = [task, point_set](const Entry& e) {
      const auto it = e.classifiers.find(e.default_version);
      return it != e.classifiers.end() && it->second->model->task() == task &&
             it->second->model->preprocessing.point_set == point_set;
    };
    const std::string suffix = point_set == PointSet::kMarkers ? "" : "-" + to_string(point_set);
    const auto preferred = entries_.find("classifier-" + to_string(task) + suffix);
    if (preferred != entries_.end() && serves_task(*preferred->second)) {
      found = preferred->second;
      name = preferred->first;
    }
    for (auto it = entries_.begin(); !found && it != entries_.end(); ++it)
      if (serves_task(*it->second)) found = it->second, name = it->first;
  }
  if (!found) return point_set == PointSet::kMarkers ? nullptr : classifier(task, selector, PointSet::kMarkers);
  const int64_t v = resolve(name, *found, selector);
  return found->classifiers.at(v);
}

std::shared_ptr<const GeneratorBackend> ModelRegistry::default_generator_locked() const {
  if (generator_) return generator_;
  const auto serving = [](const Entry& e) { return e.generators.count(e.default_version) > 0; };
  const auto preferred = entries_.find("generator");
  if (preferred != entries_.end() && serving(*preferred->second))
    return preferred->second->generators.at(preferred->second->default_version);
  for (const auto& [n, entry] : entries_)
    if (serving(*entry)) return entry->generators.at(entry->default_version);
  return nullptr;
}

BatchingConfig ModelRegistry::batching(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(name);
  return it == entries_.end() ? BatchingConfig{} : it->second->config.batching;
}

std::shared_ptr<const GeneratorBackend> ModelRegistry::generator(const std::string& name,
                                                                 const VersionSelector& selector) const {
  std::shared_ptr<const Entry> found;
  std::string found_name = name;
  {
    std::lock_guard lock(mutex_);
    std::shared_ptr<const GeneratorBackend> plugged = generator_;
    if (plugged && (name.empty() || plugged->name() == name)) {
      if (selector.empty() || (selector.label.empty() && selector.version == plugged->version())) return plugged;
      throw VersionNotServing("model " + plugged->name() + ": only version " + std::to_string(plugged->version()) +
                              " is serving (no labels)");
    }
    if (name.empty()) {
      const std::shared_ptr<const GeneratorBackend> g = default_generator_locked();
      if (!g) return nullptr;
      found_name = g->name();
    }
    const auto it = entries_.find(found_name);
    if (it == entries_.end() || it->second->generators.empty()) return nullptr;
    found = it->second;
  }
  const int64_t v = resolve(found_name, *found, selector);
  const auto it = found->generators.find(v);
  if (it == found->generators.end())
    throw VersionNotServing("model " + found_name + ": version " + std::to_string(v) + " is not a generator");
  return it->second;
}

void ModelRegistry::set_generator(std::shared_ptr<const GeneratorBackend> generator) {
  ServingState before, after;
  std::string name;
  {
    std::lock_guard lock(mutex_);
    if (generator_) before = {generator_->version(), {generator_->version()}, {}}, name = generator_->name();
    generator_ = std::move(generator);
    if (generator_) after = {generator_->version(), {generator_->version()}, {}}, name = generator_->name();
  }
  if (!name.empty()) notify({{name, before, after}});
}

std::vector<ModelStatus> ModelRegistry::list() const {
  std::lock_guard lock(mutex_);
  const std::shared_ptr<const GeneratorBackend> unnamed = default_generator_locked();
  std::vector<ModelStatus> out;
  for (const auto& [name, entry] : entries_) {
    ModelStatus s;
    s.name = name;
    s.kind = entry->kind;
    s.version = entry->default_version;
    s.versions = entry->versions;
    s.error = entry->error();
    s.policy = entry->policy.to_string();
    s.policy_from_file = entry->policy_from_file;
    s.config = entry->config;
    s.state = entry->state();
    s.failed = entry->failed;
    s.classifiers = entry->classifiers;
    s.generators = entry->generators;
    if (auto it = entry->classifiers.find(entry->default_version); it != entry->classifiers.end())
      s.classifier = it->second;
    if (auto it = entry->generators.find(entry->default_version); it != entry->generators.end())
      s.generator = it->second;
    s.default_generator = s.generator && s.generator == unnamed;
    out.push_back(std::move(s));
  }
  if (generator_) {
    ModelStatus s;
    s.name = generator_->name();
    s.kind = "generator";
    s.version = generator_->version();
    s.versions = {s.version};
    s.policy = "specific:" + std::to_string(s.version);
    s.state = {s.version, {s.version}, {}};
    s.generators[s.version] = generator_;
    s.generator = generator_;
    s.default_generator = true;
    out.push_back(std::move(s));
  }
  return out;
}

bool ModelRegistry::ready() const {
  std::lock_guard lock(mutex_);
  if (generator_) return true;
  for (const auto& [name, entry] : entries_)
    if (entry->default_version > 0) return true;
  return false;
}

}  // namespace motion::server
