// motion-lab synth: write the simulated corpus as a dataset folder, or with
// --sessions one continuous recording per participant (core/sim/session.h).
#include <cstdio>
#include <memory>

#include "core/parallel/thread_pool.h"
#include "core/sim/corpus.h"
#include "core/sim/session.h"
#include "tools/motion_lab/commands.h"
#include "tools/motion_lab/progress_bar.h"
#include "tools/motion_lab/simulator_options.h"

namespace motion::lab {

void add_synth_command(CLI::App& app) {
  auto config = std::make_shared<sim::SimulatorConfig>();
  auto out = std::make_shared<std::string>();
  auto sessions = std::make_shared<bool>(false);
  auto session = std::make_shared<sim::SessionOptions>();
  CLI::App* cmd = app.add_subcommand("synth", "write the simulated corpus (the study's design) as a dataset folder");
  cmd->add_option("--out", *out, "dataset folder to create (manifest.csv + one Vicon CSV per trial)")->required();
  add_simulator_options(*cmd, *config, "--seed");
  cmd->add_option("--threads", config->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 256));
  cmd->add_flag("--sessions", *sessions,
                "write per participant one continuous recording of their trials in a row "
                "(<participant>_session.csv) and its carries (<participant>_session.carries.csv)");
  cmd->add_option("--session-trials", session->trials_per_session, "trials per session (0: all of them)")
      ->check(CLI::Range(0, 10000));
  cmd->add_option("--session-seed", session->seed, "seed of the bridges between trials");
  cmd->callback([config, out, sessions, session] {
    if (config->threads > 0) set_num_threads(config->threads);
    ProgressBar bar("synth");
    if (*sessions) {
      sim::write_sessions(*out, *config, *session,
                          [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
      bar.finish("-> " + *out);
      return;
    }
    sim::write_corpus(*out, *config, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
    bar.finish("-> " + *out);
  });
}

}  // namespace motion::lab
