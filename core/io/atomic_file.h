// Crash-safe file replacement: the bytes go to a fresh temporary file in the
// target's directory, which is written, fsync'ed, closed and renamed over the
// target, and the directory is fsync'ed. A reader sees the old file or the
// new one, never a mixture; if anything fails before the rename, the target
// is untouched and the temporary file is removed. An existing target keeps
// its permissions; a new one gets 0644.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace motion {

class AtomicWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws AtomicWriteError ("cannot write '<path>': <reason>").
void write_file_atomically(const std::string& path, std::string_view bytes);

// The whole file as bytes; throws std::runtime_error naming the path.
std::string read_file_bytes(const std::string& path);

}  // namespace motion
