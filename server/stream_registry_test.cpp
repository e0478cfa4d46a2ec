// The stream registry: admission up to the limit, the idle watchdog, shutdown.
#include "server/stream_registry.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace motion::server {
namespace {

class FakeStream : public StreamRegistry::Stream {
 public:
  std::chrono::steady_clock::time_point last_activity() const override { return last; }
  void idle_timeout() override { ++idle; }
  void shutdown() override { ++stopped; }
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  std::atomic<int> idle{0}, stopped{0};
};

TEST(StreamRegistryTest, AdmitsUpToTheLimit) {
  StreamRegistry registry(2, std::chrono::milliseconds(60000));
  FakeStream a, b, c;
  EXPECT_EQ(registry.add(&a), StreamRegistry::Admission::kAdmitted);
  EXPECT_EQ(registry.add(&b), StreamRegistry::Admission::kAdmitted);
  EXPECT_EQ(registry.add(&c), StreamRegistry::Admission::kFull);
  registry.remove(&a);
  registry.remove(&c);  // not registered: ignored
  EXPECT_EQ(registry.open(), 1u);
  EXPECT_EQ(registry.add(&c), StreamRegistry::Admission::kAdmitted);
  registry.remove(&b);
  registry.remove(&c);
}

TEST(StreamRegistryTest, TheWatchdogEndsIdleStreams) {
  StreamRegistry registry(4, std::chrono::milliseconds(50));
  FakeStream idle, busy;
  idle.last -= std::chrono::seconds(1);
  busy.last += std::chrono::hours(1);
  registry.add(&idle);
  registry.add(&busy);
  for (int i = 0; i < 200 && idle.idle == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GT(idle.idle, 0);
  EXPECT_EQ(busy.idle, 0);
  registry.remove(&idle);
  registry.remove(&busy);
}

TEST(StreamRegistryTest, ShutdownEndsOpenStreamsAndRefusesNewOnes) {
  StreamRegistry registry(4, std::chrono::milliseconds(60000));
  FakeStream a, b;
  registry.add(&a);
  registry.shutdown();
  EXPECT_EQ(a.stopped, 1);
  EXPECT_EQ(registry.add(&b), StreamRegistry::Admission::kShuttingDown);
  registry.remove(&a);
}

}  // namespace
}  // namespace motion::server
