// Foot contacts and foot locking on the toe targets of a motion (rig axes,
// Y up). A toe is planted in a frame when its height is within 2 cm of that
// toe's lowest point in the motion (the detector of the foot sliding metric,
// core/eval/motion_plausibility.h). Locking holds each run of planted frames
// at one floor position (the run's mean, horizontally; the height is kept)
// and blends back to the motion's own path over kFootLockBlendS on either
// side of the run, so a planted toe does not slide and the foot does not
// jump when it lifts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace motion {

inline constexpr double kPlantedWithinM = 0.02;
inline constexpr double kFootLockBlendS = 0.1;

using FootContacts = std::vector<std::array<bool, 2>>;  // [frame][left, right]
using ToeTrack = std::vector<std::array<Eigen::Vector3d, 2>>;

FootContacts detect_foot_contacts(const ToeTrack& toes);

// Locks `toes` in place. Throws std::invalid_argument when the sizes differ or the rate is <= 0.
void lock_planted_toes(ToeTrack& toes, const FootContacts& contacts, double frame_rate_hz);

}  // namespace motion
