// The unit of the generator's geometric losses: centimetres (motions are in
// metres), so that their values and weights read as cm or cm^2.
#pragma once

namespace motion {

inline constexpr double kMetresToCm = 100.0;

}  // namespace motion
