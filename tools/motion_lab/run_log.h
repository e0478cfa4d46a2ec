// What every motion-lab log a command writes beside its model begins with.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace motion::lab {

// The current time, UTC, as 2026-12-14T01:10:55Z.
std::string now_utc();

// "# motion-lab <command>\n# <now_utc>, <threads> threads\n# options: --a=x --b=y"
// (every option given on the command line but --help), without a final newline.
std::string run_log_header(const std::string& command, const CLI::App& cmd);

}  // namespace motion::lab
