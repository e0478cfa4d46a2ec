#include "server/http_endpoint.h"

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "server/client_text.h"

namespace motion::server {
namespace {

// HOST:PORT or [IPV6]:PORT; throws std::runtime_error naming the address.
std::pair<std::string, int> host_and_port(const std::string& listen) {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) {
    throw std::runtime_error("'" + listen + "' is not HOST:PORT");
  }
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  int port = -1;
  try {
    std::size_t used = 0;
    port = std::stoi(listen.substr(colon + 1), &used);
    if (used != listen.size() - colon - 1) port = -1;
  } catch (const std::exception&) {
    port = -1;
  }
  if (port < 0 || port > 65535) throw std::runtime_error("'" + listen + "': the port must be 0-65535");
  return {host, port};
}

constexpr std::size_t kMaxParameterBytes = 128;

bool parameter_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t end = std::min(path.find('/', begin), path.size());
    out.push_back(path.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

// A route path as a regular expression (its {name} segments as groups); paths hold [A-Za-z0-9/_.:-{}] only.
std::string route_pattern(const std::string& path) {
  std::string out;
  bool first = true;
  for (const std::string& segment : split_path(path)) {
    if (!first) out += '/';
    first = false;
    if (segment.size() > 2 && segment.front() == '{' && segment.back() == '}') {
      out += "([A-Za-z0-9._-]+)";
      continue;
    }
    for (const char c : segment) {
      if (c == '.') {
        out += "\\.";
      } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':') {
        out += c;
      } else {
        throw std::invalid_argument("http route '" + path +
                                    "': only letters, digits, {name} and / _ . : - are allowed");
      }
    }
  }
  return out;
}

std::string allowed_methods(const std::map<std::string, HttpHandler>& methods) {
  std::string out;
  for (const auto& [method, handler] : methods) {
    if (!out.empty()) out += ", ";
    out += method;
    if (method == "GET") out += ", HEAD";
  }
  return out;
}

void write(const HttpResponse& reply, httplib::Response& res) {
  res.status = reply.status;
  for (const auto& [name, value] : reply.headers) res.set_header(name, value);
  res.set_content(reply.body, reply.content_type);
}

// The library's own refusals (bad request line, body or URI too long), in our error format.
std::string library_error_message(int status) {
  switch (status) {
    case 400:
      return "bad request: the request line or headers could not be parsed";
    case 413:
      return "payload too large: the body exceeds this port's limit";
    case 414:
      return "URI too long";
    default:
      return "the request was refused (HTTP " + std::to_string(status) + ")";
  }
}

// The endpoint's threads. A connection holds a thread while it is served, so
// connections beyond the threads wait here. While they are few they are taken
// in arrival order; once more wait than there are threads (a flood of idle or
// slow connections) the newest is taken first, so a real request that comes
// after a thousand idle connections waits for one request timeout, not for
// all of them (adaptive LIFO). Every connection is still served (or times out)
// in the end: its socket is closed by the library's handler.
class AdaptiveLifoPool final : public httplib::TaskQueue {
 public:
  explicit AdaptiveLifoPool(std::size_t threads) {
    for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
  }
  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(fn));
    }
    ready_.notify_one();
  }
  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping, nothing left
        const bool flooded = jobs_.size() > threads_.size();
        fn = std::move(flooded ? jobs_.back() : jobs_.front());
        if (flooded) {
          jobs_.pop_back();
        } else {
          jobs_.pop_front();
        }
      }
      fn();
    }
  }

  std::vector<std::thread> threads_;
  std::deque<std::function<void()>> jobs_;
  std::mutex mutex_;
  std::condition_variable ready_;
  bool stopping_ = false;
};

}  // namespace

std::string HttpRequest::header(const std::string& lower_case_name) const {
  const auto it = headers.find(lower_case_name);
  return it == headers.end() ? std::string() : it->second;
}

HttpResponse http_error(int status, const std::string& message, const std::string& grpc_status) {
  HttpResponse r;
  r.status = status;
  r.content_type = "application/json";
  nlohmann::json body{{"code", status}, {"message", message}};
  if (!grpc_status.empty()) body["status"] = grpc_status;
  r.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

HttpEndpoint::HttpEndpoint(HttpEndpointOptions options)
    : options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {}

HttpEndpoint::~HttpEndpoint() { stop(); }

void HttpEndpoint::route(const std::string& method, const std::string& path, HttpHandler handler) {
  if (listener_.joinable()) throw std::logic_error("http route added after start");
  const std::string pattern = route_pattern(path);
  auto forward = [this](const httplib::Request& req, httplib::Response& res) { dispatch(req, res); };
  const bool known = routes_.count(path) && routes_.at(path).methods.count(method);
  if (method == "GET") {
    if (!known) server_->Get(pattern, forward);
  } else if (method == "POST") {
    if (!known) server_->Post(pattern, forward);
  } else if (method == "PUT") {
    if (!known) server_->Put(pattern, forward);
  } else if (method == "DELETE") {
    if (!known) server_->Delete(pattern, forward);
  } else if (method == "PATCH") {
    if (!known) server_->Patch(pattern, forward);
  } else {
    throw std::invalid_argument("http route: method '" + method + "' is not routable");
  }
  Route& route = routes_[path];
  route.segments = split_path(path);
  route.methods[method] = std::move(handler);
}

const HttpEndpoint::Route* HttpEndpoint::find(const std::string& path,
                                              std::map<std::string, std::string>* parameters) const {
  if (const auto exact = routes_.find(path); exact != routes_.end()) return &exact->second;
  const std::vector<std::string> segments = split_path(path);
  for (const auto& [name, route] : routes_) {
    if (route.segments.size() != segments.size()) continue;
    std::map<std::string, std::string> found;
    bool match = true;
    for (std::size_t i = 0; match && i < segments.size(); ++i) {
      const std::string& want = route.segments[i];
      if (want.size() > 2 && want.front() == '{' && want.back() == '}') {
        const std::string& got = segments[i];
        match = !got.empty() && got.size() <= kMaxParameterBytes &&
                std::all_of(got.begin(), got.end(), parameter_character);
        found[want.substr(1, want.size() - 2)] = got;
      } else {
        match = want == segments[i];
      }
    }
    if (match) {
      if (parameters) *parameters = std::move(found);
      return &route;
    }
  }
  return nullptr;
}

// Unknown paths and methods are answered before the body is read; a known
// route goes on to the library, which reads the body (within the limit) and
// calls dispatch().
void HttpEndpoint::start() {
  const auto [host, port] = host_and_port(options_.listen);
  const int threads = std::max(1, options_.threads);
  server_->new_task_queue = [threads] { return new AdaptiveLifoPool(static_cast<std::size_t>(threads)); };
  const int timeout_ms = std::max(1, options_.request_timeout_ms);
  server_->set_read_timeout(std::chrono::milliseconds(timeout_ms));
  server_->set_write_timeout(std::chrono::milliseconds(timeout_ms));
  server_->set_keep_alive_timeout(std::max<time_t>(1, (timeout_ms + 999) / 1000));
  server_->set_keep_alive_max_count(100);
  server_->set_payload_max_length(options_.max_body_bytes);
  server_->set_tcp_nodelay(true);  // an answer's last segment goes out at once, not after the peer's delayed ACK
  // SO_REUSEADDR only: the library's default, SO_REUSEPORT, lets a second process bind the
  // same port and take half its connections; this way that process gets "cannot listen".
  server_->set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const Route* route = find(req.path, nullptr);
    if (!route) {
      write(http_error(404, "not found: " + client_text(req.path)), res);
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::string method = req.method == "HEAD" ? "GET" : req.method;
    if (!route->methods.count(method)) {
      HttpResponse reply =
          http_error(405, "method " + client_text(req.method) + " is not allowed on " + client_text(req.path));
      reply.headers.emplace_back("Allow", allowed_methods(route->methods));
      write(reply, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server_->set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;  // an answer of ours
    write(http_error(res.status, library_error_message(res.status)), res);
    return httplib::Server::HandlerResponse::Handled;
  }));
  server_->set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr error) {
    std::string what = "an exception that is not std::exception";
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("http {} {}: internal error: {}", req.method, client_text(req.path), what);
    write(http_error(500, "internal error; the server log has the details"), res);
  });
  const bool bound = port == 0 ? (port_ = server_->bind_to_any_port(host)) > 0 : server_->bind_to_port(host, port);
  if (!bound) throw std::runtime_error("cannot listen on '" + options_.listen + "'");
  if (port != 0) port_ = port;
  listener_ = std::thread([this] { server_->listen_after_bind(); });
}

void HttpEndpoint::stop() {
  if (!listener_.joinable()) return;
  server_->stop();
  listener_.join();
}

void HttpEndpoint::dispatch(const httplib::Request& req, httplib::Response& res) const {
  const std::string method = req.method == "HEAD" ? "GET" : req.method;
  HttpRequest request;
  const Route* route = find(req.path, &request.parameters);
  if (!route || !route->methods.count(method))
    return write(http_error(404, "not found: " + client_text(req.path)), res);
  const HttpHandler& handler = route->methods.at(method);
  request.method = req.method;
  request.path = req.path;
  for (const auto& [name, value] : req.headers) {
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    request.headers.emplace(std::move(lower), value);
  }
  request.body = req.body;
  request.remote = req.remote_addr + ":" + std::to_string(req.remote_port);
  write(handler(request), res);
}

}  // namespace motion::server
