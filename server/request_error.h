// An error a handler returns to the client as a gRPC status: the code and a
// message naming the field and the limit. Thrown by validation and mapped to
// grpc::Status in one place (motion_service.cpp).
#pragma once

#include <grpcpp/support/status.h>

#include <stdexcept>
#include <string>

namespace motion::server {

class RequestError : public std::runtime_error {
 public:
  RequestError(grpc::StatusCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  grpc::StatusCode code() const { return code_; }
  grpc::Status status() const { return grpc::Status(code_, what()); }

 private:
  grpc::StatusCode code_;
};

inline RequestError invalid_argument(const std::string& message) {
  return RequestError(grpc::StatusCode::INVALID_ARGUMENT, message);
}

}  // namespace motion::server
