// Plain HTTP over loopback for the service tests (the metrics and HTTP endpoints).
#pragma once

#include <string>

namespace motion::testing_support {

// A TCP connection to 127.0.0.1:port (the caller closes it), or -1.
int connect_loopback(int port);

// The whole reply (status line, headers, body) to GET `path`, or "" when the connection
// fails or no reply has come within 10 s.
std::string http_get(int port, const std::string& path);

// Sends `request` as it is (any bytes) and returns what came back until the server closed
// the connection or nothing more came for `timeout_ms`; "" when the connection fails.
std::string http_exchange(int port, const std::string& request, int timeout_ms = 10000);

}  // namespace motion::testing_support
