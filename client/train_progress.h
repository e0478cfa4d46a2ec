// What motionctl train prints of a Train stream: the progress line and the
// finished job's JSON summary.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motion/v1/motion.pb.h"

namespace motion::client {

// One progress line: a 30-character bar, the epoch, and the figures of the
// job's kind (classifier: loss, accuracy, validation accuracy; generator:
// Wasserstein estimate, critic and generator losses), with the ETA.
std::string train_progress_line(const motion::v1::TrainProgress& progress, bool generator);

// {model, published, version, metrics, serving, gate{...}} of a finished job
// (serving and gate only when the job was gated).
nlohmann::json train_finished_json(const motion::v1::TrainFinished& finished);

}  // namespace motion::client
