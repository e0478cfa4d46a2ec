#include "client/model_listing.h"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

namespace motion::client {

namespace v1 = motion::v1;

std::string model_line(const v1::ModelInfo& m) {
  std::string serving, labels;
  for (int64_t v : m.serving_versions()) serving += (serving.empty() ? "" : ",") + std::to_string(v);
  std::vector<std::pair<std::string, int64_t>> sorted(m.version_labels().begin(), m.version_labels().end());
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [k, v] : sorted) labels += (labels.empty() ? " " : ",") + k + "=" + std::to_string(v);
  char head[160];
  std::snprintf(head, sizeof head, "%-22s %-10s v%-4lld %-9s %s", m.name().c_str(), m.kind().c_str(),
                static_cast<long long>(m.version()), m.task().c_str(),
                m.state() == v1::MODEL_STATE_AVAILABLE ? "available" : "failed");
  return std::string(head) + " policy " + m.policy() + " serving [" + serving + "]" + labels +
         (m.error().empty() ? "" : ": " + m.error());
}

namespace {

// "labels" {name: [values]} and "scene_inputs" {name: [min, max, default]} of a generator (its
// default version's ModelInfo or one version's GeneratorVersionSchema); nothing for none.
template <typename Schema>
void add_generator_schema(const Schema& s, nlohmann::json& j) {
  for (const auto& l : s.labels())
    j["labels"][l.name()] = std::vector<std::string>(l.values().begin(), l.values().end());
  for (const auto& r : s.scene_inputs()) j["scene_inputs"][r.name()] = {r.min(), r.max(), r.default_value()};
}

}  // namespace

nlohmann::json model_json(const v1::ModelInfo& m) {
  nlohmann::json j = {
      {"name", m.name()}, {"kind", m.kind()}, {"version", m.version()}, {"task", m.task()}, {"error", m.error()}};
  j["versions"] = std::vector<int64_t>(m.versions().begin(), m.versions().end());
  j["classes"] = std::vector<std::string>(m.classes().begin(), m.classes().end());
  for (const auto& [k, v] : m.provenance()) j["provenance"][k] = v;
  for (const auto& [k, v] : m.metrics()) j["metrics"][k] = v;
  add_generator_schema(m, j);
  if (m.kind() == "generator") j["default_generator"] = m.default_generator();
  for (const auto& s : m.version_schemas()) {
    nlohmann::json& version = j["version_schemas"][std::to_string(s.version())];
    version = nlohmann::json::object();
    add_generator_schema(s, version);
  }
  j["policy"] = m.policy();
  j["policy_from_file"] = m.policy_from_file();
  j["version_labels"] = nlohmann::json::object();
  for (const auto& [k, v] : m.version_labels()) j["version_labels"][k] = v;
  j["serving_versions"] = std::vector<int64_t>(m.serving_versions().begin(), m.serving_versions().end());
  j["unserved_versions"] = std::vector<int64_t>(m.unserved_versions().begin(), m.unserved_versions().end());
  for (const auto& [k, v] : m.failed_versions()) j["failed_versions"][std::to_string(k)] = v;
  return j;
}

int64_t previous_version(const v1::ModelInfo& m, int64_t than) {
  int64_t best = 0;
  const auto& unserved = m.unserved_versions();
  for (int64_t v : m.versions()) {
    const bool skipped = std::find(unserved.begin(), unserved.end(), v) != unserved.end();
    if (v < than && v > best && !m.failed_versions().count(v) && !skipped) best = v;
  }
  return best;
}

}  // namespace motion::client
