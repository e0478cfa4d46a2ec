#include "tools/motion_lab/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace motion::lab {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), tty_(::isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(std::size_t done, std::size_t total, const std::string& extra) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int percent = static_cast<int>(fraction * 100);
  if (!tty_ && percent < last_percent_ + 5 && done != total) return;
  last_percent_ = percent;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
  std::fprintf(stderr, "%s%s [%s] %zu/%zu  %.1f s, ETA %.1f s  %s%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(),
               done, total, elapsed, eta, extra.c_str(), tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish(const std::string& message) {
  if (finished_) return;
  finished_ = true;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s: done in %.1f s %s\n", tty_ ? "\r\033[K" : "", label_.c_str(), elapsed, message.c_str());
}

}  // namespace motion::lab
