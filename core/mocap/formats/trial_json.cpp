#include "core/mocap/formats/trial_json.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/mocap/mocap_file.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/mocap/reader_limits.h"
#include "core/mocap/trial_check.h"

namespace motion {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw MocapFormatError(source, -1, -1, what);
}

const json* optional_field(const json& j, const char* name) {
  const auto it = j.find(name);
  return it == j.end() ? nullptr : &*it;
}

const json& required_field(const json& j, const char* name, const std::string& source) {
  const json* f = optional_field(j, name);
  if (f == nullptr) fail(source, std::string("missing field '") + name + "'");
  return *f;
}

int64_t integer_field(const json& f, const char* name, const std::string& source) {
  if (f.is_number_unsigned()) {
    const auto u = f.get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      fail(source, std::string("field '") + name + "' is out of range");
    return static_cast<int64_t>(u);
  }
  if (!f.is_number_integer()) fail(source, std::string("field '") + name + "' is not an integer");
  return f.get<int64_t>();
}

double number_field(const json& f, const char* name, const std::string& source) {
  if (!f.is_number()) fail(source, std::string("field '") + name + "' is not a number");
  return f.get<double>();
}

std::string string_field(const json& f, const std::string& name, const std::string& source) {
  if (!f.is_string()) fail(source, "field '" + name + "' is not a string");
  return f.get<std::string>();
}

std::string* label_field(TrialLabels& labels, std::string_view key) {
  if (key == "participant") return &labels.participant;
  if (key == "size") return &labels.size;
  if (key == "weight") return &labels.weight;
  if (key == "balance") return &labels.balance;
  if (key == "orientation") return &labels.orientation;
  if (key == "strategy") return &labels.strategy;
  return nullptr;
}

}  // namespace

bool set_trial_label(TrialLabels& labels, std::string_view key, std::string value) {
  std::string* field = label_field(labels, key);
  if (field == nullptr) return false;
  *field = std::move(value);
  return true;
}

TrialJson read_trial_json(std::string_view text, const std::string& source) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw MocapFormatError(source, -1, static_cast<int64_t>(e.byte), std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range 406: a number beyond double's range
    throw MocapFormatError(source, -1, -1, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(source, "a trial JSON file holds one object");

  TrialJson out;
  Trial& t = out.trial;
  t.frame_rate_hz = number_field(required_field(j, "frame_rate_hz", source), "frame_rate_hz", source);
  if (!std::isfinite(t.frame_rate_hz) || t.frame_rate_hz <= 0)
    fail(source, "field 'frame_rate_hz' must be a finite number > 0");
  t.frames = integer_field(required_field(j, "frames", source), "frames", source);
  if (t.frames < 1 || t.frames > kMaxMocapFrames)
    fail(source,
         "field 'frames' must be 1 .. " + std::to_string(kMaxMocapFrames) + ", not " + std::to_string(t.frames));

  const json& names = required_field(j, "marker_names", source);
  if (!names.is_array()) fail(source, "field 'marker_names' is not an array");
  if (names.empty() || static_cast<int64_t>(names.size()) > kMaxMocapMarkers)
    fail(source, "field 'marker_names' must hold 1 .. " + std::to_string(kMaxMocapMarkers) + " names");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string field = "marker_names[" + std::to_string(i) + "]";
    const std::string name(strip_subject_prefix(string_field(names[i], field, source)));
    if (name.empty()) fail(source, "field '" + field + "' is empty");
    if (!seen.insert(name).second) fail(source, "marker '" + name + "' is listed twice");
    t.marker_names.push_back(name);
  }

  const json& positions = required_field(j, "positions", source);
  if (!positions.is_array()) fail(source, "field 'positions' is not an array");
  const int64_t markers = t.markers();
  if (t.frames > kMaxMocapCoordinates / (3 * markers))
    fail(source, "frames x markers x 3 exceeds " + std::to_string(kMaxMocapCoordinates) + " coordinates");
  const auto expected = static_cast<std::size_t>(t.frames * markers * 3);
  if (positions.size() != expected)
    fail(source, "field 'positions' has " + std::to_string(positions.size()) +
                     " values, frames x markers x 3 = " + std::to_string(expected));
  t.positions.resize(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    const json& v = positions[i];
    if (v.is_null()) {
      t.positions[i] = std::numeric_limits<double>::quiet_NaN();
    } else if (v.is_number()) {
      t.positions[i] = v.get<double>();
    } else {
      fail(source, "field 'positions[" + std::to_string(i) + "]' is not a number or null");
    }
  }

  if (const json* labels = optional_field(j, "labels")) {
    if (!labels->is_object()) fail(source, "field 'labels' is not an object");
    for (const auto& [key, value] : labels->items()) {
      std::string* field = label_field(t.labels, key);
      const std::string text_value = string_field(value, "labels." + key, source);
      if (field != nullptr) *field = text_value;
    }
  }

  TrialJsonExtras& x = out.extras;
  if (const json* f = optional_field(j, "duration_s")) {
    x.duration_s = number_field(*f, "duration_s", source);
    if (!std::isfinite(*x.duration_s) || *x.duration_s < 0)
      fail(source, "field 'duration_s' must be a finite number >= 0");
  }
  if (const json* f = optional_field(j, "seed")) {
    if (!f->is_number_unsigned()) fail(source, "field 'seed' is not an unsigned integer");
    x.seed = f->get<uint64_t>();
  }
  if (const json* f = optional_field(j, "index")) x.index = integer_field(*f, "index", source);
  if (const json* f = optional_field(j, "version")) x.version = integer_field(*f, "version", source);
  if (const json* f = optional_field(j, "model")) x.model = string_field(*f, "model", source);
  return out;
}

TrialJson read_trial_json_file(const std::string& path) {
  const std::string bytes = read_mocap_file_bytes(path);
  TrialJson out = read_trial_json(bytes, path);
  out.trial.id = trial_id_from_path(path);
  return out;
}

std::string write_trial_json(const Trial& trial, const TrialJsonExtras& extras) {
  check_trial_for_writing(trial, "JSON");
  const double duration = extras.duration_s.value_or(trial.duration_s());
  if (!std::isfinite(duration) || duration < 0)
    throw std::invalid_argument("JSON writer: duration_s must be a finite number >= 0");
  json labels = json::object();
  const TrialLabels& l = trial.labels;
  const std::pair<const char*, const std::string*> fields[] = {
      {"participant", &l.participant}, {"size", &l.size},        {"weight", &l.weight}, {"balance", &l.balance},
      {"orientation", &l.orientation}, {"strategy", &l.strategy}};
  for (const auto& [key, value] : fields)
    if (!value->empty()) labels[key] = *value;
  json j = {{"frame_rate_hz", trial.frame_rate_hz}, {"frames", trial.frames}, {"marker_names", trial.marker_names},
            {"positions", trial.positions},         {"labels", labels},       {"duration_s", duration}};
  if (extras.seed) j["seed"] = *extras.seed;
  if (extras.index) j["index"] = *extras.index;
  if (extras.model) j["model"] = *extras.model;
  if (extras.version) j["version"] = *extras.version;
  // NaN (a gap) is written as null by dump().
  return j.dump() + "\n";
}

void write_trial_json_file(const std::string& path, const Trial& trial, const TrialJsonExtras& extras) {
  write_file_atomically(path, write_trial_json(trial, extras));
}

}  // namespace motion
