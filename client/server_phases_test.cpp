// The queue, compute and batch histograms of a load test from two scrapes:
// differences, means and percentiles within buckets; an empty change prints nothing.
#include "client/server_phases.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace motion::client {
namespace {

const char* kBefore = R"(# HELP motion_batch_size Motions per batch.
# TYPE motion_batch_size histogram
motion_batch_size_count{method="Generate"} 2
motion_batch_size_sum{method="Generate"} 2
motion_batch_size_bucket{method="Generate",le="1"} 2
motion_batch_size_bucket{method="Generate",le="2"} 2
motion_batch_size_bucket{method="Generate",le="4"} 2
motion_batch_size_bucket{method="Generate",le="+Inf"} 2
motion_request_queue_seconds_count{method="Generate"} 2
motion_request_queue_seconds_sum{method="Generate"} 0.002
motion_request_compute_seconds_count{method="Generate"} 2
motion_request_compute_seconds_sum{method="Generate"} 0.001
)";

const char* kAfter = R"(motion_batch_size_count{method="Generate"} 6
motion_batch_size_sum{method="Generate"} 14
motion_batch_size_bucket{method="Generate",le="1"} 2
motion_batch_size_bucket{method="Generate",le="2"} 2
motion_batch_size_bucket{method="Generate",le="4"} 6
motion_batch_size_bucket{method="Generate",le="+Inf"} 6
motion_batch_size_count{method="Classify"} 9
motion_request_queue_seconds_count{method="Generate"} 14
motion_request_queue_seconds_sum{method="Generate"} 0.014
motion_request_compute_seconds_count{method="Generate"} 14
motion_request_compute_seconds_sum{method="Generate"} 0.025
)";

TEST(ServerPhasesTest, TheChangeBetweenTwoScrapes) {
  const ServerPhases p = server_phases(parse_metric_samples(kBefore), parse_metric_samples(kAfter), "Generate");
  EXPECT_EQ(p.batch.count, 4);
  EXPECT_DOUBLE_EQ(p.batch.mean(), 3.0);
  EXPECT_DOUBLE_EQ(p.batch.quantile(0.5), 3.0);  // all four in (2, 4]: halfway
  EXPECT_DOUBLE_EQ(p.queue.mean(), 0.001);
  EXPECT_DOUBLE_EQ(p.compute.mean(), 0.002);
  EXPECT_THAT(describe(p, "motions"), ::testing::HasSubstr("queue mean 1.000 ms"));
  EXPECT_THAT(describe(p, "motions"), ::testing::HasSubstr("mean 3.00 motions per batch"));
}

TEST(ServerPhasesTest, NoRequestsPrintNothing) {
  const MetricSamples same = parse_metric_samples(kAfter);
  EXPECT_EQ(describe(server_phases(same, same, "Generate"), "motions"), "");
  EXPECT_EQ(describe(server_phases(same, same, "Classify"), "sequences"), "");
}

}  // namespace
}  // namespace motion::client
