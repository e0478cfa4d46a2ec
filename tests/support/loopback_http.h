// A plain HTTP/1.0 GET over loopback for the service tests (the metrics endpoint).
#pragma once

#include <string>

namespace motion::testing_support {

// A TCP connection to 127.0.0.1:port (the caller closes it), or -1.
int connect_loopback(int port);

// The whole reply (status line, headers, body) to GET `path`, or "" when the connection
// fails or no reply has come within 10 s.
std::string http_get(int port, const std::string& path);

}  // namespace motion::testing_support
