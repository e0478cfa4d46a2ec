#include "tools/motion_lab/generator_claims.h"

#include <algorithm>

#include "core/generate/conditional_claims.h"
#include "core/io/model_repository.h"
#include "tools/motion_lab/json_number.h"

namespace motion::lab {
namespace {

using json = nlohmann::json;

constexpr auto number = json_number<json>;

json mix_json(const StrategyMix& m) {
  json j = {{"n", m.motions}, {"unreadable", m.unreadable}};
  for (const auto& [k, v] : m.shares) j["strategies"][k] = v;
  for (const auto& [k, v] : m.group_shares) j["groups"][k] = v;
  return j;
}

json flexion_json(const FlexionStats& s) {
  return {{"n", s.n}, {"mean_deg", number(s.mean_deg)}, {"sd_deg", number(s.sd_deg)}};
}

}  // namespace

json conditional_claims_json(const GeneratorModel& model, const SynthesisSplit& split,
                             const std::string& strategy_model, const GeneratorEvaluationOptions& options) {
  const std::string path = resolve_model_path(strategy_model);
  const ClassifierModel strategy = ClassifierModel::load(path);
  const ConditionSchema& schema = model.schema();
  const int64_t per_cell = std::max<int64_t>(1, options.count / schema.cell_count());
  std::vector<GeneratedMotion> generated;
  for (int64_t cell = 0; cell < schema.cell_count(); ++cell) {
    for (GeneratedMotion& g : model.generate(schema.cell_labels(cell), derive_seed(options.seed, 100 + cell), per_cell,
                                             0, options.truncation))
      generated.push_back(std::move(g));
  }
  const ConditionalClaims c = measure_conditional_claims(schema, generated, split.test, strategy);
  json out = {
      {"strategy_model", path}, {"per_cell", per_cell}, {"real_strategy_accuracy", number(c.real_strategy_accuracy)}};
  for (const CellClaims& cell : c.cells) {
    out["cells"].push_back({{"cell", cell.cell},
                            {"generated", mix_json(cell.generated)},
                            {"real", mix_json(cell.real)},
                            {"strategy_tv_distance", number(cell.strategy_tv_distance)}});
  }
  for (const auto& [w, s] : c.real_flexion) out["trunk_flexion"][w]["real"] = flexion_json(s);
  for (const auto& [w, s] : c.generated_flexion) out["trunk_flexion"][w]["generated"] = flexion_json(s);
  return out;
}

}  // namespace motion::lab
