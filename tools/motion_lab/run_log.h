// What every motion-lab log a command writes beside its model begins with.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "core/io/utc_time.h"  // now_utc, used by every command that writes a log

namespace motion::lab {

// "# motion-lab <command>\n# <now_utc>, <threads> threads\n# options: --a=x --b=y"
// (every option given on the command line but --help), without a final newline.
std::string run_log_header(const std::string& command, const CLI::App& cmd);

}  // namespace motion::lab
