// motion-lab's subcommands; each file registers one group on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace motion::lab {

void add_synth_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_check_models_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_check_animation_command(CLI::App& app);
void add_classifier_commands(CLI::App& train, CLI::App& eval);
void add_generator_commands(CLI::App& train, CLI::App& eval);
void add_publish_generator_command(CLI::App& publish);
void add_render_command(CLI::App& app);
void add_plot_command(CLI::App& app);

}  // namespace motion::lab
