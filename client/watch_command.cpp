// motionctl watch FILE [--speed X] [--chunk-ms MS] [--json] [--task T]... [--estimate-interval S] [--point-set P]
// motionctl watch --follow            frames from standard input
// motionctl watch FILE --streams N    N concurrent real-time streams, a latency summary
//
// --follow reads a header line, a JSON object {"frame_rate_hz": 120,
// "marker_names": ["LFHD", ...]} (names as in a raw trial), then one frame
// per line: markers x 3 comma-separated coordinates in metres (x, y, z of
// each marker in the header's order; an empty field is a gap). Each frame is
// sent as it is read.
//
// Output, one line per event as it arrives: the wall time since the stream
// opened, the event, its carry index, and per task the label and its
// probability; --json prints one JSON object per event instead:
//   {"event": "started"|"estimate"|"finished", "carry": 0, "wall_s": 3.2,
//    "start_s": 1.1, "seen_s"|"end_s": ..., "classified_from_s", "classified_to_s",
//    "latency_ms" (finished: wall time from sending the chunk with the
//    carry's last classified frame to the event's arrival), "error",
//    "results": [{"task", "label", "probability"}]}

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/load_test.h"
#include "client/point_set_flag.h"
#include "core/mocap/formats/trial_file.h"
#include "motion/v1/motion.grpc.pb.h"

namespace motion::client {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using Stream = grpc::ClientReaderWriter<v1::ClassifyStreamRequest, v1::ClassifyStreamEvent>;

// A stream's deadline unless --deadline is given: 30 days.
constexpr double kWatchDeadlineS = 30 * 86400.0;

struct WatchOptions {
  std::string file;
  bool follow = false;
  double speed = 1;
  double chunk_ms = 25;
  bool json_lines = false;
  std::vector<std::string> tasks;
  double estimate_interval_s = 0;
  int streams = 1;
  std::string point_set;  // Sequence.point_set; empty: markers
};

// When each frame was sent (wall), so a final result's latency can be measured at the client.
class SendTimes {
 public:
  void sent(int64_t first, int64_t count, Clock::time_point at) {
    std::lock_guard lock(mutex_);
    for (int64_t f = 0; f < count; ++f) times_.push_back(at);
    (void)first;
  }
  // A timed recording's frame times from its first frame: the stream's frames are then at these times.
  void set_frame_times(const std::vector<double>& times_s) {
    std::lock_guard lock(mutex_);
    for (const double t : times_s) frame_times_s_.push_back(t - times_s.front());
  }
  // When the frame at `s` seconds of the stream (frame s x rate at the nominal rate) was sent: for a timed
  // recording, the first sample at or after s, the one the server needed to make that frame.
  std::optional<Clock::time_point> at_time(double s, double rate) const {
    std::lock_guard lock(mutex_);
    int64_t frame = std::llround(s * rate);
    if (!frame_times_s_.empty())
      frame = std::lower_bound(frame_times_s_.begin(), frame_times_s_.end(), s - 1e-6) - frame_times_s_.begin();
    if (frame < 0 || frame >= static_cast<int64_t>(times_.size())) return std::nullopt;
    return times_[static_cast<std::size_t>(frame)];
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Clock::time_point> times_;
  std::vector<double> frame_times_s_;
};

json results_json(const google::protobuf::RepeatedPtrField<v1::TaskResult>& results) {
  json out = json::array();
  for (const auto& r : results) {
    double p = 0;
    for (int i = 0; i < r.classes_size() && i < r.probabilities_size(); ++i)
      if (r.classes(i) == r.label()) p = r.probabilities(i);
    out.push_back({{"task", r.task()}, {"label", r.label()}, {"probability", p}});
  }
  return out;
}

json event_json(const v1::ClassifyStreamEvent& e, double rate, const SendTimes& sent, Clock::time_point arrived) {
  json j;
  if (e.has_carry_started()) {
    j = {{"event", "started"}, {"carry", e.carry_started().carry_index()}, {"start_s", e.carry_started().start_s()}};
  } else if (e.has_estimate()) {
    const auto& s = e.estimate();
    j = {{"event", "estimate"},
         {"carry", s.carry_index()},
         {"start_s", s.start_s()},
         {"seen_s", s.seen_s()},
         {"results", results_json(s.results())}};
  } else {
    const auto& f = e.carry_finished();
    j = {{"event", "finished"},
         {"carry", f.carry_index()},
         {"start_s", f.start_s()},
         {"end_s", f.end_s()},
         {"classified_from_s", f.classified_from_s()},
         {"classified_to_s", f.classified_to_s()},
         {"results", results_json(f.results())}};
    if (!f.error().empty()) j["error"] = f.error();
    if (const auto at = sent.at_time(f.classified_to_s(), rate))
      j["latency_ms"] = std::chrono::duration<double, std::milli>(arrived - *at).count();
  }
  return j;
}

std::string event_text(const json& j, double wall_s) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  out << "[" << wall_s << " s] carry " << j["carry"].get<uint32_t>() << " " << j["event"].get<std::string>();
  const std::string kind = j["event"];
  if (kind == "started") out << " at " << j["start_s"].get<double>() << " s";
  if (kind == "estimate") out << " (seen to " << j["seen_s"].get<double>() << " s)";
  if (kind == "finished") {
    out << " " << j["start_s"].get<double>() << "-" << j["end_s"].get<double>() << " s";
    if (j.contains("latency_ms")) out << " (" << j["latency_ms"].get<double>() << " ms after its last frame was sent)";
    if (j.contains("error")) out << " unclassified: " << j["error"].get<std::string>();
  }
  if (j.contains("results")) {
    out.precision(2);
    for (const auto& r : j["results"])
      out << "  " << r["task"].get<std::string>() << "=" << r["label"].get<std::string>() << " "
          << r["probability"].get<double>();
  }
  return out.str();
}

v1::ClassifyStreamRequest first_request(const Trial& header, const WatchOptions& o) {
  v1::ClassifyStreamRequest r;
  r.mutable_sequence()->set_frame_rate_hz(header.frame_rate_hz);
  r.mutable_sequence()->set_id(header.id);
  for (const auto& n : header.marker_names) r.mutable_sequence()->add_marker_names(n);
  r.mutable_sequence()->set_point_set(o.point_set);
  for (const auto& t : o.tasks) r.add_tasks(t);
  r.set_estimate_interval_s(o.estimate_interval_s);
  return r;
}

void add_frames(v1::ClassifyStreamRequest& r, const Trial& t, int64_t first, int64_t count) {
  const int64_t width = t.markers() * 3;
  auto* seq = r.mutable_sequence();
  seq->set_frames(static_cast<uint32_t>(count));
  seq->mutable_positions()->Reserve(static_cast<int>(count * width));
  for (int64_t i = first * width; i < (first + count) * width; ++i)
    seq->add_positions(static_cast<float>(t.positions[static_cast<std::size_t>(i)]));
  if (!t.timestamps_s.empty())
    for (int64_t f = first; f < first + count; ++f) seq->add_timestamps_s(t.timestamps_s[static_cast<std::size_t>(f)]);
}

// Sends the trial in chunks on its real-time schedule (divided by speed), then closes the stream.
void replay(Stream& stream, const Trial& t, const WatchOptions& o, SendTimes& sent, Clock::time_point opened) {
  const int64_t chunk = std::max<int64_t>(1, std::llround(o.chunk_ms / 1000.0 * t.frame_rate_hz));
  const std::vector<double>& times = t.timestamps_s;
  if (!times.empty()) sent.set_frame_times(times);
  bool first = true;
  for (int64_t f = 0; f < t.frames; f += chunk) {
    const int64_t count = std::min(chunk, t.frames - f);
    // A chunk goes out when its last frame has been "recorded" (at its time, in a timed recording).
    const int64_t last = f + count - 1;
    const double recorded_s = times.empty() ? static_cast<double>(last) / t.frame_rate_hz
                                            : times[static_cast<std::size_t>(last)] - times.front();
    const double due_s = recorded_s / o.speed;
    std::this_thread::sleep_until(opened +
                                  std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due_s)));
    v1::ClassifyStreamRequest r = first ? first_request(t, o) : v1::ClassifyStreamRequest{};
    first = false;
    add_frames(r, t, f, count);
    sent.sent(f, count, Clock::now());
    if (!stream.Write(r)) break;
  }
  stream.WritesDone();
}

// --follow: the header line, then one frame per line from stdin.
void follow(Stream& stream, const WatchOptions& o, SendTimes& sent, double& rate) {
  std::string line;
  if (!std::getline(std::cin, line)) throw std::runtime_error("--follow: no header line on standard input");
  const json header = json::parse(line);
  Trial t;
  t.frame_rate_hz = header.at("frame_rate_hz").get<double>();
  t.marker_names = header.at("marker_names").get<std::vector<std::string>>();
  t.id = "stdin";
  rate = t.frame_rate_hz;
  bool first = true;
  int64_t frame = 0;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    Trial one = Trial::empty(t.marker_names, 1, t.frame_rate_hz);
    std::stringstream fields(line);
    std::string cell;
    for (std::size_t i = 0; i < one.positions.size() && std::getline(fields, cell, ','); ++i)
      if (!cell.empty()) one.positions[i] = std::stod(cell);
    v1::ClassifyStreamRequest r = first ? first_request(t, o) : v1::ClassifyStreamRequest{};
    first = false;
    add_frames(r, one, 0, 1);
    sent.sent(frame++, 1, Clock::now());
    if (!stream.Write(r)) break;
  }
  stream.WritesDone();
}

struct StreamOutcome {
  grpc::Status status;
  int carries = 0;
  std::vector<double> latencies_ms;
};

// One stream: sends (file or stdin) while a reader thread handles every event.
StreamOutcome watch_one(const Connection& connection, int index, const WatchOptions& o, const Trial* trial,
                        bool print) {
  grpc::ClientContext ctx;
  connection.prepare(ctx, connection.deadline_given() ? 0 : kWatchDeadlineS);
  auto stub = v1::MotionService::NewStub(connection.channel(index));
  std::unique_ptr<Stream> stream = stub->ClassifyStream(&ctx);
  const Clock::time_point opened = Clock::now();
  SendTimes sent;
  StreamOutcome outcome;
  std::atomic<double> rate{trial ? trial->frame_rate_hz : 0.0};
  std::thread reader([&] {
    v1::ClassifyStreamEvent e;
    while (stream->Read(&e)) {
      const Clock::time_point now = Clock::now();
      const json j = event_json(e, rate.load(), sent, now);
      if (e.has_carry_finished()) {
        ++outcome.carries;
        if (j.contains("latency_ms")) outcome.latencies_ms.push_back(j["latency_ms"].get<double>());
      }
      if (!print) continue;
      const double wall = std::chrono::duration<double>(now - opened).count();
      if (o.json_lines) {
        json line = j;
        line["wall_s"] = wall;
        std::cout << line.dump() << std::endl;
      } else {
        std::cout << event_text(j, wall) << std::endl;
      }
    }
  });
  try {
    if (trial) {
      replay(*stream, *trial, o, sent, opened);
    } else {
      double r = 0;
      follow(*stream, o, sent, r);
      rate = r;
    }
  } catch (...) {
    ctx.TryCancel();
    reader.join();
    stream->Finish();
    throw;
  }
  reader.join();
  outcome.status = stream->Finish();
  return outcome;
}

// --streams N: N concurrent replays of the trial, each starting 1/N of a second apart; a summary.
int watch_many(const Connection& connection, const WatchOptions& o, const Trial& trial) {
  std::vector<StreamOutcome> outcomes(static_cast<std::size_t>(o.streams));
  std::vector<std::thread> threads;
  for (int i = 0; i < o.streams; ++i) {
    threads.emplace_back([&, i] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1000 * i / o.streams));
      outcomes[static_cast<std::size_t>(i)] = watch_one(connection, i, o, &trial, false);
    });
  }
  for (auto& t : threads) t.join();
  std::vector<double> latencies;
  int failed = 0, rc = 0, carries_min = 1 << 30, carries_max = 0;
  for (const auto& out : outcomes) {
    latencies.insert(latencies.end(), out.latencies_ms.begin(), out.latencies_ms.end());
    carries_min = std::min(carries_min, out.carries);
    carries_max = std::max(carries_max, out.carries);
    if (!out.status.ok()) {
      ++failed;
      rc = report(out.status);
    }
  }
  std::printf(
      "%d streams at %.3gx real time: %d failed; carries per stream %d..%d; final result %zu carries, "
      "latency after the last classified frame was sent p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
      o.streams, o.speed, failed, carries_min, carries_max, latencies.size(), percentile(latencies, 0.5),
      percentile(latencies, 0.99), latencies.empty() ? 0.0 : *std::max_element(latencies.begin(), latencies.end()));
  return rc;
}

}  // namespace

void add_watch_command(CLI::App& app, const Connection& connection, int& result) {
  auto o = std::make_shared<WatchOptions>();
  CLI::App* cmd = app.add_subcommand("watch", "replay a recording (or stdin frames) as a live ClassifyStream");
  cmd->add_option("file", o->file, "Vicon CSV, C3D or trial JSON recording");
  cmd->add_flag("--follow", o->follow,
                "read frames from standard input: a JSON header line {\"frame_rate_hz\", \"marker_names\"}, then "
                "one line of comma-separated x,y,z per marker per frame (metres, empty = gap)");
  cmd->add_option("--speed", o->speed, "replay this many times faster than real time")->check(CLI::Range(0.01, 1e6));
  cmd->add_option("--chunk-ms", o->chunk_ms, "milliseconds of recording per chunk sent")
      ->check(CLI::Range(1.0, 60000.0));
  cmd->add_flag("--json", o->json_lines, "one JSON object per event");
  cmd->add_option("--task", o->tasks, "weight, balance, strategy (default: all served)");
  cmd->add_option("--estimate-interval", o->estimate_interval_s, "seconds of carry between estimates (0: 0.25)");
  add_point_set_option(*cmd, o->point_set, "the recording's");
  cmd->add_option("--streams", o->streams, "replay the file on this many concurrent streams; print a summary")
      ->check(CLI::Range(1, 4096));
  cmd->callback([&connection, o, &result] {
    if (o->follow == !o->file.empty()) throw CLI::ValidationError("watch", "give a FILE or --follow (not both)");
    if (o->follow) {
      const StreamOutcome out = watch_one(connection, 0, *o, nullptr, true);
      result = report(out.status);
      return;
    }
    const Trial trial = read_trial_file(o->file);
    if (o->streams > 1) {
      result = watch_many(connection, *o, trial);
      return;
    }
    const StreamOutcome out = watch_one(connection, 0, *o, &trial, true);
    result = report(out.status);
  });
}

}  // namespace motion::client
