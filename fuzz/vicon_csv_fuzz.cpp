// libFuzzer: the Vicon CSV reader. Malformed input must be a MocapFormatError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/mocap/formats/vicon_csv.h"
#include "fuzz/trial_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    motion::fuzz::check_trial(motion::read_vicon_csv(in, "fuzz.csv"));
  } catch (const motion::MocapFormatError&) {
  }
  return 0;
}
