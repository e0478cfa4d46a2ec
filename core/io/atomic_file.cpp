#include "core/io/atomic_file.h"

#include "core/io/fault_point.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace motion {
namespace {

std::string quote_name(const std::string& s) { return "'" + s + "'"; }
std::string errno_text(int error) { return std::strerror(error); }

[[noreturn]] void fail_save(const std::string& path, const std::string& what) {
  throw AtomicWriteError("cannot write " + quote_name(path) + ": " + what);
}

// ---------------------------------------------------------------------------
// Files.

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Closes now and returns 0 or the errno of a failed close.
  int close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// A temporary file that is removed unless committed.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!committed_) ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  void commit() { committed_ = true; }

 private:
  std::string path_;
  bool committed_ = false;
};

// Returns 0 or an errno.
int write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
  return 0;
}

int fsync_retrying(int fd) {
  while (::fsync(fd) != 0) {
    if (errno != EINTR) return errno;
  }
  return 0;
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::filesystem::path target(path);
  const std::string file_name = target.filename().string();
  if (file_name.empty() || file_name == "." || file_name == "..") fail_save(path, "the path does not name a file");
  std::string directory = target.parent_path().string();
  if (directory.empty()) directory = ".";

  mode_t mode = 0644;  // a new file: readable by all, as the usual umask gives
  struct stat existing {};
  if (::stat(path.c_str(), &existing) == 0) {
    if (S_ISDIR(existing.st_mode)) fail_save(path, "the path is a directory");
    if (S_ISREG(existing.st_mode)) mode = existing.st_mode & 07777;  // keep the permissions of the file we replace
  }

  // errno is copied right after each failing call: building the message may clobber it.
  std::string temp_template = directory + "/." + file_name + ".tmp-XXXXXX";
  const int raw_fd = ::mkstemp(temp_template.data());
  if (raw_fd < 0) {
    const int error = errno;
    fail_save(path, "cannot create a temporary file in directory " + quote_name(directory) + ": " + errno_text(error));
  }
  FileDescriptor fd(raw_fd);
  TemporaryFile temporary(temp_template);  // removed on every early exit below, until commit()

  if (::fchmod(fd.get(), mode) != 0) {
    const int error = errno;
    fail_save(path, "cannot set permissions on " + quote_name(temporary.path()) + ": " + errno_text(error));
  }
  if (const int error = write_all(fd.get(), bytes)) {
    fail_save(path, "writing " + std::to_string(bytes.size()) + " bytes to " + quote_name(temporary.path()) +
                        " failed: " + errno_text(error));
  }
  // write(2) leaves no user-space buffer behind (nothing to fflush); fsync pushes the data to the device.
  if (const int error = fsync_retrying(fd.get())) {
    fail_save(path, "fsync of " + quote_name(temporary.path()) + " failed: " + errno_text(error));
  }
  if (const int error = fd.close()) {
    fail_save(path, "closing " + quote_name(temporary.path()) + " failed: " + errno_text(error));
  }
  fault_point("atomic-file.synced");
  if (::rename(temporary.path().c_str(), path.c_str()) != 0) {
    const int error = errno;
    fail_save(path, "renaming " + quote_name(temporary.path()) + " over the target failed: " + errno_text(error));
  }
  temporary.commit();

  // Make the rename itself durable.
  FileDescriptor directory_fd(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (directory_fd.get() < 0) {
    const int error = errno;
    fail_save(path, "the new file is in place, but opening its directory " + quote_name(directory) +
                        " to fsync it failed: " + errno_text(error));
  }
  if (const int error = fsync_retrying(directory_fd.get())) {
    fail_save(path, "the new file is in place, but fsync of its directory " + quote_name(directory) +
                        " failed (the rename may not survive a crash): " + errno_text(error));
  }
}

std::string read_file_bytes(const std::string& path) {
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) {
    const int error = errno;
    throw std::runtime_error("cannot open " + quote_name(path) + ": " + errno_text(error));
  }
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) {
    const int error = errno;
    throw std::runtime_error("cannot stat " + quote_name(path) + ": " + errno_text(error));
  }
  if (!S_ISREG(info.st_mode)) throw std::runtime_error(quote_name(path) + " is not a regular file");
  std::string bytes(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t filled = 0;
  while (filled < bytes.size()) {
    const ssize_t got = ::read(fd.get(), bytes.data() + filled, bytes.size() - filled);
    if (got < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      throw std::runtime_error("reading " + quote_name(path) + " failed at byte offset " + std::to_string(filled) +
                               ": " + errno_text(error));
    }
    if (got == 0) break;  // the file shrank under us; callers' length checks report it
    filled += static_cast<std::size_t>(got);
  }
  bytes.resize(filled);
  return bytes;
}

}  // namespace motion
