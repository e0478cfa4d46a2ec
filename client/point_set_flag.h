// --point-set: what a recording's points are (Sequence.point_set), checked
// against the known sets before anything is sent.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace motion::client {

// Adds --point-set to `command`, storing into `point_set`; `what` names the
// files in the help ("the files'", "the recording's").
void add_point_set_option(CLI::App& command, std::string& point_set, const std::string& what);

}  // namespace motion::client
