// Opening trial files for the readers: the checks every reader makes before
// it parses (the file exists, is a regular file, is not larger than
// kMaxMocapFileBytes), and the trial id a file gives (its stem). Failures
// throw MocapFormatError naming the path (line and byte offset -1).
#pragma once

#include <fstream>
#include <string>

namespace motion {

// A binary input stream on the file, after the checks above.
std::ifstream open_mocap_file(const std::string& path);
// The whole file, after the checks above.
std::string read_mocap_file_bytes(const std::string& path);
// "dir/P01_T03.csv" -> "P01_T03".
std::string trial_id_from_path(const std::string& path);

}  // namespace motion
