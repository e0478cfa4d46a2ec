// Which versions of a model folder serve, and their names: the folder's
// version configuration, <model dir>/versions.json (beside the numbered
// version folders; every key optional):
//   {"policy": "latest" | "latest:N" | "specific:V[,V...]",
//    "labels": {"stable": 2, "canary": 4},
//    "unserved": [5],
//    "batching": {"max_batch": 32, "max_delay_us": 500}}
// - policy: "latest" serves the newest version, "latest:N" the newest N, and
//   "specific:2,4" exactly those. Absent: the server's default
//   (motiond --version-policy, itself "latest" by default).
// - labels: names for versions (stable, canary, any name of letters, digits,
//   '-', '_' and '.'). A label names a version; it does not make it serve.
// - unserved: versions a latest policy skips (the promotion gate puts the
//   versions it refuses here; a specific policy that lists one serves it).
// - batching: BatchingConfig below.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace motion {

inline constexpr const char* kVersionConfigFileName = "versions.json";
inline constexpr int64_t kMaxPolicyVersions = 100;  // versions a policy or unserved lists
inline constexpr std::size_t kMaxLabels = 64;       // labels per model

struct VersionPolicy {
  enum class Kind { kLatest, kSpecific };
  Kind kind = Kind::kLatest;
  int64_t latest = 1;             // kLatest: how many of the newest versions serve
  std::vector<int64_t> versions;  // kSpecific: ascending, no duplicates

  // "latest", "latest:3" or "specific:2,4". Throws std::invalid_argument
  // naming what is wrong ("latest:0": N must be 1..100).
  static VersionPolicy parse(const std::string& text);
  std::string to_string() const;
  bool operator==(const VersionPolicy&) const = default;
};

// How a server batches the model's requests ("batching": {"max_batch": 32,
// "max_delay_us": 500}); each key absent: the server's default
// (motiond --max-batch, --max-batch-delay-us).
inline constexpr int64_t kMaxBatchSetting = 1024;           // max_batch: 1..1024 (1: batching off)
inline constexpr int64_t kMaxBatchDelaySettingUs = 100000;  // max_delay_us: 0..100000
struct BatchingConfig {
  std::optional<int64_t> max_batch;     // motions (Generate) or sequences (Classify) per batch
  std::optional<int64_t> max_delay_us;  // how long a batch waits for more requests
  bool operator==(const BatchingConfig&) const = default;
};

struct VersionConfig {
  std::optional<VersionPolicy> policy;  // none: the server's default
  std::map<std::string, int64_t> labels;
  std::vector<int64_t> unserved;  // ascending, no duplicates
  BatchingConfig batching;
  bool operator==(const VersionConfig&) const = default;
};

// Throws std::invalid_argument unless `name` is 1..64 letters, digits, '-', '_' or '.'.
void check_label_name(const std::string& name);
// Throws std::invalid_argument when the configuration has more than kMaxLabels labels or
// kMaxPolicyVersions unserved versions.
void check_config_size(const VersionConfig& config);

// Parses versions.json text; throws std::invalid_argument naming `source` and the key.
VersionConfig parse_version_config(const std::string& text, const std::string& source);
std::string version_config_json(const VersionConfig& config);

// The folder's configuration; an absent file is the empty configuration.
// Throws std::invalid_argument (malformed) or std::runtime_error (unreadable), naming the file.
VersionConfig read_version_config(const std::string& model_dir);
// Replaces the file atomically (a reader sees the old or the new one).
void write_version_config(const std::string& model_dir, const VersionConfig& config);

// The versions `policy` may serve among `on_disk` (ascending), newest first:
// latest:N lists every version not unserved (the caller loads from the front
// and stops after N loaded, so a version that fails to load is replaced by
// the next older one); specific lists the policy's versions present on disk.
std::vector<int64_t> policy_candidates(const VersionPolicy& policy, const VersionConfig& config,
                                       const std::vector<int64_t>& on_disk);
// How many of policy_candidates serve: N for latest:N, all for specific.
std::size_t policy_wanted(const VersionPolicy& policy);

// The version a request without one gets from a server with `policy` and
// `default_label`: the label's version when it is on disk and loads, else
// the newest of policy_candidates that loads; none when nothing loads.
// `loads(v)` loads version v (or says whether it did).
std::optional<int64_t> default_version(const VersionPolicy& policy, const VersionConfig& config,
                                       const std::vector<int64_t>& on_disk, const std::string& default_label,
                                       const std::function<bool(int64_t)>& loads);

}  // namespace motion
