#include "client/model_version_flags.h"

namespace motion::client {

void ModelVersionFlags::add_options(CLI::App& command) {
  auto* by_number =
      command.add_option("--model-version", number, "answer with this model version")->check(CLI::PositiveNumber);
  command.add_option("--model-label", label, "answer with the version carrying this label (e.g. canary)")
      ->excludes(by_number);
}

void ModelVersionFlags::fill(motion::v1::ModelVersion& version) const {
  if (number > 0) version.set_number(number);
  if (!label.empty()) version.set_label(label);
}

}  // namespace motion::client
