// motionctl's exit codes: 0 success, 1 internal / unknown error, 2 local input
// error (a file that cannot be read or written), 3 server unreachable or
// deadline exceeded, 4 invalid argument, 5 failed precondition (e.g. no
// model), 6 unauthenticated or permission denied, 7 resource exhausted
// (busy), 8 not found, 9 cancelled, 10 not serving (health); CLI usage errors
// use CLI11's codes (>= 100).
#pragma once

#include <grpcpp/grpcpp.h>

namespace motion::client {

enum Exit {
  kOk = 0,
  kInternal = 1,
  kLocalInput = 2,
  kUnavailable = 3,
  kInvalidArgument = 4,
  kFailedPrecondition = 5,
  kUnauthenticated = 6,
  kResourceExhausted = 7,
  kNotFound = 8,
  kCancelled = 9,
  kNotServing = 10,
};

// The exit code of a call's status.
int exit_code(const grpc::Status& s);

// A short phrase for a status code ("server unavailable", "invalid argument").
const char* code_text(grpc::StatusCode c);

// Prints a failed status to stderr ("motionctl: <phrase>: <message>") and
// gives its exit code; kOk for an OK status.
int report(const grpc::Status& s);

}  // namespace motion::client
