// libFuzzer: the trial JSON reader. Malformed input must be a MocapFormatError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/mocap/formats/trial_json.h"
#include "fuzz/trial_invariants.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    const motion::TrialJson read =
        motion::read_trial_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    motion::fuzz::check_trial(read.trial);
  } catch (const motion::MocapFormatError&) {
  }
  return 0;
}
