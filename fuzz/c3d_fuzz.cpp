// libFuzzer: the C3D reader. Malformed input must be a MocapFormatError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/mocap/formats/c3d.h"
#include "fuzz/trial_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    const motion::C3dRead read =
        motion::read_c3d_with_warnings(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.c3d");
    motion::fuzz::check_trial(read.trial);
  } catch (const motion::MocapFormatError&) {
  }
  return 0;
}
