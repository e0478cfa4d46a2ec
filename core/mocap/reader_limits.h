// Sizes the mocap readers accept. Anything larger is taken as a corrupt or
// hostile file and rejected with MocapFormatError before any allocation of
// that size, so a bad count field can never exhaust memory. The study's
// trials are 16 markers and at most a few thousand frames; a lab's full
// marker set is a few hundred markers.
#pragma once

#include <cstdint>

namespace motion {

inline constexpr int64_t kMaxMocapMarkers = 10'000;
inline constexpr int64_t kMaxMocapFrames = 10'000'000;
inline constexpr int64_t kMaxMocapFileBytes = int64_t{2} << 30;  // 2 GiB
// frames x markers x 3: 2^28 doubles are 2 GiB in memory.
inline constexpr int64_t kMaxMocapCoordinates = int64_t{1} << 28;

}  // namespace motion
