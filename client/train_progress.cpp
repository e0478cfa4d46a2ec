#include "client/train_progress.h"

#include <algorithm>
#include <cstdio>

namespace motion::client {

std::string train_progress_line(const motion::v1::TrainProgress& p, bool generator) {
  const int width = 30;
  std::string bar(static_cast<std::size_t>(std::clamp(p.ratio(), 0.0, 1.0) * width), '#');
  bar.resize(width, '.');
  const auto m = [&](const char* k) { return p.metrics().count(k) ? p.metrics().at(k) : 0.0; };
  char line[256];
  if (p.phase() != "train") {
    std::snprintf(line, sizeof line, "data  [%s] %3.0f%%", bar.c_str(), p.ratio() * 100);
  } else if (generator) {
    std::snprintf(line, sizeof line, "train [%s] epoch %u/%u W %.4f D %.4f G %.4f eta %.0fs", bar.c_str(), p.epoch(),
                  p.epochs(), m("wasserstein"), m("critic_loss"), m("generator_loss"), p.eta_s());
  } else {
    std::snprintf(line, sizeof line, "train [%s] epoch %u/%u loss %.4f acc %.3f val %.3f eta %.0fs", bar.c_str(),
                  p.epoch(), p.epochs(), m("train_loss"), m("train_accuracy"), m("val_accuracy"), p.eta_s());
  }
  return line;
}

nlohmann::json train_finished_json(const motion::v1::TrainFinished& f) {
  nlohmann::json j = {{"model", f.model_name()}, {"published", f.published()}, {"version", f.version()}};
  for (const auto& [k, v] : f.metrics()) j["metrics"][k] = v;
  if (!f.has_gate()) return j;
  const auto& g = f.gate();
  j["serving"] = g.passed();
  j["gate"] = {{"passed", g.passed()},
               {"forced", g.forced()},
               {"reason", g.reason()},
               {"serving_version", g.serving_version()},
               {"candidate_accuracy", g.candidate_accuracy()},
               {"serving_accuracy", g.serving_accuracy()},
               {"tolerance", g.tolerance()},
               {"reference", g.reference()}};
  return j;
}

}  // namespace motion::client
