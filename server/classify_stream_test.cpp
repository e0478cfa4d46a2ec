// ClassifyStream in process: a stream of several carries gets started,
// estimates and finished events in order with final results equal to
// Classify on the frames they name; malformed chunks, too many streams, the
// buffer limit, cancellation, the idle timeout and shutdown end the stream
// with a status naming the chunk or the limit; the metrics count the carries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "core/io/model_repository.h"
#include "core/mocap/dataset/synthetic_carry.h"
#include "core/sim/corpus.h"
#include "core/sim/session.h"
#include "server/classify_stream.h"
#include "server/convert.h"
#include "server/server.h"
#include "tests/support/classifier_fixtures.h"
#include "tests/support/tracker_fixtures.h"

namespace motion::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Three carries in a row (each synthetic carry ends still for 2.5 s, longer than the merge gap).
// The mean of the body's markers (all but BOWL) in frame f.
Eigen::Vector3d body_centre(const Trial& t, int64_t f) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int64_t m = 0; m + 1 < t.markers(); ++m) sum += Eigen::Vector3d(t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2));
  return sum / static_cast<double>(t.markers() - 1);
}

// Three carries one after the other, each moved to start where the person stood at the end of the last
// (a tracker's joints do not jump between them).
Trial three_carries() {
  Trial session;
  for (uint64_t seed : {11, 12, 13}) {
    SyntheticCarryOptions o;
    o.seed = seed;
    o.duration_s = 6.0;
    Trial t = make_synthetic_carry(o);
    if (session.frames == 0) {
      session = t;
      continue;
    }
    const Eigen::Vector3d offset = body_centre(session, session.frames - 1) - body_centre(t, 0);
    for (int64_t f = 0; f < t.frames; ++f)
      for (int64_t m = 0; m < t.markers(); ++m)
        for (int a = 0; a < 3; ++a) t.at(f, m, a) += offset[a];
    session.frames += t.frames;
    session.positions.insert(session.positions.end(), t.positions.begin(), t.positions.end());
  }
  session.id = "session";
  return session;
}

Trial slice(const Trial& t, int64_t first, int64_t count) {
  Trial s = Trial::empty(t.marker_names, count, t.frame_rate_hz);
  s.id = t.id;
  const auto width = static_cast<std::ptrdiff_t>(t.markers() * 3);
  std::copy(t.positions.begin() + first * width, t.positions.begin() + (first + count) * width, s.positions.begin());
  return s;
}

// A chunk of frames [first, first + count); the first chunk also names the stream.
v1::ClassifyStreamRequest chunk(const Trial& t, int64_t first, int64_t count) {
  v1::ClassifyStreamRequest r;
  *r.mutable_sequence() = to_sequence(slice(t, first, count));
  if (first != 0) {
    r.mutable_sequence()->clear_marker_names();
    r.mutable_sequence()->set_frame_rate_hz(0);
    r.mutable_sequence()->clear_id();
  }
  return r;
}

struct StreamResult {
  std::vector<v1::ClassifyStreamEvent> events;
  grpc::Status status;
};

class ClassifyStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spdlog::set_level(spdlog::level::err);
    root_ = fs::temp_directory_path() / ("motion_stream_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    publish_model_version((root_ / "classifier-balance").string(),
                          testing_support::fitted_classifier(Task::kBalance, 3).to_checkpoint());
  }
  void TearDown() override {
    if (server_) server_->shutdown(std::chrono::milliseconds(2000));
    server_.reset();
    fs::remove_all(root_);
  }
  ServerOptions options() const {
    ServerOptions o;
    o.listen = "";
    o.service.model_root = root_.string();
    o.service.limits.max_frames = 5000;
    return o;
  }
  void start(ServerOptions o) {
    server_ = std::make_unique<MotionServer>(std::move(o));
    server_->start();
    stub_ = v1::MotionService::NewStub(server_->in_process_channel());
  }
  // Sends the chunks, closes the stream and collects every event and the status.
  StreamResult run(const std::vector<v1::ClassifyStreamRequest>& chunks) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto stream = stub_->ClassifyStream(&ctx);
    StreamResult result;
    std::thread reader([&] {
      v1::ClassifyStreamEvent e;
      while (stream->Read(&e)) result.events.push_back(e);
    });
    for (const auto& c : chunks)
      if (!stream->Write(c)) break;
    stream->WritesDone();
    reader.join();
    result.status = stream->Finish();
    return result;
  }
  std::vector<v1::ClassifyStreamRequest> chunks_of(const Trial& t, int64_t size) const {
    std::vector<v1::ClassifyStreamRequest> out;
    for (int64_t f = 0; f < t.frames; f += size) out.push_back(chunk(t, f, std::min(size, t.frames - f)));
    return out;
  }
  // Classify on exactly the frames a final result names gives the same labels and probabilities.
  void expect_equal_to_classify(const Trial& session, const v1::CarryFinished& f) {
    const double rate = session.frame_rate_hz;
    const int64_t first = std::llround(f.classified_from_s() * rate);
    const int64_t last = std::llround(f.classified_to_s() * rate);
    v1::ClassifyRequest request;
    *request.add_sequences() = to_sequence(slice(session, first, last - first + 1));
    v1::ClassifyResponse response;
    grpc::ClientContext ctx;
    const grpc::Status status = stub_->Classify(&ctx, request, &response);
    if (!f.error().empty()) {  // a carry the stream could not classify: Classify refuses it for the same reason
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << "carry " << f.carry_index();
      const std::string reason = f.error().substr(f.error().find("rejected: ") + 10);
      EXPECT_THAT(status.error_message(), HasSubstr(reason)) << "carry " << f.carry_index();
      return;
    }
    ASSERT_TRUE(status.ok()) << status.error_message();
    ASSERT_EQ(f.results_size(), response.results(0).results_size()) << "carry " << f.carry_index();
    for (int k = 0; k < f.results_size(); ++k) {
      EXPECT_EQ(f.results(k).label(), response.results(0).results(k).label()) << "carry " << f.carry_index();
      EXPECT_THAT(f.results(k).probabilities(),
                  ::testing::ElementsAreArray(response.results(0).results(k).probabilities()))
          << "carry " << f.carry_index();
    }
  }
  void wait_for_open_streams(std::size_t n) {
    for (int i = 0; i < 500 && server_->service().open_streams() != n; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(server_->service().open_streams(), n);
  }

  fs::path root_;
  std::unique_ptr<MotionServer> server_;
  std::unique_ptr<v1::MotionService::Stub> stub_;
};

TEST_F(ClassifyStreamTest, SeveralCarriesInOrderWithFinalResultsEqualToClassify) {
  start(options());
  const Trial session = three_carries();
  const StreamResult r = run(chunks_of(session, 20));  // 0.17 s a chunk: an estimate every 0.25 s
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  std::vector<v1::CarryFinished> finished;
  int estimates = 0;
  uint32_t current = 0;
  bool open = false;
  for (const auto& e : r.events) {
    if (e.has_carry_started()) {
      EXPECT_FALSE(open);
      current = e.carry_started().carry_index();
      open = true;
    } else if (e.has_estimate()) {
      EXPECT_TRUE(open);
      EXPECT_EQ(e.estimate().carry_index(), current);
      EXPECT_EQ(e.estimate().results_size(), 1);
      ++estimates;
    } else {
      ASSERT_TRUE(e.has_carry_finished());
      EXPECT_TRUE(open);
      EXPECT_EQ(e.carry_finished().carry_index(), current);
      finished.push_back(e.carry_finished());
      open = false;
    }
  }
  ASSERT_EQ(finished.size(), 3u);
  EXPECT_GE(estimates, 3 * 8);  // ~2.3 s of carry each, one estimate per 0.25 s
  for (std::size_t i = 0; i < finished.size(); ++i) {
    const v1::CarryFinished& f = finished[i];
    EXPECT_EQ(f.carry_index(), i);
    EXPECT_TRUE(f.error().empty()) << f.error();
    EXPECT_NEAR(f.start_s(), static_cast<double>(i) * 6.0 + 1.0, 0.3);
    EXPECT_NEAR(f.end_s(), static_cast<double>(i) * 6.0 + 3.5, 0.3);
    expect_equal_to_classify(session, f);
  }
  wait_for_open_streams(0);  // the stream leaves the registry (and the gauge) just after its status
  const std::string metrics = server_->metrics().serialize();
  EXPECT_THAT(metrics, HasSubstr("motion_stream_carries_detected_total 3"));
  EXPECT_THAT(metrics, HasSubstr("motion_stream_final_result_seconds_count 3"));
  EXPECT_THAT(metrics, HasSubstr("motion_classify_streams_open 0"));
}

// A simulated participant's session (sim/session.h: trials joined by walks
// back and idle time): every carry of its manifest is found once, and every
// final result equals Classify on the frames it names.
TEST_F(ClassifyStreamTest, ASimulatedSessionsCarriesAreFoundAndEachFinalResultEqualsClassify) {
  start(options());
  sim::SimulatorConfig config;
  config.participants = 1;
  sim::SessionOptions session_options;
  session_options.trials_per_session = 24;
  const sim::Session session = sim::simulate_session(sim::plan_corpus(config), 0, session_options);
  ASSERT_EQ(session.carries.size(), 24u);
  const StreamResult r = run(chunks_of(session.recording, 60));
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  std::vector<v1::CarryFinished> finished;
  for (const auto& e : r.events)
    if (e.has_carry_finished()) finished.push_back(e.carry_finished());
  ASSERT_EQ(finished.size(), session.carries.size());
  int rejected = 0;  // carries without C7 (the study's missing-marker trials)
  for (std::size_t i = 0; i < finished.size(); ++i) {
    const v1::CarryFinished& f = finished[i];
    const sim::SessionCarry& truth = session.carries[i];
    // Matched when the two intervals overlap by at least half of the longer one.
    const double overlap = std::min(f.end_s(), truth.end_s) - std::max(f.start_s(), truth.start_s);
    EXPECT_GE(overlap, 0.5 * std::max(f.end_s() - f.start_s(), truth.end_s - truth.start_s)) << truth.trial_id;
    rejected += f.error().empty() ? 0 : 1;
    expect_equal_to_classify(session.recording, f);
  }
  EXPECT_LT(rejected, 12);
}

TEST_F(ClassifyStreamTest, MalformedChunksNameTheChunkAndTheField) {
  start(options());
  const Trial t = three_carries();
  auto chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[2].mutable_sequence()->mutable_positions()->RemoveLast();
  StreamResult r = run(chunks);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[2].sequence.positions"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[1].mutable_sequence()->add_marker_names("LFHD");
  r = run(chunks);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[1].sequence.marker_names"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[3].mutable_sequence()->set_frame_rate_hz(50);
  r = run(chunks);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[3].sequence.frame_rate_hz"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[0].mutable_sequence()->set_frame_rate_hz(0);
  r = run(chunks);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[0].sequence.frame_rate_hz"));

  for (int chunk : {0, 1}) {
    chunks = chunks_of(slice(t, 0, 400), 100);
    chunks[static_cast<std::size_t>(chunk)].mutable_sequence()->mutable_file()->set_format("c3d");
    r = run(chunks);
    EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(r.status.error_message(),
                HasSubstr("chunk[" + std::to_string(chunk) + "].sequence.file: not taken by ClassifyStream"));
  }

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[0].add_tasks("colour");
  r = run(chunks);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[0].tasks[0]"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[0].set_estimate_interval_s(0.01);
  r = run(chunks);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[0].estimate_interval_s"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[0].mutable_sequence()->set_marker_names(15, "CUP");
  r = run(chunks);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(r.status.error_message(), HasSubstr("BOWL"));

  chunks = chunks_of(slice(t, 0, 400), 100);
  chunks[1].mutable_sequence()->set_positions(5, std::numeric_limits<float>::infinity());
  r = run(chunks);
  EXPECT_THAT(r.status.error_message(), HasSubstr("chunk[1].sequence.positions[5]"));
}

TEST_F(ClassifyStreamTest, TooManyStreamsIsResourceExhausted) {
  ServerOptions o = options();
  o.service.max_streams = 2;
  start(o);
  const Trial t = three_carries();
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReaderWriter<v1::ClassifyStreamRequest, v1::ClassifyStreamEvent>>> open;
  for (int i = 0; i < 2; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    open.push_back(stub_->ClassifyStream(contexts.back().get()));
    ASSERT_TRUE(open.back()->Write(chunk(t, 0, 10)));
  }
  wait_for_open_streams(2);
  const StreamResult third = run(chunks_of(slice(t, 0, 100), 50));
  EXPECT_EQ(third.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(third.status.error_message(), HasSubstr("--max-streams"));
  for (auto& s : open) {
    s->WritesDone();
    EXPECT_TRUE(s->Finish().ok());
  }
}

TEST_F(ClassifyStreamTest, ACarryLongerThanTheBufferIsResourceExhausted) {
  ServerOptions o = options();
  o.service.stream_buffer_frames = 1000;  // 8.3 s at 119.88 Hz
  start(o);
  SyntheticCarryOptions c;
  c.duration_s = 16;
  c.move_end_s = 15;
  const StreamResult r = run(chunks_of(make_synthetic_carry(c), 200));
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(r.status.error_message(), HasSubstr("--stream-buffer-frames"));
  EXPECT_THAT(r.status.error_message(), HasSubstr("1000"));
}

TEST_F(ClassifyStreamTest, CancellationEndsTheStream) {
  start(options());
  const Trial t = three_carries();
  grpc::ClientContext ctx;
  auto stream = stub_->ClassifyStream(&ctx);
  ASSERT_TRUE(stream->Write(chunk(t, 0, 300)));
  wait_for_open_streams(1);
  ctx.TryCancel();
  v1::ClassifyStreamEvent e;
  while (stream->Read(&e)) {
  }
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  wait_for_open_streams(0);
}

TEST_F(ClassifyStreamTest, AnIdleStreamTimesOut) {
  ServerOptions o = options();
  o.service.stream_idle_timeout_ms = 200;
  start(o);
  grpc::ClientContext ctx;
  auto stream = stub_->ClassifyStream(&ctx);
  ASSERT_TRUE(stream->Write(chunk(three_carries(), 0, 100)));
  v1::ClassifyStreamEvent e;
  while (stream->Read(&e)) {
  }
  const grpc::Status status = stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_THAT(status.error_message(), HasSubstr("--stream-idle-timeout"));
}

TEST_F(ClassifyStreamTest, OneLongChunkYieldsBoundedEvents) {
  ServerOptions o = options();
  o.service.limits.max_frames = 100000;
  start(o);
  // Three carries with a tail still for the merge gap, as one chunk, estimates asked every 0.05 s:
  // per slice of the chunk at most one estimate (the newest), and each finished carry supersedes its own.
  const Trial t = three_carries();
  std::vector<v1::ClassifyStreamRequest> one = {chunk(t, 0, t.frames)};
  one[0].set_estimate_interval_s(0.05);
  const StreamResult r = run(one);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  int started = 0, estimates = 0, finished = 0;
  for (const auto& e : r.events) {
    started += e.has_carry_started();
    estimates += e.has_estimate();
    finished += e.has_carry_finished();
  }
  EXPECT_EQ(started, 3);
  EXPECT_EQ(finished, 3);
  const int slices = static_cast<int>((t.frames + kChunkSliceFrames - 1) / kChunkSliceFrames);
  EXPECT_LE(estimates, slices);
  for (const auto& e : r.events)
    if (e.has_carry_finished()) expect_equal_to_classify(t, e.carry_finished());
}

// The client writes but never reads: the in-process transport takes one event and then waits.
TEST_F(ClassifyStreamTest, AClientThatNeverReadsIsEndedWithinTheIdleTimeoutAndAGrace) {
  ServerOptions o = options();
  o.service.stream_idle_timeout_ms = 300;
  o.service.max_streams = 1;
  start(o);
  const Trial t = three_carries();
  grpc::ClientContext ctx;
  auto stream = stub_->ClassifyStream(&ctx);
  auto chunks = chunks_of(slice(t, 0, 500), 10);
  chunks[0].set_estimate_interval_s(0.05);
  for (const auto& c : chunks) ASSERT_TRUE(stream->Write(c));
  const auto wrote = std::chrono::steady_clock::now();
  wait_for_open_streams(0);
  const double ended_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wrote).count();
  EXPECT_LT(ended_s, 0.3 + 1.0) << "idle timeout + 1 s";
  // The slot is free: another stream is served.
  const StreamResult next = run(chunks_of(slice(t, 0, 800), 100));
  EXPECT_TRUE(next.status.ok()) << next.status.error_message();
  ctx.TryCancel();
  stream->Finish();
}

TEST_F(ClassifyStreamTest, ASlowReaderPastTheUnsentLimitIsResourceExhausted) {
  ServerOptions o = options();
  o.service.stream_max_unsent_bytes = 2048;
  o.service.stream_write_grace_ms = 10000;  // the reader below comes back well within it
  start(o);
  const Trial t = three_carries();
  grpc::ClientContext ctx;
  auto stream = stub_->ClassifyStream(&ctx);
  auto chunks = chunks_of(t, 5);
  chunks[0].set_estimate_interval_s(0.05);
  // The writer blocks once the server stops reading (it has refused the stream).
  std::thread writer([&] {
    for (const auto& c : chunks)
      if (!stream->Write(c)) break;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  v1::ClassifyStreamEvent e;
  int events = 0;
  while (stream->Read(&e)) ++events;
  const grpc::Status status = stream->Finish();
  writer.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("2048 bytes is the limit of a stream's unsent events"));
  EXPECT_LT(events, 40);
  wait_for_open_streams(0);
}

TEST_F(ClassifyStreamTest, ATrackersJointsStreamAsItsVirtualMarkers) {
  start(options());
  const Trial t = testing_support::kinect_joints_from_markers(three_carries());
  auto chunks = chunks_of(t, 40);
  chunks[0].mutable_sequence()->set_point_set("kinect-v2");
  const StreamResult r = run(chunks);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  int finished = 0;
  for (const auto& e : r.events) finished += e.has_carry_finished() && e.carry_finished().error().empty();
  EXPECT_EQ(finished, 3);

  auto timed = chunks_of(slice(t, 0, 100), 50);
  timed[0].mutable_sequence()->set_point_set("kinect-v2");
  for (int f = 0; f < 50; ++f) timed[1].mutable_sequence()->add_timestamps_s(f);
  const StreamResult refused = run(timed);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("chunk[1].sequence.timestamps_s: the stream's first chunk had no times"));
  auto unknown = chunks_of(slice(t, 0, 100), 50);
  unknown[0].mutable_sequence()->set_point_set("kinect-v2");
  unknown[0].mutable_sequence()->set_marker_names(0, "Pelvis");
  const StreamResult bad = run(unknown);
  EXPECT_EQ(bad.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad.status.error_message(), HasSubstr("'Pelvis' is not a point of kinect-v2"));
  // A joint that jumps more than 1 m at a chunk's end and stays is refused in the next chunk, naming it.
  Trial jumped = slice(t, 0, 100);
  const int64_t hand = jumped.marker_index("HandLeft");
  for (int64_t f = 49; f < jumped.frames; ++f) jumped.at(f, hand, 0) += 1.5;
  auto jumps = chunks_of(jumped, 50);
  jumps[0].mutable_sequence()->set_point_set("kinect-v2");
  const StreamResult stayed = run(jumps);
  EXPECT_EQ(stayed.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(stayed.status.error_message(),
              HasSubstr("chunk[1].sequence.positions: joint 'HandLeft' moves 1.50 m from frame 48 to 49"));
}

// A tracker's session (its detector's noisy bowl, frame times, dropped frames): every carry is
// found, over the tracker's wider bowl filter, where the markers' filter would see one long motion.
TEST_F(ClassifyStreamTest, ATrackersSessionsCarriesAreFoundOverItsBowlFilter) {
  start(options());
  sim::SimulatorConfig config;
  config.participants = 1;
  config.tracker.point_set = PointSet::kKinectV2;
  sim::SessionOptions session_options;
  session_options.trials_per_session = 6;
  const sim::Session session = sim::simulate_session(sim::plan_corpus(config), 0, session_options);
  auto chunks = chunks_of(session.recording, 15);
  chunks[0].mutable_sequence()->set_point_set("kinect-v2");
  int64_t frame = 0;
  for (auto& c : chunks)
    for (uint32_t f = 0; f < c.sequence().frames(); ++f, ++frame)
      c.mutable_sequence()->add_timestamps_s(session.recording.timestamps_s[static_cast<std::size_t>(frame)]);
  const StreamResult r = run(chunks);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  std::vector<v1::CarryFinished> finished;
  for (const auto& e : r.events)
    if (e.has_carry_finished()) finished.push_back(e.carry_finished());
  ASSERT_EQ(finished.size(), session.carries.size());
  for (std::size_t i = 0; i < finished.size(); ++i) {
    EXPECT_NEAR(finished[i].start_s(), session.carries[i].start_s, 0.5);
    EXPECT_NEAR(finished[i].end_s(), session.carries[i].end_s, 0.5);
  }
}

// A tracker's irregular times: every chunk carries one time per frame, the
// frames are resampled to the nominal rate across the chunks, and the carries
// are found as at the regular rate; times that do not increase across chunks
// are refused naming the chunk and the index.
TEST_F(ClassifyStreamTest, TimedChunksAreResampledToTheNominalRate) {
  start(options());
  const Trial t = testing_support::kinect_joints_from_markers(three_carries());
  auto chunks = chunks_of(t, 40);
  chunks[0].mutable_sequence()->set_point_set("kinect-v2");
  int64_t frame = 0;
  for (auto& c : chunks) {
    for (uint32_t f = 0; f < c.sequence().frames(); ++f, ++frame) {
      const double jitter = 0.002 * std::sin(0.7 * static_cast<double>(frame));
      c.mutable_sequence()->add_timestamps_s(static_cast<double>(frame) / t.frame_rate_hz + jitter);
    }
  }
  const StreamResult r = run(chunks);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  int finished = 0;
  for (const auto& e : r.events) finished += e.has_carry_finished() && e.carry_finished().error().empty();
  EXPECT_EQ(finished, 3);

  auto backwards = chunks_of(slice(t, 0, 100), 50);
  backwards[0].mutable_sequence()->set_point_set("kinect-v2");
  for (int f = 0; f < 50; ++f) backwards[0].mutable_sequence()->add_timestamps_s(0.1 * f);
  for (int f = 0; f < 50; ++f) backwards[1].mutable_sequence()->add_timestamps_s(0.1 * f);
  const StreamResult refused = run(backwards);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.status.error_message(),
              HasSubstr("chunk[1].sequence.timestamps_s[0]: not after the previous chunk's last time"));
  auto missing = chunks_of(slice(t, 0, 100), 50);
  for (int f = 0; f < 50; ++f) missing[0].mutable_sequence()->add_timestamps_s(0.1 * f);
  const StreamResult short_times = run(missing);
  EXPECT_EQ(short_times.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(short_times.status.error_message(), HasSubstr("chunk[1].sequence.timestamps_s: 0 times for 50 frames"));
}

TEST_F(ClassifyStreamTest, ShutdownEndsOpenStreamsAfterTheirEvents) {
  start(options());
  const Trial t = three_carries();
  grpc::ClientContext ctx;
  auto stream = stub_->ClassifyStream(&ctx);
  const auto chunks = chunks_of(slice(t, 0, 800), 100);  // the first carry, finished
  for (const auto& c : chunks) ASSERT_TRUE(stream->Write(c));
  std::vector<v1::ClassifyStreamEvent> events;
  v1::ClassifyStreamEvent e;
  while (events.empty() || !events.back().has_carry_finished()) {
    ASSERT_TRUE(stream->Read(&e));
    events.push_back(e);
  }
  std::thread stop([&] { server_->shutdown(std::chrono::milliseconds(5000)); });
  while (stream->Read(&e)) {
  }
  const grpc::Status status = stream->Finish();
  stop.join();
  server_.reset();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(status.error_message(), HasSubstr("shutting down"));
}

}  // namespace
}  // namespace motion::server
