// libFuzzer: the checkpoint loader as motiond runs it on a model file: parse
// (magic, header, CRC, entries), then build the model its metadata names.
// Every failure must be a CheckpointError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/checkpoint_load.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  motion::fuzz::load_model_checkpoint(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
