// A trial whose content cannot be used as given: its frame rate, frame count,
// positions or marker names. It is the caller's input, not a fault of the
// engine, so a server answers it as the client's mistake (INVALID_ARGUMENT)
// and any other exception as an internal error. A std::invalid_argument, so
// callers that catch that see it as before.
#pragma once

#include <stdexcept>

namespace motion {

class InvalidTrial : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace motion
