// HttpEndpoint: every method and path is answered by us (404, 405 with Allow,
// the library's refusals as JSON), bodies and idle connections are bounded,
// a throwing handler is a 500, and thousands of random requests leave it
// serving.
#include "server/http_endpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "tests/support/loopback_http.h"
#include "tests/support/random_http_request.h"

namespace motion::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing_support::http_exchange;
using testing_support::http_get;

class HttpEndpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    HttpEndpointOptions o;
    o.listen = "127.0.0.1:0";
    o.threads = 4;
    o.request_timeout_ms = 300;
    o.max_body_bytes = 1024;
    endpoint_ = std::make_unique<HttpEndpoint>(o);
    endpoint_->route("GET", "/metrics", [](const HttpRequest&) {
      HttpResponse r;
      r.body = "up 1\n";
      return r;
    });
    endpoint_->route("POST", "/echo", [](const HttpRequest& request) {
      HttpResponse r;
      r.body = request.method + " " + request.header("x-probe") + " " + request.body;
      return r;
    });
    endpoint_->route("GET", "/throws", [](const HttpRequest&) -> HttpResponse { throw std::runtime_error("boom"); });
    endpoint_->start();
    port_ = endpoint_->port();
  }

  std::string send(const std::string& request) { return http_exchange(port_, request, 3000); }

  std::unique_ptr<HttpEndpoint> endpoint_;
  int port_ = 0;
};

TEST_F(HttpEndpointTest, ServesItsRoutes) {
  EXPECT_THAT(http_get(port_, "/metrics"), AllOf(StartsWith("HTTP/1.1 200"), HasSubstr("up 1")));
  const std::string head = send("HEAD /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_THAT(head, StartsWith("HTTP/1.1 200"));
  EXPECT_THAT(head, Not(HasSubstr("up 1")));
  EXPECT_THAT(
      send("POST /echo HTTP/1.1\r\nHost: x\r\nX-Probe: p\r\nContent-Length: 5\r\nConnection: close\r\n\r\nhello"),
      AllOf(StartsWith("HTTP/1.1 200"), HasSubstr("POST p hello")));
}

TEST_F(HttpEndpointTest, UnknownPathsAndMethodsGetJsonErrors) {
  for (const char* path : {"/", "/favicon.ico", "/metrics/", "/METRICS", "/metrics/../metrics"}) {
    const std::string reply = http_get(port_, path);
    EXPECT_THAT(reply, StartsWith("HTTP/1.1 404")) << path;
    EXPECT_THAT(reply, HasSubstr("{\"code\":404,\"message\":\"not found: ")) << path;
  }
  for (const char* method : {"POST", "PUT", "DELETE", "OPTIONS", "PATCH"}) {
    const std::string reply =
        send(std::string(method) + " /metrics HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    EXPECT_THAT(reply, StartsWith("HTTP/1.1 405")) << method;
    EXPECT_THAT(reply, HasSubstr("Allow: GET, HEAD")) << method;
    EXPECT_THAT(reply, HasSubstr("\"code\":405")) << method;
  }
  for (const char* method : {"TRACE", "CONNECT"}) {
    EXPECT_THAT(send(std::string(method) + " /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
                StartsWith("HTTP/1.1 405"))
        << method;
  }
  for (const char* method : {"BREW", "get"}) {
    EXPECT_THAT(send(std::string(method) + " /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
                StartsWith("HTTP/1.1 400"))
        << method;
  }
  EXPECT_THAT(send("GET /throws HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
              AllOf(StartsWith("HTTP/1.1 500"), HasSubstr("internal error"), Not(HasSubstr("boom"))));
}

TEST_F(HttpEndpointTest, ClientTextInErrorsIsEscapedAndBounded) {
  // The path is percent-decoded: '/', a newline, "forged", a NUL and 300 letters are 309 bytes.
  const std::string reply = http_get(port_, "/%0Aforged%00" + std::string(300, 'a'));
  EXPECT_THAT(reply, StartsWith("HTTP/1.1 404"));
  EXPECT_THAT(reply, HasSubstr("\\\\nforged\\\\x00"));  // the escaper's \n and \x00, JSON-escaped
  EXPECT_THAT(reply, HasSubstr("... (309 bytes)"));
}

TEST_F(HttpEndpointTest, BodiesUriAndIdleConnectionsAreBounded) {
  EXPECT_THAT(send("POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 100000000\r\n\r\n"),
              AllOf(StartsWith("HTTP/1.1 413"), HasSubstr("\"code\":413")));
  EXPECT_THAT(send("GET /" + std::string(20000, 'x') + " HTTP/1.1\r\nHost: x\r\n\r\n"), StartsWith("HTTP/1.1 414"));
  EXPECT_THAT(send("GET /metrics HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'h') + "\r\n\r\n"),
              Not(StartsWith("HTTP/1.1 200")));
  // More idle connections than threads: each is closed after the request timeout, so a scrape is answered.
  std::vector<int> idle;
  for (int i = 0; i < 8; ++i) idle.push_back(testing_support::connect_loopback(port_));
  EXPECT_THAT(http_get(port_, "/metrics"), StartsWith("HTTP/1.1 200"));
  for (const int fd : idle) ::close(fd);
}

TEST_F(HttpEndpointTest, RandomRequestsLeaveItServing) {
  std::mt19937_64 rng(20261223);
  for (int i = 0; i < 300; ++i) http_exchange(port_, testing_support::random_http_request(rng), 20);
  EXPECT_THAT(http_get(port_, "/metrics"), AllOf(StartsWith("HTTP/1.1 200"), HasSubstr("up 1")));
}

TEST_F(HttpEndpointTest, ASecondEndpointCannotListenOnItsPort) {
  HttpEndpointOptions o;
  o.listen = "127.0.0.1:" + std::to_string(port_);
  HttpEndpoint second(o);
  EXPECT_THROW(second.start(), std::runtime_error);
  EXPECT_THAT(http_get(port_, "/metrics"), HasSubstr("up 1"));
}

TEST(HttpEndpointOptionsTest, RefusesBadAddresses) {
  for (const char* listen : {"", "127.0.0.1", "127.0.0.1:", "127.0.0.1:70000", "127.0.0.1:x1", ":1"}) {
    HttpEndpointOptions o;
    o.listen = listen;
    HttpEndpoint e(o);
    EXPECT_THROW(e.start(), std::runtime_error) << listen;
  }
  HttpEndpointOptions o;
  o.listen = "127.0.0.1:0";
  HttpEndpoint e(o);
  EXPECT_THROW(e.route("GET", "/a b", [](const HttpRequest&) { return HttpResponse{}; }), std::invalid_argument);
  EXPECT_THROW(e.route("TRACE", "/a", [](const HttpRequest&) { return HttpResponse{}; }), std::invalid_argument);
}

}  // namespace
}  // namespace motion::server
