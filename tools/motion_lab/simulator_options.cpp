#include "tools/motion_lab/simulator_options.h"

#include <sstream>

#include "core/sim/label_effects.h"
#include "tools/motion_lab/tracker_options.h"

namespace motion::lab {

void add_simulator_options(CLI::App& cmd, sim::SimulatorConfig& config, const std::string& seed_option) {
  CLI::Option* seed =
      cmd.add_option(seed_option, config.seed, "corpus seed: the same seed gives a byte-identical corpus")
          ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--corpus",
         [&config](const std::string& name) {
           try {
             config.seed = sim::named_corpus_seed(name);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--corpus", e.what());
           }
         },
         "a named corpus instead of a seed: default, validation-2 (13 other participants; also named test, its "
         "earlier name), or sealed (the test corpus, scripts/release-eval.sh only)")
      ->excludes(seed);
  cmd.add_option("--participants", config.participants, "participants of the simulated corpus")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd.add_option_function<std::vector<std::string>>(
      "--without-cue",
      [&config](const std::vector<std::string>& names) {
        for (const std::string& n : names) {
          try {
            config.cues.disable(sim::cue_from_name(n));
          } catch (const std::invalid_argument& e) {
            throw CLI::ValidationError("--without-cue", e.what());
          }
        }
      },
      "simulate without this label effect (repeatable; the cue ablation of docs/results-history.md)");
  cmd.add_option_function<std::string>(
         "--scenes",
         [&config](const std::string& name) {
           try {
             config.scenes.mode = sim::parse_scene_mode(name);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--scenes", e.what());
           }
         },
         "study (the study's two tables, the default) or varied (the second table anywhere within 0.4-3 m, "
         "tables 0.55-1.05 m high; scene_layout.h)")
      ->default_str("study");
  cmd.add_option("--label-noise", config.label_noise,
                 "share of strategy labels annotated as a random neighbouring strategy")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd.add_option("--ambiguous-label-rate", config.ambiguous_label_rate,
                 "chance an ambiguous trial's strategy is annotated as it looks, not as performed")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_tracker_options(cmd, config.tracker);
}

std::string describe_simulation(const sim::SimulatorConfig& config) {
  std::ostringstream s;
  s << "seed " << config.seed << " (" << config.participants << " participants)";
  if (config.seed == sim::kTestCorpusSeed) s << ", the second validation corpus (formerly the test corpus)";
  if (config.seed == sim::kSealedTestCorpusSeed) s << ", the sealed test corpus";
  const std::string off = config.cues.disabled_names();
  if (config.scenes.mode != sim::SceneMode::kStudy) s << ", " << sim::to_string(config.scenes.mode) << " scenes";
  if (!off.empty()) s << ", without " << off;
  if (config.tracker.point_set != PointSet::kMarkers)
    s << ", as " << to_string(config.tracker.point_set) << " at " << config.tracker.rate_hz << " Hz";
  const sim::SimulatorConfig defaults;
  if (config.label_noise != defaults.label_noise) s << ", label noise " << config.label_noise;
  if (config.ambiguous_label_rate != defaults.ambiguous_label_rate)
    s << ", ambiguous label rate " << config.ambiguous_label_rate;
  return s.str();
}

}  // namespace motion::lab
