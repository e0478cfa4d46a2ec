// Ctrl-C (SIGINT) and SIGTERM during a motion-lab training command: the
// first one asks the training loop to stop cleanly at the next step (the
// command then saves what it has: a .ckpt --out as usual, a model folder's
// <folder>/interrupted.ckpt, published as a version only with
// --publish-interrupted; publish_target.h); a second one ends the process at
// once with the usual exit status of the signal.
#pragma once

#include <stop_token>

namespace motion::lab {

class StopOnInterrupt {
 public:
  StopOnInterrupt();   // installs the handlers (one instance at a time)
  ~StopOnInterrupt();  // restores the previous handlers
  StopOnInterrupt(const StopOnInterrupt&) = delete;
  StopOnInterrupt& operator=(const StopOnInterrupt&) = delete;

  std::stop_token token() const;
  bool interrupted() const;
};

}  // namespace motion::lab
