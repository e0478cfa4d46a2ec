#include "core/mocap/mocap_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/mocap/format_error.h"
#include "core/mocap/reader_limits.h"

namespace motion {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MocapFormatError(path, -1, -1, what); }

// Size of a readable regular file, or throws.
std::uintmax_t checked_size(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    fail(path, "cannot open the file: " + (error ? error.message() : std::string("no such file")));
  }
  if (!std::filesystem::is_regular_file(status)) fail(path, "cannot open the file: not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) fail(path, "cannot read the file size: " + error.message());
  if (size > static_cast<std::uintmax_t>(kMaxMocapFileBytes)) {
    fail(path, "the file has " + std::to_string(size) + " bytes, more than the " + std::to_string(kMaxMocapFileBytes) +
                   " a trial file may have");
  }
  return size;
}

}  // namespace

std::ifstream open_mocap_file(const std::string& path) {
  checked_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    fail(path, std::string("cannot open the file: ") + std::strerror(error));
  }
  return in;
}

std::string read_mocap_file_bytes(const std::string& path) {
  const std::uintmax_t size = checked_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    fail(path, std::string("cannot open the file: ") + std::strerror(error));
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) {
    fail(path,
         "reading the file failed after " + std::to_string(in.gcount()) + " of " + std::to_string(size) + " bytes");
  }
  return bytes;
}

std::string trial_id_from_path(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace motion
