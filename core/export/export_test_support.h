// Helpers shared by the export tests (header only): simulated study trials
// (tests/support/simulated_trials.h) and a joint of a fitted skeleton.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/mocap/skeleton.h"
#include "core/mocap/trial.h"
#include "tests/support/simulated_trials.h"

namespace motion::test {

inline Eigen::Vector3d skeleton_joint(const Skeleton& s, int64_t frame, Joint j) {
  return s.joints[static_cast<std::size_t>(frame)][static_cast<std::size_t>(static_cast<int>(j))];
}

}  // namespace motion::test
