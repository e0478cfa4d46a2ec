// motionctl bench: N concurrent workers for a duration (closed loop, or open
// loop at --rate calls/s) on classify, generate or health, each on its own
// channel (or, with --http, its own keep-alive connection to the HTTP/JSON
// API: the same requests as JSON, each answer parsed into a JSON document with
// simdjson, as a client that reads the numbers does);
// prints throughput (calls/s, and motions or sequences/s) and p50/p90/p99
// latency (client/load_test.h), and with --metrics the server's own split of
// each request's time into queue and compute and its batch sizes, from
// motiond's metrics scraped before and after (client/server_phases.h).
#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include <google/protobuf/util/json_util.h>
#include <simdjson.h>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/load_test.h"
#include "client/server_phases.h"
#include "client/wire_sequence.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/formats/trial_file.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motion/v1/motion.grpc.pb.h"

// After Eigen (through core/): the C library headers cpp-httplib includes define names that Eigen uses.
#include <httplib.h>

namespace motion::client {
namespace {

namespace v1 = motion::v1;
namespace health = grpc::health::v1;

struct BenchOptions {
  int workers = 4;
  double duration_s = 10;
  double rate = 0;
  std::string method = "classify", file, animation;
  double fps = 0;
  std::string http;     // HOST:PORT of the HTTP/JSON API; empty: gRPC
  std::string metrics;  // HOST:PORT of motiond's metrics; empty: not scraped
  uint32_t count = 1;   // generate: motions per call
};

void add_options(CLI::App& bench, BenchOptions& o) {
  bench.add_option("--workers", o.workers, "concurrent workers")->check(CLI::Range(1, 1024))->capture_default_str();
  bench.add_option("--duration", o.duration_s, "seconds")->check(CLI::PositiveNumber)->capture_default_str();
  bench
      .add_option("--method", o.method,
                  "classify, generate, or health (the standard health check: the transport's own cost)")
      ->check(CLI::IsMember({"classify", "generate", "health"}))
      ->capture_default_str();
  bench
      .add_option("--rate", o.rate,
                  "open loop: offer this many calls per second in all, spread over the workers, and time each "
                  "call from its scheduled start when the server falls behind (0: closed loop, each worker "
                  "sends as soon as its last call returns)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bench.add_option("--file", o.file, "trial to classify (default: a synthetic 10 s carry at 119.88 Hz)");
  bench
      .add_option("--animation", o.animation, "generate: also ask for the motion's character animation in this format")
      ->check(CLI::IsMember({"skeleton", "bvh", "glb"}));
  bench.add_option("--fps", o.fps, "generate --animation: its frame rate (default: the server's, 30)");
  bench.add_option("--http", o.http, "HOST:PORT: call the HTTP/JSON API (motiond --http-listen) instead of gRPC");
  bench.add_option("--count", o.count, "generate: motions per call (each call its own seed)")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  bench.add_option("--metrics", o.metrics,
                   "HOST:PORT of motiond's metrics (--metrics-listen): scraped before and after, for the server's "
                   "queue and compute time per request and its batch sizes");
}

// The requests every worker sends (one of them, by --method).
struct BenchRequests {
  v1::ClassifyRequest classify;
  v1::GenerateRequest generate;
  health::HealthCheckRequest health;
};

// Throws when --file cannot be read.
BenchRequests bench_requests(const BenchOptions& o) {
  BenchRequests r;
  if (!o.file.empty()) {
    *r.classify.add_sequences() = to_sequence(read_trial_file(o.file));
  } else {
    SyntheticCarryOptions carry;
    carry.duration_s = 1200 / carry.rate_hz;  // 1,200 frames
    carry.move_start_s = 2;
    carry.move_end_s = 6;
    *r.classify.add_sequences() = to_sequence(make_synthetic_carry(carry));
  }
  (*r.generate.mutable_labels())["weight"] = "heavy";
  (*r.generate.mutable_labels())["balance"] = "balanced";
  r.generate.set_count(o.count);
  if (!o.animation.empty()) {
    v1::AnimationRequest& a = *r.generate.mutable_animation();
    a.add_formats(o.animation == "glb"   ? v1::ANIMATION_FORMAT_GLB
                  : o.animation == "bvh" ? v1::ANIMATION_FORMAT_BVH
                                         : v1::ANIMATION_FORMAT_SKELETON);
    if (o.fps > 0) a.set_frame_rate_hz(o.fps);
  }
  return r;
}

// One unary call; an empty string on success, else "<phrase>: <message>".
template <typename Stub, typename Method, typename Request, typename Response>
std::string unary_call(const Connection& connection, Stub& stub, Method method, const Request& request,
                       Response response) {
  grpc::ClientContext ctx;
  connection.prepare(ctx);
  const grpc::Status s = (stub.*method)(&ctx, request, &response);
  return s.ok() ? std::string() : std::string(code_text(s.error_code())) + ": " + s.error_message();
}

// Worker w's call over HTTP/JSON on a keep-alive connection of its own: the request as JSON, the answer
// parsed into a document (simdjson's DOM, every number converted) as the gRPC worker parses its
// answer into a message.
LoadTestCall http_worker_call(const BenchOptions& o, const BenchRequests& requests) {
  const std::size_t colon = o.http.rfind(':');
  auto http = std::make_shared<httplib::Client>(o.http.substr(0, colon), std::stoi(o.http.substr(colon + 1)));
  http->set_keep_alive(true);
  http->set_tcp_nodelay(true);
  http->set_read_timeout(120, 0);
  const auto json = [](const google::protobuf::Message& m) {
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(m, &out);
    return out;
  };
  const std::string path = o.method == "health" ? "/v1/health" : "/v1/" + o.method;
  const std::string body = o.method == "classify" ? json(requests.classify) : json(requests.generate);
  const std::string method = o.method;
  auto parser = std::make_shared<simdjson::dom::parser>();
  return [http, path, body, method, parser]() -> std::string {
    auto r = method == "health" ? http->Get(path.c_str()) : http->Post(path.c_str(), body, "application/json");
    if (!r) return "HTTP: " + httplib::to_string(r.error());
    if (r->status != 200) return "HTTP " + std::to_string(r->status) + ": " + r->body.substr(0, 200);
    simdjson::dom::element document;
    if (parser->parse(r->body).get(document) != simdjson::SUCCESS) return "HTTP: the answer is not JSON";
    return "";
  };
}

// Worker w's call, on a channel of its own (a separate connection, as an independent client).
LoadTestCall worker_call(const Connection& connection, const BenchOptions& o, const BenchRequests& requests, int w) {
  if (!o.http.empty()) return http_worker_call(o, requests);
  std::shared_ptr<grpc::Channel> channel = connection.channel(w);
  const Connection* c = &connection;
  if (o.method == "health") {
    auto stub = std::shared_ptr(health::Health::NewStub(channel));
    return [c, stub, &requests] {
      return unary_call(*c, *stub, &health::Health::Stub::Check, requests.health, health::HealthCheckResponse());
    };
  }
  auto stub = std::shared_ptr(v1::MotionService::NewStub(channel));
  if (o.method == "classify") {
    return [c, stub, &requests] {
      return unary_call(*c, *stub, &v1::MotionService::Stub::Classify, requests.classify, v1::ClassifyResponse());
    };
  }
  // Every call its own seed (worker w's i-th: w * 2^32 + i), as many players' requests are.
  auto request = std::make_shared<v1::GenerateRequest>(requests.generate);
  request->set_seed(static_cast<uint64_t>(w) << 32);
  return [c, stub, request] {
    const std::string error =
        unary_call(*c, *stub, &v1::MotionService::Stub::Generate, *request, v1::GenerateResponse());
    request->set_seed(request->seed() + 1);
    return error;
  };
}

// A stub's asynchronous unary method (the overload that takes a callback).
template <typename Stub, typename Request, typename Response>
using AsyncMethod = void (Stub::async::*)(grpc::ClientContext*, const Request*, Response*,
                                          std::function<void(grpc::Status)>);

// One asynchronous call after another of `method` (a fresh context, the same response message each time);
// next_request(request) runs when a call has ended, before the next is sent.
template <typename Stub, typename Request, typename Response>
AsyncLoadTestCall async_calls(const Connection& connection, std::unique_ptr<Stub> stub,
                              AsyncMethod<Stub, Request, Response> method, Request request,
                              std::function<void(Request&)> next_request = {}) {
  struct State {
    std::unique_ptr<Stub> stub;
    Request request;
    std::function<void(Request&)> next_request;
    Response response;
    std::unique_ptr<grpc::ClientContext> context;
  };
  auto state = std::make_shared<State>();
  state->stub = std::move(stub);
  state->request = std::move(request);
  state->next_request = std::move(next_request);
  const Connection* c = &connection;
  return [c, state, method](LoadTestDone done) {
    state->context = std::make_unique<grpc::ClientContext>();
    c->prepare(*state->context);
    state->response.Clear();
    auto finished = [state, done = std::move(done)](const grpc::Status& s) {
      if (state->next_request) state->next_request(state->request);
      done(s.ok() ? std::string() : std::string(code_text(s.error_code())) + ": " + s.error_message());
    };
    (state->stub->async()->*method)(state->context.get(), &state->request, &state->response, std::move(finished));
  };
}

// Worker w's calls over gRPC without a thread of their own, on a channel of its own (as worker_call's).
AsyncLoadTestCall async_worker_call(const Connection& connection, const BenchOptions& o, const BenchRequests& requests,
                                    int w) {
  std::shared_ptr<grpc::Channel> channel = connection.channel(w);
  if (o.method == "health") {
    return async_calls<health::Health::Stub, health::HealthCheckRequest, health::HealthCheckResponse>(
        connection, health::Health::NewStub(channel), &health::Health::Stub::async::Check, requests.health);
  }
  using Stub = v1::MotionService::Stub;
  if (o.method == "classify") {
    return async_calls<Stub, v1::ClassifyRequest, v1::ClassifyResponse>(connection, v1::MotionService::NewStub(channel),
                                                                        &Stub::async::Classify, requests.classify);
  }
  // Every call its own seed (worker w's i-th: w * 2^32 + i), as many players' requests are.
  v1::GenerateRequest generate = requests.generate;
  generate.set_seed(static_cast<uint64_t>(w) << 32);
  return async_calls<Stub, v1::GenerateRequest, v1::GenerateResponse>(
      connection, v1::MotionService::NewStub(channel), &Stub::async::Generate, std::move(generate),
      [](v1::GenerateRequest& r) { r.set_seed(r.seed() + 1); });
}

// motiond's metrics at HOST:PORT (empty when they cannot be read: the bench still runs).
MetricSamples scrape(const std::string& address) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos) return {};
  httplib::Client http(address.substr(0, colon), std::atoi(address.c_str() + colon + 1));
  http.set_read_timeout(5, 0);
  const auto r = http.Get("/metrics");
  if (!r || r->status != 200) {
    std::fprintf(stderr, "motionctl: cannot read the metrics at %s\n", address.c_str());
    return {};
  }
  return parse_metric_samples(r->body);
}

void print_result(const BenchOptions& o, LoadTestResult& r) {
  std::vector<double>& latencies = r.latencies_ms;
  const std::string loop =
      o.rate > 0 ? "open loop at " + std::to_string(static_cast<int64_t>(o.rate)) + " /s" : "closed loop";
  const std::string method = o.method + (o.animation.empty() ? "" : " + " + o.animation + " animation");
  const double calls_per_s = static_cast<double>(latencies.size()) / r.elapsed_s;
  std::printf("%s: %d workers, %s, %.1f s: %zu ok, %d failed, %.1f req/s\n", method.c_str(), o.workers, loop.c_str(),
              r.elapsed_s, latencies.size(), r.failed(), calls_per_s);
  if (o.method == "generate") std::printf("  %.1f motions/s (%u per call)\n", calls_per_s * o.count, o.count);
  if (o.method == "classify") std::printf("  %.1f sequences/s (1 per call)\n", calls_per_s);
  if (!latencies.empty()) {
    std::printf("latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", percentile(latencies, 0.5),
                percentile(latencies, 0.9), percentile(latencies, 0.99),
                *std::max_element(latencies.begin(), latencies.end()));
  }
  if (!o.http.empty()) std::printf("  over HTTP/JSON at %s\n", o.http.c_str());
  if (o.rate > 0 && r.behind_schedule > 0) {
    std::printf("  %lld calls sent more than 0.1 ms behind schedule (the server could not keep up)\n",
                static_cast<long long>(r.behind_schedule));
  }
  for (const auto& [k, v] : r.errors) std::printf("  %d x %s\n", v, k.c_str());
}

int bench(const Connection& connection, const BenchOptions& o) {
  BenchRequests requests;
  try {
    requests = bench_requests(o);
  } catch (const std::exception& e) {
    std::cerr << "motionctl: " << e.what() << "\n";
    return kLocalInput;
  }
  LoadTestOptions load;
  load.workers = o.workers;
  load.duration_s = o.duration_s;
  load.rate_per_s = o.rate;
  const MetricSamples before = o.metrics.empty() ? MetricSamples{} : scrape(o.metrics);
  // A closed loop over gRPC sends its calls asynchronously: the bench's threads then wake once per answer
  // instead of each of N threads for each of its own, CPU the server on the same machine keeps.
  LoadTestResult r =
      o.rate == 0 && o.http.empty()
          ? run_async_load_test(load, [&](int w) { return async_worker_call(connection, o, requests, w); })
          : run_load_test(load, [&](int w) { return worker_call(connection, o, requests, w); });
  print_result(o, r);
  if (!o.metrics.empty() && o.method != "health") {
    const std::string method = o.method == "generate" ? "Generate" : "Classify";
    const std::string phases =
        describe(server_phases(before, scrape(o.metrics), method), o.method == "generate" ? "motions" : "sequences");
    std::printf("%s", phases.empty() ? "server: no requests in its metrics\n" : phases.c_str());
  }
  if (r.latencies_ms.empty()) return r.failed() ? kUnavailable : kInternal;
  return kOk;
}

}  // namespace

void add_bench_command(CLI::App& app, const Connection& connection, int& result) {
  auto o = std::make_shared<BenchOptions>();
  auto* command = app.add_subcommand("bench", "load test: N concurrent workers for a duration");
  add_options(*command, *o);
  command->callback([o, &connection, &result] { result = bench(connection, *o); });
}

}  // namespace motion::client
