// libFuzzer: the checkpoint loader past its checksum. The input is a
// checkpoint without its trailing CRC; the harness writes the true file
// length into the header and appends the CRC of the bytes, so mutations reach
// the entry parser and the model builders instead of failing the checksum.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/io/checkpoint.h"
#include "fuzz/checkpoint_load.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 24) {
    const uint64_t length = bytes.size() + 4;  // the header's file length, little-endian at offset 16
    for (int i = 0; i < 8; ++i) bytes[16 + static_cast<std::size_t>(i)] = static_cast<char>((length >> (8 * i)) & 0xff);
  }
  const uint32_t crc = motion::crc32_ieee(bytes);
  for (int i = 0; i < 4; ++i) bytes += static_cast<char>((crc >> (8 * i)) & 0xff);
  motion::fuzz::load_model_checkpoint(bytes);
  return 0;
}
