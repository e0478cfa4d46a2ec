// The condition vector of a conditional generator (study chapter 6.3,
// spec/architectures.md "Condition vector"), driven by data: an ordered list
// of label fields, each with its ordered values; the vector is the
// concatenation of one one-hot block per field, in that order. The study's
// schema is weight (heavy, heavier, heaviest) ++ balance (balanced,
// unbalanced), c = 5; adding size (S, M, L, XL) gives c = 9 (the study's
// future work). An empty schema is the unconditional model (c = 0).
//
// Field names are the TrialLabels fields (size, weight, balance, orientation,
// strategy); their values default to the label vocabulary.
//
// A field may have a default value (the bowl's size: the training trials'
// most common; default_label_fields): a request without the field gets it.
// Without one the field must be given.
//
// Scene inputs (optional): continuous inputs after the one-hot blocks, one
// value each, 2 (v - lo) / (hi - lo) - 1 for the range [lo, hi] the model was
// trained on (scene_condition.h names them). Their values travel in
// ConditionLabels as decimal text under their names; a missing one takes the
// input's default. They are not part of the cells.
//
// The schema travels in the checkpoint's metadata:
//   condition.fields = weight,balance
//   condition.values.weight = heavy,heavier,heaviest
//   condition.values.balance = balanced,unbalanced
//   condition.default.size = M                     (absent: the field must be given)
//   condition.scene = bowl_end_x_m,...             (absent: no scene inputs)
//   condition.scene.<name> = lo,hi,default
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

using ConditionLabels = std::map<std::string, std::string>;  // field -> value

struct ConditionField {
  std::string name;
  std::vector<std::string> values;
  std::string default_value;  // one of values; empty: the field must be given
  bool operator==(const ConditionField&) const = default;
};

struct SceneInput {
  std::string name;
  double lo = 0, hi = 1;     // the trained range
  double default_value = 0;  // when a request gives none
  bool operator==(const SceneInput&) const = default;
};

class ConditionSchema {
 public:
  ConditionSchema() = default;  // unconditional
  // Throws std::invalid_argument for an empty or duplicate field name, a field
  // that is not a trial label, or an empty / duplicate value, and for a scene
  // input whose name is taken or whose range is empty or not finite.
  explicit ConditionSchema(std::vector<ConditionField> fields, std::vector<SceneInput> scene = {});

  static ConditionSchema study();  // weight ++ balance, c = 5
  // Fields by name with the vocabulary's values, e.g. {"weight", "balance", "size"}.
  static ConditionSchema from_field_names(const std::vector<std::string>& names);

  const std::vector<ConditionField>& fields() const { return fields_; }
  const std::vector<SceneInput>& scene_inputs() const { return scene_; }
  bool empty() const { return fields_.empty() && scene_.empty(); }
  int64_t dim() const;  // length of the condition vector

  // Scene input i's value in `labels` (its default when absent); throws
  // std::invalid_argument naming the input for text that is not a finite number.
  double scene_value(const ConditionLabels& labels, std::size_t i) const;
  // Throws std::invalid_argument "<name> = v is outside the trained range
  // [lo, hi]" for the first scene value outside its range.
  void check_scene_ranges(const ConditionLabels& labels) const;

  // The condition vector. Throws std::invalid_argument naming the field and
  // the allowed values for a missing field (without a default) or an unknown
  // value, and naming the schema's fields for a label the schema does not have.
  std::vector<float> encode(const ConditionLabels& labels) const;
  // `labels` with every missing field that has a default set to it.
  ConditionLabels with_defaults(ConditionLabels labels) const;
  // The schema's fields of a trial's labels (throws like encode when one is empty or unknown).
  ConditionLabels labels_of(const TrialLabels& labels) const;

  // Every combination of values is a cell (mixed radix, first field most
  // significant): the classes of the evaluation's recognizer and of the
  // duration model. An empty schema has one cell.
  int64_t cell_count() const;
  int64_t cell_index(const ConditionLabels& labels) const;  // validates like encode
  ConditionLabels cell_labels(int64_t cell) const;
  std::string cell_name(int64_t cell) const;  // "heavy/balanced" ("all" when unconditional)

  std::string describe() const;  // "weight(heavy,heavier,heaviest) balance(balanced,unbalanced)" or "unconditional"

  void write_metadata(std::map<std::string, std::string>& metadata) const;
  // Missing "condition.fields" or an empty value means unconditional; throws
  // std::invalid_argument naming the key for a malformed entry.
  static ConditionSchema from_metadata(const std::map<std::string, std::string>& metadata);

  bool operator==(const ConditionSchema&) const = default;

 private:
  void check_scene_inputs() const;

  std::vector<ConditionField> fields_;
  std::vector<SceneInput> scene_;
};

// A number as condition-label text (shortest round trip).
std::string scene_value_text(double v);

// The value of a TrialLabels field by name (size, weight, balance,
// orientation, strategy, participant); std::invalid_argument otherwise.
const std::string& trial_label(const TrialLabels& labels, const std::string& field);
std::string& trial_label(TrialLabels& labels, const std::string& field);

}  // namespace motion
