#include "render/training_log.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace motion::render {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    parse_training_log(text, "t.log");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(TrainingLogTest, ReadsCommentsHeaderRowsAndNan) {
  const TrainingLog log = parse_training_log(
      "# motion-lab train generator\r\n# options: --epochs=2\n"
      "epoch,critic_loss,generator_loss\n1,-3.5,nan\n\n2,-2.0,4\n# summary: {\"a\":1}\n",
      "g.log");
  EXPECT_EQ(log.kind(), "generator");
  EXPECT_EQ(log.columns, (std::vector<std::string>{"epoch", "critic_loss", "generator_loss"}));
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.column("critic_loss")[1], -2.0);
  EXPECT_TRUE(std::isnan(log.column("generator_loss")[0]));
  EXPECT_EQ(log.comment_value("summary").value_or(""), "{\"a\":1}");
  EXPECT_EQ(log.comment_value("options").value_or(""), "--epochs=2");
  EXPECT_FALSE(log.comment_value("validation").has_value());
  EXPECT_THAT(
      [&] {
        try {
          log.column("wasserstein");
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("no column 'wasserstein' (columns: epoch, critic_loss, generator_loss)"));
  const TrainingLog empty_cell = parse_training_log("a,b\n1,\n", "x");
  EXPECT_TRUE(std::isnan(empty_cell.column("b")[0]));
}

TEST(TrainingLogTest, MalformedLogsNameTheLine) {
  EXPECT_THAT(error_of(""), HasSubstr("t.log: no header line"));
  EXPECT_THAT(error_of("# only comments\n"), HasSubstr("no header line"));
  EXPECT_THAT(error_of("a,b\n"), HasSubstr("no data row"));
  EXPECT_THAT(error_of("a,,b\n1,2,3\n"), HasSubstr("t.log:1: empty column name"));
  EXPECT_THAT(error_of("a,a\n1,2\n"), HasSubstr("'a' is named twice"));
  EXPECT_THAT(error_of("a,b\n1,2\n3\n"), HasSubstr("t.log:3: expected 2 cells (as the header), found 1"));
  EXPECT_THAT(error_of("a,b\n1,x2\n"), HasSubstr("t.log:2: column 'b': 'x2' is not a number"));
  EXPECT_THAT(error_of("a\n1e999\n"), HasSubstr("is not a number"));
  try {
    read_training_log_file("/nonexistent/training.log");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/training.log"));
  }
}

TEST(TrainingLogTest, ReadsTheBundledModelsLogs) {
  for (const char* model : {"classifier-weight", "classifier-balance", "classifier-strategy", "generator-cond"}) {
    const TrainingLog log =
        read_training_log_file(std::string(MOTION_SOURCE_DIR) + "/models/" + model + "/1/training.log");
    EXPECT_GT(log.rows(), 10u) << model;
    EXPECT_TRUE(log.has_column("epoch")) << model;
  }
}

}  // namespace
}  // namespace motion::render
