// --model-version / --model-label: which version of a model answers a call.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "motion/v1/motion.pb.h"

namespace motion::client {

struct ModelVersionFlags {
  int64_t number = 0;
  std::string label;

  void add_options(CLI::App& command);
  void fill(motion::v1::ModelVersion& version) const;  // unset fields stay unset
};

}  // namespace motion::client
