#include "render/result_figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "render/render_test_support.h"

namespace motion::render {
namespace {

using ::testing::HasSubstr;

std::string source_file(const std::string& relative) { return std::string(MOTION_SOURCE_DIR) + "/" + relative; }

std::vector<std::string> chart_titles(const PlotFigure& f) {
  std::vector<std::string> t;
  for (const Chart& c : f.charts) t.push_back(std::visit([](const auto& x) { return x.title; }, c));
  return t;
}

TEST(ResultFiguresTest, ClassifierLogGivesLossAndAccuracyPanels) {
  const PlotFigure f =
      training_curves_figure(read_training_log_file(source_file("models/classifier-weight/1/training.log")));
  EXPECT_EQ(chart_titles(f), (std::vector<std::string>{"losses", "accuracy"}));
  const auto& loss = std::get<LineChart>(f.charts[0]);
  ASSERT_EQ(loss.series.size(), 2u);
  EXPECT_EQ(loss.series[0].name, "train loss");
  EXPECT_EQ(loss.series[0].x.size(), 400u);
  EXPECT_THAT(f.title, HasSubstr("classifier"));
  const test::DecodedPng png(render_plot(f, "x.png", 800, 300));
  EXPECT_EQ(png.width(), 800);
}

TEST(ResultFiguresTest, GeneratorLogsOldAndNewColumns) {
  const PlotFigure f =
      training_curves_figure(read_training_log_file(source_file("models/generator-cond/1/training.log")));
  EXPECT_EQ(chart_titles(f), (std::vector<std::string>{"losses", "critic"}));
  EXPECT_EQ(std::get<LineChart>(f.charts[1]).series.size(), 2u);  // wasserstein, gradient penalty
  const TrainingLog with_gap = parse_training_log(
      "# motion-lab train generator\n"
      "epoch,critic_loss,wasserstein,gradient_penalty,generator_loss,mismatch_gap,critic_steps,elapsed_s\n"
      "1,-3,5,1,-2,0.5,10,1\n2,-2,4,0.5,nan,0.7,20,2\n",
      "new.log");
  const PlotFigure g = training_curves_figure(with_gap);
  EXPECT_EQ(std::get<LineChart>(g.charts[1]).series.size(), 3u);
  EXPECT_EQ(std::get<LineChart>(g.charts[1]).series[2].name, "mismatch gap");
  const PlotFigure only = training_curves_figure(with_gap, {"wasserstein"});
  EXPECT_EQ(only.charts.size(), 1u);
  EXPECT_THROW(training_curves_figure(with_gap, {"nope"}), std::invalid_argument);
}

TEST(ResultFiguresTest, ConfusionsFromALogAnEvalObjectAndJsonLines) {
  const auto from_log = read_confusions_file(source_file("models/classifier-strategy/1/training.log"));
  ASSERT_EQ(from_log.size(), 1u);
  EXPECT_EQ(from_log[0].classes, (std::vector<std::string>{"A", "B", "C", "D", "G"}));
  EXPECT_EQ(from_log[0].counts[1][1], 39);
  // JSON lines as scripts/eval-classifiers.sh writes them (docs/results/classifier-*.jsonl).
  const std::string jsonl =
      R"j({"task":"weight","arch":"hierarchical","split":"study","augment":"all x10","epochs":100,)j"
      R"j("data":"simulated corpus seed 20190901 (13 participants)","classes":["heavy","heaviest"],)j"
      R"j("accuracy_mean":0.64,"confusion_sum":[[55,20],[33,42]]})j"
      "\n"
      R"j({"task":"balance","arch":"hierarchical","split":"lpo","augment":"none","epochs":100,)j"
      R"j("data":"simulated corpus seed 2718 (13 participants)","classes":["balanced","unbalanced"],)j"
      R"j("accuracy_mean":0.8,"confusion_sum":[[40,10],[10,40]]})j"
      "\n";
  const auto from_jsonl = parse_confusions(jsonl, "rows.jsonl");
  EXPECT_EQ(from_jsonl.size(), 2u);
  EXPECT_THAT(from_jsonl[0].title, HasSubstr("weight / hierarchical / study / all x10"));
  EXPECT_EQ(from_jsonl[0].counts, (std::vector<std::vector<double>>{{55, 20}, {33, 42}}));
  EXPECT_EQ(from_jsonl[1].classes, (std::vector<std::string>{"balanced", "unbalanced"}));
  const auto from_eval = parse_confusions(R"({"classes":["a","b"],"confusion":[[1,2],[3,4]],"accuracy":0.5})", "e");
  EXPECT_THAT(from_eval[0].title, HasSubstr("accuracy 0.50"));
  const PlotFigure f = confusion_figure(from_jsonl);
  EXPECT_EQ(f.charts.size(), from_jsonl.size());
  const test::DecodedPng png(render_plot(f, "c.png", 900, 700));
  EXPECT_EQ(png.height(), 700);
}

TEST(ResultFiguresTest, MalformedConfusionsAreClearErrors) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_confusions(text, "r.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"({"a":1})"), HasSubstr("r.json: no confusion matrix"));
  EXPECT_THAT(error_of("epoch,loss\n1,2\n"), HasSubstr("no confusion matrix found"));
  EXPECT_THAT(error_of(R"({"classes":["a","b"],"confusion":[[1,2]]})"), HasSubstr("2 classes but 1 matrix rows"));
  EXPECT_THAT(error_of(R"({"classes":["a"],"confusion":[[1,2]]})"), HasSubstr("a matrix row has 2 cells"));
  EXPECT_THAT(error_of(R"({"classes":"a","confusion":[[1]]})"), HasSubstr("malformed"));
  EXPECT_THAT(error_of("x\n{\"classes\": [\n"), HasSubstr("r.json:2: not valid JSON"));
  EXPECT_THROW(read_confusions_file("/nonexistent.json"), std::runtime_error);
}

// The first shipped generator's evaluation (frozen; docs/results/generator-eval.json moves with each new version).
TEST(ResultFiguresTest, GeneratorMetricsAreBarPairs) {
  const PlotFigure f = generator_metrics_figure_from_file(source_file("docs/results/generator-eval-v1.json"));
  ASSERT_EQ(f.charts.size(), 11u);
  EXPECT_EQ(chart_titles(f)[0], "FID vs training");
  const auto& bars = std::get<BarChart>(f.charts[0]);
  EXPECT_EQ(bars.categories, (std::vector<std::string>{"generated", "real"}));
  EXPECT_NEAR(bars.values[0][0], 15.93, 0.01);
  EXPECT_NEAR(bars.values[0][1], 6.46, 0.01);
  EXPECT_THAT(f.title, HasSubstr("600 generated, 189 real"));
  EXPECT_THROW(generator_metrics_figure(R"({"fid":1})", "g.json"), std::runtime_error);
  EXPECT_THROW(generator_metrics_figure(R"({"real":{"x":"y"}})", "g.json"), std::runtime_error);
  EXPECT_THROW(generator_metrics_figure("{", "g.json"), std::runtime_error);
  const test::DecodedPng png(render_plot(f, "m.png", 1000, 600));
  EXPECT_EQ(png.width(), 1000);
}

}  // namespace
}  // namespace motion::render
