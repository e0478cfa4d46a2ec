// motion-adversary: a hostile client against a live motiond on loopback
// (scripts/adversarial.sh starts one). Each case prints what it tried, what
// it saw and "ok" or "FAIL"; the exit status is the number of failed cases.
// The server must run with --insecure-admin (Train and UpdateModelVersions
// are tried) on a copy of a model repository (versions are changed), and its
// pid is given so its memory can be read from /proc.
#include <grpcpp/grpcpp.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/mocap/dataset/synthetic_carry.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motion/v1/motion.grpc.pb.h"
#include "server/convert.h"
#include "server/status_code_name.h"
#include "tests/support/loopback_http.h"
#include "tests/support/random_http_request.h"

namespace motion::adversary {
namespace {

using Clock = std::chrono::steady_clock;
namespace v1 = motion::v1;

struct Target {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::MotionService::Stub> stub;
  int metrics_port = 0;
  int http_port = 0;
  int pid = 0;
  double idle_timeout_s = 2;
};

int failures = 0;

void report(const std::string& name, const std::string& tried, const std::string& saw, bool ok) {
  std::printf("== %s\n   tried: %s\n   saw:   %s\n   -> %s\n", name.c_str(), tried.c_str(), saw.c_str(),
              ok ? "ok" : "FAIL");
  std::fflush(stdout);
  if (!ok) ++failures;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A field of /proc/PID/status in MiB (VmRSS, VmHWM).
double proc_mib(int pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;
  }
  return -1;
}

void reset_peak_rss(int pid) { std::ofstream("/proc/" + std::to_string(pid) + "/clear_refs") << "5"; }

void deadline(grpc::ClientContext& ctx, int seconds = 60) {
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
}

bool has_control_bytes(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

std::string status_text(const grpc::Status& s) {
  std::string out = server::status_code_enum_name(s.error_code());
  if (!s.error_message().empty()) out += " '" + s.error_message() + "'";
  return out;
}

bool healthy(Target& t, double* latency_ms = nullptr) {
  auto stub = grpc::health::v1::Health::NewStub(t.channel);
  grpc::ClientContext ctx;
  deadline(ctx, 5);
  grpc::health::v1::HealthCheckResponse r;
  const auto t0 = Clock::now();
  const bool ok = stub->Check(&ctx, {}, &r).ok() && r.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  if (latency_ms) *latency_ms = seconds_since(t0) * 1e3;
  return ok;
}

// A session of carries (moving 10 s, still 5 s) of `frames` frames at 119.88 Hz.
Trial carries(int64_t frames) {
  Trial session;
  for (uint64_t seed = 1; session.frames < frames; ++seed) {
    SyntheticCarryOptions o;
    o.seed = seed;
    o.duration_s = 15;
    o.move_start_s = 1;
    o.move_end_s = 11;
    o.bowl_end = o.bowl_start + Eigen::Vector3d(6.0, 0.0, 0.0);  // 0.6 m/s on average
    const Trial t = make_synthetic_carry(o);
    if (session.frames == 0) {
      session = t;
    } else {
      session.frames += t.frames;
      session.positions.insert(session.positions.end(), t.positions.begin(), t.positions.end());
    }
  }
  session.positions.resize(static_cast<std::size_t>(frames * session.markers() * 3));
  session.frames = frames;
  session.id = "adversary";
  return session;
}

// ------------------------------------------------------------------ the HTTP ports

// Health checks every 10 ms until `stop`; the p99 latency in ms.
double health_p99_while(Target& t, const std::function<void()>& work) {
  std::atomic<bool> stop{false};
  std::vector<double> latencies;
  std::thread probe([&] {
    while (!stop) {
      double ms = 0;
      healthy(t, &ms);
      latencies.push_back(ms);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  work();
  stop = true;
  probe.join();
  if (latencies.empty()) return 0;
  std::sort(latencies.begin(), latencies.end());
  return latencies[std::min(latencies.size() - 1, latencies.size() * 99 / 100)];
}

void random_http_requests(Target& t, int port, const std::string& which, int count) {
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  const auto t0 = Clock::now();
  for (int w = 0; w < 8; ++w) {
    threads.emplace_back([&, w] {
      std::mt19937_64 rng(1000 + static_cast<uint64_t>(w));
      while (next++ < count)
        testing_support::http_exchange(t.metrics_port, testing_support::random_http_request(rng), 10);
    });
  }
  for (auto& th : threads) th.join();
  const std::string scrape = testing_support::http_get(t.metrics_port, "/metrics");
  const std::string api = testing_support::http_get(t.http_port, "/v1/health");
  const bool ok = scrape.find("200 OK") != std::string::npos && api.find("200 OK") != std::string::npos && healthy(t);
  char saw[200];
  std::snprintf(saw, sizeof saw, "%.1f s; afterwards GET /metrics %s, GET /v1/health %s, gRPC health %s",
                seconds_since(t0), scrape.find("200 OK") != std::string::npos ? "200" : "failed",
                api.find("200 OK") != std::string::npos ? "200" : "failed", healthy(t) ? "SERVING" : "not serving");
  report(which + " port: random requests",
         std::to_string(count) + " random requests (methods, paths, headers, bodies) from 8 connections at a time", saw,
         ok);
  for (const std::string path : {"/favicon.ico", "/metrics/../etc"}) {
    const std::string reply = testing_support::http_get(port, path);
    report(which + " port: GET " + path, "GET " + path, reply.substr(0, reply.find("\r\n")),
           reply.rfind("HTTP/1.1 404", 0) == 0 && healthy(t));
  }
}

// ------------------------------------------------------------------ the HTTP/JSON API

std::string status_line(const std::string& reply) { return reply.substr(0, reply.find("\r\n")); }

std::string post(const std::string& path, const std::string& type, const std::string& body) {
  return "POST " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: " + type +
         "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

void http_bodies(Target& t) {
  const std::string malformed = "{\"count\": " + std::string(1 << 20, '[');
  std::string reply = testing_support::http_exchange(t.http_port, post("/v1/generate", "application/json", malformed));
  report("HTTP: 1 MB of malformed JSON", "POST /v1/generate with 1 MiB of '['", status_line(reply),
         reply.rfind("HTTP/1.1 400", 0) == 0 && reply.find("INVALID_ARGUMENT") != std::string::npos);
  reply = testing_support::http_exchange(t.http_port, post("/v1/generate", "text/xml", "<count>1</count>"));
  report("HTTP: a wrong content type", "POST /v1/generate as text/xml", status_line(reply),
         reply.rfind("HTTP/1.1 415", 0) == 0);
  // A 100 MB body, as a client would send it: the length first, then bytes until the server stops taking them.
  const double before = proc_mib(t.pid, "VmRSS");
  const int fd = testing_support::connect_loopback(t.http_port);
  const std::string head =
      "POST /v1/classify HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: 104857600\r\n\r\n";
  ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
  const std::string block(1 << 16, ' ');
  std::size_t sent = 0;
  timeval tv{0, 200000};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  while (sent < (std::size_t{100} << 20)) {
    const ssize_t n = ::send(fd, block.data(), block.size(), MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  char buf[512] = {0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const ssize_t got = ::recv(fd, buf, sizeof buf - 1, 0);
  ::close(fd);
  const std::string answer = got > 0 ? status_line(std::string(buf, static_cast<std::size_t>(got))) : "(closed)";
  char saw[200];
  std::snprintf(saw, sizeof saw, "%s after %.1f MiB were taken; RSS %+.1f MiB", answer.c_str(),
                static_cast<double>(sent) / (1 << 20), proc_mib(t.pid, "VmRSS") - before);
  report("HTTP: a 100 MB body", "POST /v1/classify with Content-Length 104857600 and the bytes", saw,
         answer.rfind("HTTP/1.1 413", 0) == 0 && proc_mib(t.pid, "VmRSS") - before < 64);
}

// Connections that send nothing or a header a byte at a time: the gRPC side serves meanwhile; HTTP answers
// again once the request timeout has closed them.
void http_idle_connections(Target& t, int count, double request_timeout_s) {
  const double before = proc_mib(t.pid, "VmRSS");
  std::vector<int> fds;
  for (int i = 0; i < count; ++i) {
    const int fd = testing_support::connect_loopback(t.http_port);
    if (fd < 0) break;
    if (i % 2 == 1) ::send(fd, "POST /v1/generate HTTP/1.1\r\nX-Slow: ", 36, MSG_NOSIGNAL);  // slow loris
    fds.push_back(fd);
  }
  const auto opened = Clock::now();
  const double p99 = health_p99_while(t, [&] {
    while (seconds_since(opened) < 2) {
      for (std::size_t i = 1; i < fds.size(); i += 2) ::send(fds[i], "a", 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  });
  const double held = proc_mib(t.pid, "VmRSS") - before;
  bool answered = false;
  const auto t0 = Clock::now();
  while (!answered && seconds_since(t0) < 3 * request_timeout_s + 10) {
    const std::string reply = testing_support::http_exchange(
        t.http_port, "GET /v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 2000);
    answered = reply.rfind("HTTP/1.1 200", 0) == 0;
  }
  const double waited = seconds_since(t0);
  for (const int fd : fds) ::close(fd);
  char saw[240];
  std::snprintf(saw, sizeof saw,
                "%zu open; gRPC health p99 %.1f ms meanwhile; RSS %+.1f MiB; HTTP answered %.1f s "
                "later",
                fds.size(), p99, held, waited);
  report("HTTP: idle and slow-loris connections",
         std::to_string(count) + " connections, half sending nothing, half a header byte every 0.5 s", saw,
         static_cast<int>(fds.size()) == count && p99 < 50 && held < 64 && answered &&
             waited <= 2 * request_timeout_s + 1);
}

// ------------------------------------------------------------------ tasks

void tasks(Target& t) {
  for (int copies : {60000, 70000}) {
    v1::ClassifyRequest r;
    *r.add_sequences() = server::to_sequence(make_synthetic_carry());
    for (int i = 0; i < copies; ++i) r.add_tasks("weight");
    grpc::ClientContext ctx;
    deadline(ctx);
    v1::ClassifyResponse response;
    const grpc::Status s = t.stub->Classify(&ctx, r, &response);
    report("Classify: repeated tasks", "tasks = [\"weight\"] x " + std::to_string(copies), status_text(s),
           s.error_code() == grpc::StatusCode::INVALID_ARGUMENT && s.error_message().rfind("tasks: ", 0) == 0);
  }
  grpc::ClientContext ctx;
  deadline(ctx);
  auto stream = t.stub->ClassifyStream(&ctx);
  v1::ClassifyStreamRequest first;
  *first.mutable_sequence() = server::to_sequence(make_synthetic_carry());
  for (int i = 0; i < 20000; ++i) first.add_tasks("weight");
  const auto t0 = Clock::now();
  stream->Write(first);
  stream->WritesDone();
  v1::ClassifyStreamEvent e;
  int events = 0;
  while (stream->Read(&e)) ++events;
  const grpc::Status s = stream->Finish();
  report("ClassifyStream: repeated tasks", "chunk[0].tasks = [\"weight\"] x 20000",
         status_text(s) + ", " + std::to_string(events) + " events in " + std::to_string(seconds_since(t0)) + " s",
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT && events == 0);
}

// ------------------------------------------------------------------ versions

grpc::Status update_versions(Target& t, const v1::UpdateModelVersionsRequest& r) {
  grpc::ClientContext ctx;
  deadline(ctx);
  v1::UpdateModelVersionsResponse response;
  return t.stub->UpdateModelVersions(&ctx, r, &response);
}

void versions(Target& t) {
  grpc::ClientContext ctx;
  deadline(ctx);
  v1::ListModelsResponse models;
  t.stub->ListModels(&ctx, {}, &models);
  const v1::ModelInfo* model = nullptr;
  for (const auto& m : models.models())
    if (m.name() == "classifier-balance") model = &m;
  if (!model) return report("UpdateModelVersions", "ListModels", "no classifier-balance", false);
  v1::UpdateModelVersionsRequest all;
  all.set_model(model->name());
  for (int64_t v : model->versions()) all.add_unserve(v);
  grpc::Status s = update_versions(t, all);
  report("UpdateModelVersions: unserve every version", "unserve: every version of classifier-balance", status_text(s),
         s.error_code() == grpc::StatusCode::FAILED_PRECONDITION);
  v1::UpdateModelVersionsRequest missing;
  missing.set_model(model->name());
  missing.add_unserve(999);
  s = update_versions(t, missing);
  report("UpdateModelVersions: a version not on disk", "unserve: [999]", status_text(s),
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  missing.clear_unserve();
  missing.add_serve(-5);
  missing.add_serve(999);
  s = update_versions(t, missing);
  report("UpdateModelVersions: not version numbers", "serve: [-5, 999]", status_text(s),
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
  v1::UpdateModelVersionsRequest name;
  name.set_model(std::string(150, 'm') + "\n" + std::string(1, '\0') + std::string(148, 'n'));
  s = update_versions(t, name);
  report("UpdateModelVersions: a hostile model name", "model: 300 bytes with a newline and a NUL", status_text(s),
         s.error_code() == grpc::StatusCode::NOT_FOUND && !has_control_bytes(s.error_message()) &&
             s.error_message().size() < 200);
}

// ------------------------------------------------------------------ Train, Generate: numbers and strings

grpc::Status train(Target& t, const v1::TrainRequest& r, double* seconds) {
  grpc::ClientContext ctx;
  deadline(ctx, 30);
  const auto t0 = Clock::now();
  auto reader = t.stub->Train(&ctx, r);
  v1::TrainEvent e;
  while (reader->Read(&e)) {
  }
  const grpc::Status s = reader->Finish();
  *seconds = seconds_since(t0);
  return s;
}

void numbers_and_strings(Target& t) {
  for (uint32_t held_out : {4294967295u, 2147483648u}) {
    v1::TrainRequest r;
    r.set_target("balance");
    r.mutable_simulated();
    r.mutable_classifier()->set_split("participants");
    r.mutable_classifier()->set_held_out_participants(held_out);
    double seconds = 0;
    const grpc::Status s = train(t, r, &seconds);
    report("Train: held_out_participants", "classifier.held_out_participants = " + std::to_string(held_out),
           status_text(s) + " after " + std::to_string(seconds) + " s",
           s.error_code() == grpc::StatusCode::INVALID_ARGUMENT &&
               s.error_message().find("classifier.held_out_participants") != std::string::npos && seconds < 1);
  }
  v1::TrainRequest split;
  split.set_target("balance");
  split.mutable_simulated();
  split.mutable_classifier()->set_split("x\n" + std::string(1022, 'y'));
  double seconds = 0;
  grpc::Status s = train(t, split, &seconds);
  report("Train: a hostile split name", "classifier.split: 1 KB with a newline", status_text(s),
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT && !has_control_bytes(s.error_message()) &&
             s.error_message().size() < 200);
  v1::TrainRequest dropout;
  dropout.set_target("balance");
  dropout.mutable_simulated();
  dropout.mutable_classifier()->set_dropout(0.9500000001);
  s = train(t, dropout, &seconds);
  report("Train: a number just past its limit", "classifier.dropout = 0.9500000001", status_text(s),
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT &&
             s.error_message().find("(got 0.9500000001)") != std::string::npos);
  v1::GenerateRequest g;
  (*g.mutable_labels())["weight"] = "heavy";
  (*g.mutable_labels())["balance"] = "balanced";
  g.set_count(1);
  g.set_output_frame_rate_hz(1e-300);
  grpc::ClientContext ctx;
  deadline(ctx);
  v1::GenerateResponse response;
  s = t.stub->Generate(&ctx, g, &response);
  report("Generate: a vanishing output rate", "output_frame_rate_hz = 1e-300", status_text(s),
         s.error_code() == grpc::StatusCode::INVALID_ARGUMENT &&
             s.error_message().find("(got 1e-300)") != std::string::npos);
}

// ------------------------------------------------------------------ ClassifyStream's worst

void longest_chunk(Target& t, uint32_t frames) {
  const Trial session = carries(frames);
  v1::ClassifyStreamRequest chunk;
  *chunk.mutable_sequence() = server::to_sequence(session);
  chunk.set_estimate_interval_s(0.05);
  const double before = proc_mib(t.pid, "VmRSS");
  reset_peak_rss(t.pid);
  int events = 0;
  grpc::Status status;
  const auto t0 = Clock::now();
  const double p99 = health_p99_while(t, [&] {
    grpc::ClientContext ctx;
    deadline(ctx, 120);
    auto stream = t.stub->ClassifyStream(&ctx);
    stream->Write(chunk);
    stream->WritesDone();
    v1::ClassifyStreamEvent e;
    while (stream->Read(&e)) ++events;
    status = stream->Finish();
  });
  const double took_s = seconds_since(t0), added = proc_mib(t.pid, "VmHWM") - before;
  // A health check queued behind the chunk would wait for most of it: the bound is 50 ms, or half
  // the chunk's time when a loaded machine makes that longer.
  const double p99_bound_ms = std::max(50.0, 500 * took_s);
  char saw[256];
  std::snprintf(saw, sizeof saw,
                "%s, %d events in %.1f s; peak RSS %.1f MiB above the %.1f MiB before; health p99 %.1f ms "
                "(bound %.0f)",
                status_text(status).c_str(), events, took_s, added, before, p99, p99_bound_ms);
  report("ClassifyStream: one chunk at the limit",
         "one chunk of " + std::to_string(frames) + " frames (" + std::to_string(chunk.ByteSizeLong() >> 20) +
             " MiB; carries of 10 s at 0.6 m/s, 5 s still) with estimate_interval_s 0.05",
         saw, status.ok() && added <= 64 && p99 < p99_bound_ms);
}

// Writes chunks without ever reading: the stream ends within the idle timeout (+ 1 s) of its last chunk.
void never_reads(Target& t, double seconds) {
  const Trial session = carries(static_cast<int64_t>(seconds * 119.88));
  const double before = proc_mib(t.pid, "VmRSS");
  reset_peak_rss(t.pid);
  grpc::ClientContext ctx;
  auto stream = t.stub->ClassifyStream(&ctx);
  int written = 0;
  const int64_t size = 12;  // 0.1 s
  for (int64_t f = 0; f < session.frames; f += size) {
    Trial part = Trial::empty(session.marker_names, std::min(size, session.frames - f), session.frame_rate_hz);
    std::copy(session.positions.begin() + f * 48, session.positions.begin() + (f + part.frames) * 48,
              part.positions.begin());
    v1::ClassifyStreamRequest r;
    *r.mutable_sequence() = server::to_sequence(part);
    if (f == 0) {
      r.set_estimate_interval_s(0.05);
    } else {
      r.mutable_sequence()->clear_marker_names();
      r.mutable_sequence()->set_frame_rate_hz(0);
    }
    if (!stream->Write(r)) break;
    ++written;
  }
  const auto last = Clock::now();
  bool ended = false;
  while (!ended && seconds_since(last) < t.idle_timeout_s + 5) {
    const std::string m = testing_support::http_get(t.metrics_port, "/metrics");
    ended = m.find("motion_classify_streams_open 0") != std::string::npos;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double took = seconds_since(last);
  const double added = proc_mib(t.pid, "VmHWM") - before;
  ctx.TryCancel();
  stream->Finish();
  char saw[200];
  std::snprintf(saw, sizeof saw,
                "%d chunks taken; the stream ended %.2f s after the last (idle timeout %.1f s); "
                "peak RSS %.1f MiB above the start",
                written, took, t.idle_timeout_s, added);
  report("ClassifyStream: a client that never reads",
         "chunks of 0.1 s of carries for " + std::to_string(static_cast<int>(seconds)) + " s, no read ever", saw,
         ended && took <= t.idle_timeout_s + 1 && added <= 64);
}

// ------------------------------------------------------------------ memory after cancelled Train jobs

void cancelled_trains(Target& t, int jobs) {
  std::vector<double> rss;
  std::string statuses;
  bool all_trained = true;
  const double start = proc_mib(t.pid, "VmRSS");
  for (int j = 0; j < jobs; ++j) {
    v1::TrainRequest r;
    r.set_target("balance");
    r.mutable_simulated()->set_participants(13);
    r.mutable_classifier()->set_epochs(10000);
    grpc::ClientContext ctx;
    deadline(ctx, 300);
    auto reader = t.stub->Train(&ctx, r);
    v1::TrainEvent e;
    bool training = false;
    while (!training && reader->Read(&e)) training = e.has_progress() && e.progress().phase() == "train";
    all_trained = all_trained && training;
    ctx.TryCancel();
    while (reader->Read(&e)) {
    }
    const grpc::Status s = reader->Finish();
    if (j == 0) statuses = status_text(s);
    // The job has ended once the server counts it.
    const std::string want = "motion_train_jobs_total{result=\"cancelled\"} " + std::to_string(j + 1);
    for (int i = 0; i < 600; ++i) {
      if (testing_support::http_get(t.metrics_port, "/metrics").find(want) != std::string::npos) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    rss.push_back(proc_mib(t.pid, "VmRSS"));
  }
  std::string saw =
      "first job " + statuses + "; RSS " + std::to_string(static_cast<int>(start)) + " MiB before, after each job:";
  for (double v : rss) saw += " " + std::to_string(static_cast<int>(v));
  report("Train: cancelled jobs", std::to_string(jobs) + " classifier jobs cancelled in their first epoch", saw,
         all_trained && rss.back() <= rss.front() + 64);
}

}  // namespace
}  // namespace motion::adversary

int main(int argc, char** argv) {
  using namespace motion::adversary;
  CLI::App app{"motion-adversary: hostile requests against a live motiond on loopback"};
  std::string target = "127.0.0.1:50051";
  Target t;
  int http_requests = 10000;
  uint32_t chunk_frames = 80000;
  int train_jobs = 4;
  int idle_connections = 1000;
  double http_timeout_s = 2;
  app.add_option("--target", target, "motiond's gRPC address")->capture_default_str();
  app.add_option("--metrics-port", t.metrics_port, "motiond's metrics port")->required();
  app.add_option("--server-pid", t.pid, "motiond's pid (memory from /proc)")->required();
  app.add_option("--http-port", t.http_port, "motiond's HTTP/JSON port")->required();
  app.add_option("--http-request-timeout", http_timeout_s, "motiond's --http-request-timeout (s)")
      ->capture_default_str();
  app.add_option("--idle-connections", idle_connections, "idle HTTP connections")->capture_default_str();
  app.add_option("--idle-timeout", t.idle_timeout_s, "motiond's --stream-idle-timeout (s)")->capture_default_str();
  app.add_option("--http-requests", http_requests, "random HTTP requests")->capture_default_str();
  app.add_option("--chunk-frames", chunk_frames, "frames of the longest chunk")->capture_default_str();
  app.add_option("--train-jobs", train_jobs, "cancelled Train jobs")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  args.SetMaxReceiveMessageSize(64 << 20);
  t.channel = grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
  t.stub = motion::v1::MotionService::NewStub(t.channel);
  if (!healthy(t)) {
    std::fprintf(stderr, "motion-adversary: %s is not SERVING\n", target.c_str());
    return 100;
  }
  random_http_requests(t, t.metrics_port, "metrics", http_requests);
  random_http_requests(t, t.http_port, "HTTP/JSON", http_requests);
  http_bodies(t);
  http_idle_connections(t, idle_connections, http_timeout_s);
  tasks(t);
  versions(t);
  numbers_and_strings(t);
  longest_chunk(t, chunk_frames);
  never_reads(t, 30);
  cancelled_trains(t, train_jobs);
  const bool alive = healthy(t);
  report("motiond afterwards", "the standard health check", alive ? "SERVING" : "not serving", alive);
  std::printf("motion-adversary: %d case(s) failed\n", failures);
  return failures;
}
