// libFuzzer: the marker alias file (motiond --marker-aliases), then the
// mapping of a trial through what it parsed. Malformed input must be a
// MocapFormatError; every parsed alias maps onto a canonical marker.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/naming/marker_mapping.h"
#include "fuzz/trial_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  motion::MarkerAliases aliases;
  try {
    aliases = motion::parse_marker_aliases(in, "fuzz-aliases.csv");
  } catch (const motion::MocapFormatError&) {
    return 0;
  }
  static const motion::Trial carry = [] {
    motion::SyntheticCarryOptions o;
    o.duration_s = 0.5;
    return motion::make_synthetic_carry(o);
  }();
  const motion::MappedTrial mapped = motion::map_to_canonical_markers(carry, aliases);
  motion::fuzz::check_trial(mapped.trial);
  return 0;
}
