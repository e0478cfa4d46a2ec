// HttpEndpoint: one HTTP/1.1 listener of motiond (cpp-httplib, Debian's
// libcpp-httplib). Routes are paths with the methods they accept; a path
// segment written {name} matches 1 to 128 of [A-Za-z0-9._-] and is handed
// to the handler as a parameter;
// every other request gets an answer of our own, never the library's: 404
// for an unknown path, 405 with `Allow` for a known path and another method,
// 400/413/414 for what the parser refuses, 500 when a handler throws. Every
// error body is JSON, {"code": <HTTP status>, "message": "..."}, with the
// client's path escaped and bounded (client_text.h).
//
// Costs are bounded before any work: a fixed set of threads (a connection
// holds one while it is served; when more connections wait than there are
// threads, the newest is served first, so a flood of idle connections delays
// a new request by one request timeout), a read timeout per request (so idle
// connections free their thread), a keep-alive limit, and a body limit
// (larger bodies are refused with 413; the library reads and drops them).
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace motion::server {

struct HttpEndpointOptions {
  std::string listen;             // HOST:PORT (IPv6 as [::1]:PORT); port 0 picks a free one
  int threads = 8;                // connections served at once
  int request_timeout_ms = 5000;  // to receive one request (and between keep-alive requests)
  std::size_t max_body_bytes = std::size_t{1} << 20;
};

struct HttpRequest {
  std::string method;  // GET, HEAD (served by the GET route), POST, ...
  std::string path;
  std::multimap<std::string, std::string> headers;  // names lower-case
  std::string body;
  std::string remote;                             // peer address:port
  std::map<std::string, std::string> parameters;  // the route's {name} segments

  // The first value of a header (name in lower case), or "".
  std::string header(const std::string& lower_case_name) const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // besides Content-Type
};

using HttpHandler = std::function<HttpResponse(const HttpRequest&)>;

// The JSON error body for `status` with `message` (the message is stored as given: escape client text
// first), and the gRPC status's name as "status" when the service answered.
HttpResponse http_error(int status, const std::string& message, const std::string& grpc_status = "");

class HttpEndpoint {
 public:
  explicit HttpEndpoint(HttpEndpointOptions options);
  ~HttpEndpoint();  // stops serving
  HttpEndpoint(const HttpEndpoint&) = delete;
  HttpEndpoint& operator=(const HttpEndpoint&) = delete;

  // Before start(): `method` (GET also answers HEAD) on `path` (exact, or with {name} segments).
  void route(const std::string& method, const std::string& path, HttpHandler handler);

  // Binds and serves on a thread of its own; throws std::runtime_error when it cannot bind.
  void start();
  int port() const { return port_; }
  // Stops accepting, lets the requests being served finish, and joins.
  void stop();

 private:
  struct Route {
    std::vector<std::string> segments;  // "{name}" marks a parameter
    std::map<std::string, HttpHandler> methods;
  };
  // The route whose segments match `path` (parameters filled in), or null.
  const Route* find(const std::string& path, std::map<std::string, std::string>* parameters) const;
  void dispatch(const httplib::Request& req, httplib::Response& res) const;

  HttpEndpointOptions options_;
  std::map<std::string, Route> routes_;  // by the path as registered
  std::unique_ptr<httplib::Server> server_;
  std::thread listener_;
  int port_ = 0;
};

}  // namespace motion::server
