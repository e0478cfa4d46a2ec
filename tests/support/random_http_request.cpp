#include "tests/support/random_http_request.h"

#include <cstdint>
#include <vector>

namespace motion::testing_support {

std::string random_http_request(std::mt19937_64& rng) {
  static const std::vector<std::string> methods = {"GET",     "HEAD",    "POST",     "PUT",     "DELETE",
                                                   "OPTIONS", "PATCH",   "TRACE",    "CONNECT", "PRI",
                                                   "",        "GET GET", "\x01\x02", "G\rET",   "POST\0X"};
  static const std::vector<std::string> paths = {
      "/",    "/metrics", "/echo", "/throws", "*", "", "/metrics?a=%zz", "//", "/../../etc/passwd", "http://h/metrics",
      "/%00", "/\xff\xfe"};
  static const std::vector<std::string> versions = {"HTTP/1.1", "HTTP/1.0", "HTTP/2.0", "HTTP/9", "", "HTTP/1.1 x"};
  auto pick = [&](const std::vector<std::string>& v) { return v[rng() % v.size()]; };
  auto bytes = [&](std::size_t n) {
    std::string s(n, '\0');
    for (auto& c : s) c = static_cast<char>(rng() % 256);
    return s;
  };
  std::string r = pick(methods) + " " + pick(paths);
  if (rng() % 4 == 0) r += bytes(rng() % 64);
  r += " " + pick(versions) + "\r\n";
  const int headers = static_cast<int>(rng() % 6);
  for (int h = 0; h < headers; ++h) {
    switch (rng() % 6) {
      case 0:
        r += "Content-Length: " + std::to_string(static_cast<int64_t>(rng() % 4096) - 100) + "\r\n";
        break;
      case 1:
        r += "Transfer-Encoding: chunked\r\n";
        break;
      case 2:
        r += "Expect: 100-continue\r\n";
        break;
      case 3:
        r += "Content-Length: 18446744073709551616\r\n";
        break;
      case 4:
        r += bytes(rng() % 40) + "\r\n";
        break;
      default:
        r += "X-" + std::to_string(rng() % 100) + ": " + bytes(rng() % 100) + "\r\n";
    }
  }
  if (rng() % 8 != 0) r += "\r\n";
  if (rng() % 2 == 0) r += bytes(rng() % 2048);
  return r;
}

}  // namespace motion::testing_support
