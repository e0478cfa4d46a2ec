// motion-lab synth: write the simulated corpus as a dataset folder.
#include <cstdio>
#include <memory>

#include "core/parallel/thread_pool.h"
#include "core/sim/corpus.h"
#include "tools/motion_lab/commands.h"
#include "tools/motion_lab/progress_bar.h"
#include "tools/motion_lab/simulator_options.h"

namespace motion::lab {

void add_synth_command(CLI::App& app) {
  auto config = std::make_shared<sim::SimulatorConfig>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("synth", "write the simulated corpus (the study's design) as a dataset folder");
  cmd->add_option("--out", *out, "dataset folder to create (manifest.csv + one Vicon CSV per trial)")->required();
  add_simulator_options(*cmd, *config, "--seed");
  cmd->add_option("--threads", config->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  cmd->callback([config, out] {
    if (config->threads > 0) set_num_threads(config->threads);
    ProgressBar bar("synth");
    sim::write_corpus(*out, *config, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
    bar.finish("-> " + *out);
  });
}

}  // namespace motion::lab
