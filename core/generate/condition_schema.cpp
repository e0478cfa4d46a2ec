#include "core/generate/condition_schema.h"
#include "core/io/comma_list.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/mocap/naming/label_vocabulary.h"

namespace motion {
namespace {

const std::vector<std::string>& vocabulary(const std::string& field) {
  if (field == "size") return size_labels();
  if (field == "weight") return weight_labels();
  if (field == "balance") return balance_labels();
  if (field == "orientation") return orientation_labels();
  if (field == "strategy") return strategy_labels();
  throw std::invalid_argument("condition field '" + field +
                              "' is not a trial label (size, weight, balance, orientation, strategy)");
}

}  // namespace

const std::string& trial_label(const TrialLabels& labels, const std::string& field) {
  if (field == "participant") return labels.participant;
  if (field == "size") return labels.size;
  if (field == "weight") return labels.weight;
  if (field == "balance") return labels.balance;
  if (field == "orientation") return labels.orientation;
  if (field == "strategy") return labels.strategy;
  throw std::invalid_argument("'" + field + "' is not a trial label field");
}

std::string& trial_label(TrialLabels& labels, const std::string& field) {
  return const_cast<std::string&>(trial_label(static_cast<const TrialLabels&>(labels), field));
}

ConditionSchema::ConditionSchema(std::vector<ConditionField> fields, std::vector<SceneInput> scene)
    : fields_(std::move(fields)), scene_(std::move(scene)) {
  std::set<std::string> names;
  for (const auto& f : fields_) {
    if (f.name.empty()) throw std::invalid_argument("condition schema: empty field name");
    vocabulary(f.name);  // a trial label field
    if (!names.insert(f.name).second) throw std::invalid_argument("condition schema: field '" + f.name + "' twice");
    if (f.values.empty()) throw std::invalid_argument("condition schema: field '" + f.name + "' has no values");
    std::set<std::string> values;
    for (const auto& v : f.values) {
      if (v.empty()) throw std::invalid_argument("condition schema: field '" + f.name + "' has an empty value");
      if (!values.insert(v).second) {
        throw std::invalid_argument("condition schema: field '" + f.name + "' lists value '" + v + "' twice");
      }
    }
    if (!f.default_value.empty() && !values.count(f.default_value)) {
      throw std::invalid_argument("condition schema: field '" + f.name + "' has the default '" + f.default_value +
                                  "', not one of its values");
    }
  }
  check_scene_inputs();
}

void ConditionSchema::check_scene_inputs() const {
  for (std::size_t i = 0; i < scene_.size(); ++i) {
    const SceneInput& s = scene_[i];
    const bool taken =
        std::any_of(fields_.begin(), fields_.end(), [&](const ConditionField& f) { return f.name == s.name; }) ||
        std::any_of(scene_.begin(), scene_.begin() + static_cast<std::ptrdiff_t>(i),
                    [&](const SceneInput& o) { return o.name == s.name; });
    if (s.name.empty() || taken)
      throw std::invalid_argument("condition schema: scene input '" + s.name + "' is empty or taken");
    if (!std::isfinite(s.lo) || !std::isfinite(s.hi) || !(s.lo < s.hi) || !std::isfinite(s.default_value)) {
      throw std::invalid_argument("condition schema: scene input '" + s.name + "' has no finite range");
    }
  }
}

ConditionSchema ConditionSchema::study() { return from_field_names({"weight", "balance"}); }

ConditionSchema ConditionSchema::from_field_names(const std::vector<std::string>& names) {
  std::vector<ConditionField> fields;
  for (const auto& n : names) fields.push_back({n, vocabulary(n), ""});
  return ConditionSchema(std::move(fields));
}

int64_t ConditionSchema::dim() const {
  int64_t n = static_cast<int64_t>(scene_.size());
  for (const auto& f : fields_) n += static_cast<int64_t>(f.values.size());
  return n;
}

std::string scene_value_text(double v) {
  std::array<char, 32> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), r.ptr);
}

double ConditionSchema::scene_value(const ConditionLabels& labels, std::size_t i) const {
  const SceneInput& input = scene_.at(i);
  const auto it = labels.find(input.name);
  if (it == labels.end()) return input.default_value;
  double v = 0;
  const char* end = it->second.data() + it->second.size();
  const auto r = std::from_chars(it->second.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) {
    throw std::invalid_argument("scene input " + input.name + "='" + it->second + "' is not a finite number");
  }
  return v;
}

void ConditionSchema::check_scene_ranges(const ConditionLabels& labels) const {
  for (std::size_t i = 0; i < scene_.size(); ++i) {
    const double v = scene_value(labels, i);
    if (v < scene_[i].lo || v > scene_[i].hi) {
      throw std::invalid_argument(scene_[i].name + " = " + scene_value_text(v) + " is outside the trained range [" +
                                  scene_value_text(scene_[i].lo) + ", " + scene_value_text(scene_[i].hi) + "]");
    }
  }
}

namespace {

// Index of the field's value in `labels`, with the errors of encode().
std::size_t value_index(const ConditionField& f, const ConditionLabels& labels) {
  const auto it = labels.find(f.name);
  const bool missing = it == labels.end() || it->second.empty();
  if (missing && f.default_value.empty()) {
    throw std::invalid_argument("condition label '" + f.name + "' is missing (allowed: " + join_list(f.values) + ")");
  }
  const std::string& value = missing ? f.default_value : it->second;
  const auto v = std::find(f.values.begin(), f.values.end(), value);
  if (v == f.values.end()) {
    throw std::invalid_argument("condition label " + f.name + "='" + value +
                                "' is not allowed (allowed: " + join_list(f.values) + ")");
  }
  return static_cast<std::size_t>(v - f.values.begin());
}

void reject_unknown(const std::vector<ConditionField>& fields, const std::vector<SceneInput>& scene,
                    const ConditionLabels& labels) {
  for (const auto& entry : labels) {
    const std::string& key = entry.first;  // a plain reference: clang 14 cannot capture a structured binding
    const bool known =
        std::any_of(fields.begin(), fields.end(), [&](const ConditionField& f) { return f.name == key; }) ||
        std::any_of(scene.begin(), scene.end(), [&](const SceneInput& s) { return s.name == key; });
    if (!known) {
      std::vector<std::string> names;
      for (const auto& f : fields) names.push_back(f.name);
      for (const auto& f : scene) names.push_back(f.name);
      throw std::invalid_argument("condition label '" + key + "' is not part of the model's schema (fields: " +
                                  (names.empty() ? std::string("none, the model is unconditional") : join_list(names)) +
                                  ")");
    }
  }
}

}  // namespace

std::vector<float> ConditionSchema::encode(const ConditionLabels& labels) const {
  reject_unknown(fields_, scene_, labels);
  std::vector<float> y(static_cast<std::size_t>(dim()), 0.0f);
  std::size_t offset = 0;
  for (const auto& f : fields_) {
    y[offset + value_index(f, labels)] = 1.0f;
    offset += f.values.size();
  }
  for (std::size_t i = 0; i < scene_.size(); ++i) {
    const SceneInput& s = scene_[i];
    y[offset + i] = static_cast<float>(2.0 * (scene_value(labels, i) - s.lo) / (s.hi - s.lo) - 1.0);
  }
  return y;
}

ConditionLabels ConditionSchema::with_defaults(ConditionLabels labels) const {
  for (const auto& f : fields_) {
    if (f.default_value.empty()) continue;
    std::string& value = labels[f.name];
    if (value.empty()) value = f.default_value;
  }
  return labels;
}

ConditionLabels ConditionSchema::labels_of(const TrialLabels& labels) const {
  ConditionLabels out;
  for (const auto& f : fields_) out[f.name] = trial_label(labels, f.name);
  for (const auto& f : fields_) value_index(f, out);
  return out;
}

int64_t ConditionSchema::cell_count() const {
  int64_t n = 1;
  for (const auto& f : fields_) n *= static_cast<int64_t>(f.values.size());
  return n;
}

int64_t ConditionSchema::cell_index(const ConditionLabels& labels) const {
  reject_unknown(fields_, scene_, labels);
  int64_t cell = 0;
  for (const auto& f : fields_) {
    cell = cell * static_cast<int64_t>(f.values.size()) + static_cast<int64_t>(value_index(f, labels));
  }
  return cell;
}

ConditionLabels ConditionSchema::cell_labels(int64_t cell) const {
  if (cell < 0 || cell >= cell_count()) throw std::out_of_range("condition cell " + std::to_string(cell));
  ConditionLabels out;
  for (auto f = fields_.rbegin(); f != fields_.rend(); ++f) {
    const auto n = static_cast<int64_t>(f->values.size());
    out[f->name] = f->values[static_cast<std::size_t>(cell % n)];
    cell /= n;
  }
  return out;
}

std::string ConditionSchema::cell_name(int64_t cell) const {
  if (fields_.empty()) return "all";
  const ConditionLabels labels = cell_labels(cell);
  std::string s;
  for (const auto& f : fields_) s += (s.empty() ? "" : "/") + labels.at(f.name);
  return s;
}

std::string ConditionSchema::describe() const {
  if (empty()) return "unconditional";
  std::string s;
  for (const auto& f : fields_) {
    s += (s.empty() ? "" : " ") + f.name + "(" + join_list(f.values) +
         (f.default_value.empty() ? "" : "; default " + f.default_value) + ")";
  }
  for (const auto& i : scene_) {
    s += (s.empty() ? "" : " ") + i.name + "[" + scene_value_text(i.lo) + "," + scene_value_text(i.hi) + "]";
  }
  return s;
}

void ConditionSchema::write_metadata(std::map<std::string, std::string>& metadata) const {
  std::vector<std::string> names;
  for (const auto& f : fields_) {
    names.push_back(f.name);
    metadata["condition.values." + f.name] = join_list(f.values);
    if (!f.default_value.empty()) metadata["condition.default." + f.name] = f.default_value;
  }
  metadata["condition.fields"] = join_list(names);
  if (scene_.empty()) return;
  std::vector<std::string> inputs;
  for (const auto& i : scene_) {
    inputs.push_back(i.name);
    metadata["condition.scene." + i.name] =
        join_list({scene_value_text(i.lo), scene_value_text(i.hi), scene_value_text(i.default_value)});
  }
  metadata["condition.scene"] = join_list(inputs);
}

namespace {

std::vector<SceneInput> scene_from_metadata(const std::map<std::string, std::string>& metadata) {
  std::vector<SceneInput> scene;
  const auto it = metadata.find("condition.scene");
  if (it == metadata.end() || it->second.empty()) return scene;
  for (const auto& name : split_commas(it->second)) {
    const std::string key = "condition.scene." + name;
    const auto v = metadata.find(key);
    if (v == metadata.end()) throw std::invalid_argument("metadata '" + key + "' is missing");
    const std::vector<std::string> parts = split_commas(v->second);
    std::array<double, 3> numbers{};
    bool ok = parts.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      const char* end = parts[k].data() + parts[k].size();
      const auto r = std::from_chars(parts[k].data(), end, numbers[k]);
      ok = r.ec == std::errc() && r.ptr == end;
    }
    if (!ok) throw std::invalid_argument("metadata '" + key + "' must be lo,hi,default");
    scene.push_back({name, numbers[0], numbers[1], numbers[2]});
  }
  return scene;
}

}  // namespace

ConditionSchema ConditionSchema::from_metadata(const std::map<std::string, std::string>& metadata) {
  const auto it = metadata.find("condition.fields");
  std::vector<ConditionField> fields;
  std::vector<SceneInput> scene = scene_from_metadata(metadata);
  if ((it == metadata.end() || it->second.empty()) && scene.empty()) return ConditionSchema();
  const bool no_fields = it == metadata.end() || it->second.empty();
  for (const auto& name : no_fields ? std::vector<std::string>{} : split_commas(it->second)) {
    const std::string key = "condition.values." + name;
    const auto v = metadata.find(key);
    if (v == metadata.end()) throw std::invalid_argument("metadata '" + key + "' is missing");
    const auto d = metadata.find("condition.default." + name);
    fields.push_back({name, split_commas(v->second), d == metadata.end() ? std::string() : d->second});
  }
  try {
    return ConditionSchema(std::move(fields), std::move(scene));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("metadata 'condition.*': " + std::string(e.what()));
  }
}

}  // namespace motion
