#include "core/io/version_policy.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/io/comma_list.h"

namespace motion {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

int64_t parse_positive(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  int64_t value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < 1) {
    throw std::invalid_argument(what + ": '" + text + "' is not a positive whole number");
  }
  return value;
}

void sort_unique(std::vector<int64_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

std::vector<int64_t> version_list(const json& value, const std::string& where) {
  if (!value.is_array()) throw std::invalid_argument(where + ": must be a list of version numbers");
  if (value.size() > static_cast<std::size_t>(kMaxPolicyVersions)) {
    throw std::invalid_argument(where + ": more than " + std::to_string(kMaxPolicyVersions) + " versions");
  }
  std::vector<int64_t> out;
  for (const json& v : value) {
    if (!v.is_number_integer() || v.get<int64_t>() < 1) {
      throw std::invalid_argument(where + ": " + v.dump() + " is not a version number (>= 1)");
    }
    out.push_back(v.get<int64_t>());
  }
  sort_unique(out);
  return out;
}

}  // namespace

VersionPolicy VersionPolicy::parse(const std::string& text) {
  VersionPolicy p;
  const std::string kind = text.substr(0, text.find(':'));
  const bool has_argument = text.find(':') != std::string::npos;
  const std::string argument = has_argument ? text.substr(text.find(':') + 1) : "";
  if (kind == "latest") {
    p.kind = Kind::kLatest;
    p.latest = has_argument ? parse_positive(argument, "policy latest:N") : 1;
    if (p.latest > kMaxPolicyVersions) {
      throw std::invalid_argument("policy latest:N: N = " + argument + " exceeds " +
                                  std::to_string(kMaxPolicyVersions));
    }
    return p;
  }
  if (kind == "specific") {
    p.kind = Kind::kSpecific;
    for (const std::string& item : split_commas(argument, EmptyItems::kSkip)) {
      p.versions.push_back(parse_positive(item, "policy specific:V,..."));
    }
    if (p.versions.empty()) throw std::invalid_argument("policy specific:V,...: names no version");
    if (p.versions.size() > static_cast<std::size_t>(kMaxPolicyVersions)) {
      throw std::invalid_argument("policy specific:V,...: more than " + std::to_string(kMaxPolicyVersions) +
                                  " versions");
    }
    sort_unique(p.versions);
    return p;
  }
  throw std::invalid_argument("policy: unknown policy '" + text + "' (latest, latest:N, specific:V[,V...])");
}

std::string VersionPolicy::to_string() const {
  if (kind == Kind::kLatest) return latest == 1 ? "latest" : "latest:" + std::to_string(latest);
  std::vector<std::string> items;
  for (int64_t v : versions) items.push_back(std::to_string(v));
  return "specific:" + join_list(items);
}

void check_label_name(const std::string& name) {
  constexpr std::size_t kMaxLength = 64;
  if (name.empty() || name.size() > kMaxLength) {
    throw std::invalid_argument("label: a label name has 1 to " + std::to_string(kMaxLength) + " characters (got " +
                                std::to_string(name.size()) + ")");
  }
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
    if (!ok) throw std::invalid_argument("label: '" + name + "' has a character other than letters, digits, - _ .");
  }
}

void check_config_size(const VersionConfig& config) {
  if (config.labels.size() > kMaxLabels) {
    throw std::invalid_argument("labels: " + std::to_string(config.labels.size()) + " labels exceed the limit of " +
                                std::to_string(kMaxLabels) + " per model");
  }
  if (config.unserved.size() > static_cast<std::size_t>(kMaxPolicyVersions)) {
    throw std::invalid_argument("unserved: " + std::to_string(config.unserved.size()) +
                                " versions exceed the limit of " + std::to_string(kMaxPolicyVersions));
  }
}

namespace {

int64_t batching_number(const json& value, const std::string& where, int64_t min, int64_t max) {
  if (!value.is_number_integer() || value.get<int64_t>() < min || value.get<int64_t>() > max) {
    throw std::invalid_argument(where + ": " + value.dump() + " is not an integer in " + std::to_string(min) + ".." +
                                std::to_string(max));
  }
  return value.get<int64_t>();
}

BatchingConfig parse_batching(const json& value, const std::string& where) {
  if (!value.is_object()) throw std::invalid_argument(where + ": must be an object (max_batch, max_delay_us)");
  BatchingConfig b;
  for (const auto& [key, v] : value.items()) {
    if (key == "max_batch") {
      b.max_batch = batching_number(v, where + ".max_batch", 1, kMaxBatchSetting);
    } else if (key == "max_delay_us") {
      b.max_delay_us = batching_number(v, where + ".max_delay_us", 0, kMaxBatchDelaySettingUs);
    } else {
      throw std::invalid_argument(where + "." + key + ": unknown key (max_batch, max_delay_us)");
    }
  }
  return b;
}

}  // namespace

VersionConfig parse_version_config(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(source + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument(source + ": must be a JSON object");
  VersionConfig config;
  for (const auto& [key, value] : j.items()) {
    const std::string where = source + ": " + key;
    if (key == "policy") {
      if (!value.is_string()) throw std::invalid_argument(where + ": must be a string such as \"latest\"");
      try {
        config.policy = VersionPolicy::parse(value.get<std::string>());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(source + ": " + e.what());
      }
    } else if (key == "labels") {
      if (!value.is_object()) throw std::invalid_argument(where + ": must be an object label -> version");
      for (const auto& [label, version] : value.items()) {
        try {
          check_label_name(label);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(source + ": " + e.what());
        }
        if (!version.is_number_integer() || version.get<int64_t>() < 1) {
          throw std::invalid_argument(where + "." + label + ": " + version.dump() + " is not a version number (>= 1)");
        }
        config.labels[label] = version.get<int64_t>();
      }
    } else if (key == "unserved") {
      config.unserved = version_list(value, where);
    } else if (key == "batching") {
      config.batching = parse_batching(value, where);
    } else {
      throw std::invalid_argument(where + ": unknown key (policy, labels, unserved, batching)");
    }
  }
  try {
    check_config_size(config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return config;
}

std::string version_config_json(const VersionConfig& config) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (config.policy) j["policy"] = config.policy->to_string();
  if (!config.labels.empty()) j["labels"] = config.labels;
  if (!config.unserved.empty()) j["unserved"] = config.unserved;
  if (config.batching.max_batch) j["batching"]["max_batch"] = *config.batching.max_batch;
  if (config.batching.max_delay_us) j["batching"]["max_delay_us"] = *config.batching.max_delay_us;
  return j.dump(2) + "\n";
}

VersionConfig read_version_config(const std::string& model_dir) {
  const fs::path path = fs::path(model_dir) / kVersionConfigFileName;
  std::error_code ec;
  if (!fs::exists(path, ec)) return {};
  return parse_version_config(read_file_bytes(path.string()), path.string());
}

void write_version_config(const std::string& model_dir, const VersionConfig& config) {
  write_file_atomically((fs::path(model_dir) / kVersionConfigFileName).string(), version_config_json(config));
}

std::vector<int64_t> policy_candidates(const VersionPolicy& policy, const VersionConfig& config,
                                       const std::vector<int64_t>& on_disk) {
  std::vector<int64_t> out;
  for (auto it = on_disk.rbegin(); it != on_disk.rend(); ++it) {
    const int64_t v = *it;
    const bool listed = std::find(policy.versions.begin(), policy.versions.end(), v) != policy.versions.end();
    const bool unserved = std::find(config.unserved.begin(), config.unserved.end(), v) != config.unserved.end();
    if (policy.kind == VersionPolicy::Kind::kSpecific ? listed : !unserved) out.push_back(v);
  }
  return out;
}

std::size_t policy_wanted(const VersionPolicy& policy) {
  return policy.kind == VersionPolicy::Kind::kLatest ? static_cast<std::size_t>(policy.latest) : policy.versions.size();
}

std::optional<int64_t> default_version(const VersionPolicy& policy, const VersionConfig& config,
                                       const std::vector<int64_t>& on_disk, const std::string& default_label,
                                       const std::function<bool(int64_t)>& loads) {
  const auto label = config.labels.find(default_label);
  if (label != config.labels.end() && std::binary_search(on_disk.begin(), on_disk.end(), label->second) &&
      loads(label->second)) {
    return label->second;
  }
  for (int64_t v : policy_candidates(policy, config, on_disk)) {
    if (loads(v)) return v;
  }
  return std::nullopt;
}

}  // namespace motion
