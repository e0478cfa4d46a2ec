// motion-lab: the lab's command line.
//   motion-lab synth --out DIR [--seed N] [--participants N]
//   motion-lab inspect FILE [--json]
//   motion-lab check-models ROOT [--json]
//   motion-lab convert IN OUT [--markers ALIASES] [--units mm|m] [--subject NAME] [--c3d-integer]
//   motion-lab train classifier --task weight|balance|strategy --out PATH ...
//   motion-lab eval classifier --model PATH --data DIR [--json]
//   motion-lab train generator --out DIR ... / eval generator --model PATH [--json]
//   motion-lab publish generator --model PATH --truncation T --out DIR
// `motion-lab COMMAND --help` lists every option.
#include <cstdio>
#include <exception>

#include "tools/motion_lab/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"motion-lab: simulate, inspect, train and evaluate object-transport motion models"};
  app.require_subcommand(1);
  motion::lab::add_synth_command(app);
  motion::lab::add_inspect_command(app);
  motion::lab::add_check_models_command(app);
  motion::lab::add_convert_command(app);
  motion::lab::add_check_animation_command(app);
  motion::lab::add_render_command(app);
  motion::lab::add_plot_command(app);
  CLI::App* train = app.add_subcommand("train", "train a model");
  CLI::App* eval = app.add_subcommand("eval", "evaluate models");
  CLI::App* publish = app.add_subcommand("publish", "publish a model as a new version with changed settings");
  train->require_subcommand(1);
  eval->require_subcommand(1);
  publish->require_subcommand(1);
  motion::lab::add_classifier_commands(*train, *eval);
  motion::lab::add_generator_commands(*train, *eval);
  motion::lab::add_publish_generator_command(*publish);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motion-lab: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
