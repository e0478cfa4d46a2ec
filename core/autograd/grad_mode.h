// Whether differentiable ops record the graph (PyTorch's grad mode).
#pragma once

namespace motion {

class GradMode {
 public:
  static bool enabled();
  static void set_enabled(bool enabled);
};

// Scoped switch of grad mode; restores the previous state on exit.
class GradModeGuard {
 public:
  explicit GradModeGuard(bool enabled) : previous_(GradMode::enabled()) { GradMode::set_enabled(enabled); }
  ~GradModeGuard() { GradMode::set_enabled(previous_); }
  GradModeGuard(const GradModeGuard&) = delete;
  GradModeGuard& operator=(const GradModeGuard&) = delete;

 private:
  bool previous_;
};

// Ops inside this scope do not record the graph (inference, optimizer steps).
class NoGradGuard : public GradModeGuard {
 public:
  NoGradGuard() : GradModeGuard(false) {}
};

}  // namespace motion
