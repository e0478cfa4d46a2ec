// The error every mocap reader throws for malformed input: what is wrong, in
// which file, and where (line for text formats, byte offset for binary ones).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace motion {

class MocapFormatError : public std::runtime_error {
 public:
  // line / byte_offset: -1 when not applicable.
  MocapFormatError(const std::string& source, int64_t line, int64_t byte_offset, const std::string& what)
      : std::runtime_error(compose(source, line, byte_offset, what)),
        source_(source),
        line_(line),
        byte_offset_(byte_offset) {}

  const std::string& source() const { return source_; }
  int64_t line() const { return line_; }
  int64_t byte_offset() const { return byte_offset_; }

 private:
  static std::string compose(const std::string& source, int64_t line, int64_t byte_offset, const std::string& what) {
    // Built with append() only: GCC 12 reports a false -Wrestrict for `s += "x" + std::to_string(...)`.
    std::string s = source;
    if (line >= 0) s.append(":").append(std::to_string(line));
    if (byte_offset >= 0) s.append(" (byte ").append(std::to_string(byte_offset)).append(")");
    s.append(": ").append(what);
    return s;
  }
  std::string source_;
  int64_t line_;
  int64_t byte_offset_;
};

}  // namespace motion
