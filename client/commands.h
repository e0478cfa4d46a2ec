// motionctl's commands; each file registers one command (or one group) on the
// CLI11 app. A command's options live in state its callback owns; its exit
// code goes to `result`.
#pragma once

#include <CLI/CLI.hpp>

#include "client/connection.h"

namespace motion::client {

void add_classify_command(CLI::App& app, const Connection& connection, int& result);
void add_generate_command(CLI::App& app, const Connection& connection, int& result);
void add_train_command(CLI::App& app, const Connection& connection, int& result);
void add_models_commands(CLI::App& app, const Connection& connection, int& result);  // models ..., reload
void add_health_command(CLI::App& app, const Connection& connection, int& result);
void add_bench_command(CLI::App& app, const Connection& connection, int& result);
void add_watch_command(CLI::App& app, const Connection& connection, int& result);

}  // namespace motion::client
