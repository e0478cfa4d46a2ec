// MetricChildren: one child per combination of label values, the family's own
// (fixed labels included), the same one every time those values come again.
#include "server/metric_children.h"

#include <gtest/gtest.h>

#include <prometheus/counter.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <string>

namespace motion::server {
namespace {

TEST(MetricChildrenTest, TheSameValuesFindTheSameChildOfTheFamily) {
  prometheus::Registry registry;
  auto& family = prometheus::BuildCounter().Name("calls_total").Help("calls").Register(registry);
  MetricChildren<prometheus::Counter> children(family, {"method", "code"}, {{"service", "s"}});
  const std::string method = "Generate";
  prometheus::Counter& ok = children.get({method, "OK"});
  ok.Increment();
  EXPECT_EQ(&children.get({"Generate", "OK"}), &ok);
  EXPECT_NE(&children.get({"Generate", "CANCELLED"}), &ok);
  EXPECT_NE(&children.get({"Classify", "OK"}), &ok);
  // The child Family::Add has for the whole label set, fixed label included.
  EXPECT_EQ(&family.Add({{"service", "s"}, {"method", "Generate"}, {"code", "OK"}}), &ok);
  EXPECT_EQ(ok.Value(), 1);
  EXPECT_THROW(children.get({"Generate"}), std::invalid_argument);
}

TEST(MetricChildrenTest, AHistogramKeepsTheBucketsItWasAddedWith) {
  prometheus::Registry registry;
  auto& family = prometheus::BuildHistogram().Name("seconds").Help("seconds").Register(registry);
  MetricChildren<prometheus::Histogram> children(family, {"method"});
  const prometheus::Histogram::BucketBoundaries buckets = {0.1, 1};
  children.get({"Generate"}, buckets).Observe(0.5);
  children.get({"Generate"}, buckets).Observe(2);
  const auto metric = children.get({"Generate"}, buckets).Collect();
  ASSERT_EQ(metric.histogram.bucket.size(), 3u);  // 0.1, 1, +Inf
  EXPECT_EQ(metric.histogram.bucket[0].cumulative_count, 0u);
  EXPECT_EQ(metric.histogram.bucket[1].cumulative_count, 1u);
  EXPECT_EQ(metric.histogram.sample_count, 2u);
}

}  // namespace
}  // namespace motion::server
