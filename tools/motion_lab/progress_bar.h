// A one-line progress bar on stderr for long work (corpus generation,
// training): "label [#####.....] 42/100  12.3 s, ETA 17.0 s  extra".
// On a terminal it redraws in place; otherwise it prints at most one line
// per 5 % so logs stay short.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace motion::lab {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void update(std::size_t done, std::size_t total, const std::string& extra = "");
  void finish(const std::string& message = "");

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool tty_;
  int last_percent_ = -100;
  bool finished_ = false;
};

}  // namespace motion::lab
