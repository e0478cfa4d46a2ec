#include "tools/motion_lab/interrupt.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>

namespace motion::lab {
namespace {

volatile std::sig_atomic_t g_signal = 0;  // the first signal received
std::atomic<bool> g_installed{false};
std::stop_source g_stop;
std::jthread g_watcher;
void (*g_previous_int)(int) = SIG_DFL;
void (*g_previous_term)(int) = SIG_DFL;

extern "C" void on_signal(int sig) {
  if (g_signal != 0) {
    // The second interrupt: end now, as the default action would.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
}

}  // namespace

StopOnInterrupt::StopOnInterrupt() {
  if (g_installed.exchange(true)) throw std::logic_error("StopOnInterrupt: already installed");
  g_signal = 0;
  g_stop = std::stop_source();
  g_previous_int = std::signal(SIGINT, on_signal);
  g_previous_term = std::signal(SIGTERM, on_signal);
  // request_stop is not async-signal-safe: a watcher thread forwards the flag.
  g_watcher = std::jthread([](std::stop_token done) {
    while (!done.stop_requested()) {
      if (g_signal != 0) {
        g_stop.request_stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
}

StopOnInterrupt::~StopOnInterrupt() {
  g_watcher.request_stop();
  g_watcher.join();
  std::signal(SIGINT, g_previous_int);
  std::signal(SIGTERM, g_previous_term);
  g_installed = false;
}

std::stop_token StopOnInterrupt::token() const { return g_stop.get_token(); }

bool StopOnInterrupt::interrupted() const { return g_signal != 0; }

}  // namespace motion::lab
