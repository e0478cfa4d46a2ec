#include "render/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "render/render_test_support.h"

namespace motion::render {
namespace {

using ::testing::HasSubstr;

PlotFigure sample_figure() {
  LineChart line{"losses", "epoch", "loss", {}};
  LineSeries a{"train", {}, {}}, b{"val", {}, {}};
  for (int i = 1; i <= 50; ++i) {
    a.x.push_back(i);
    a.y.push_back(1.0 / i);
    b.x.push_back(i);
    b.y.push_back(i == 20 ? std::nan("") : 1.2 / i + 0.05);
  }
  line.series = {a, b};
  BarChart bars{"FID", "", {"fid"}, {"generated", "real"}, {{15.9}, {6.5}}, true};
  MatrixChart m{"weight", "predicted", "true", {"heavy", "heaviest"}, {"heavy", "heaviest"}, {{22, 3}, {2, 23}}};
  return PlotFigure{"Results", {line, bars, m}, 0};
}

TEST(PlotTest, NiceTicks) {
  EXPECT_EQ(nice_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const std::vector<double> t = nice_ticks(-37, 412, 5);
  EXPECT_EQ(t.front(), -100);
  EXPECT_EQ(t.back(), 500);
  EXPECT_EQ(t[1] - t[0], 100);
  EXPECT_EQ(nice_ticks(3, 3, 5).size(), 1u);
}

TEST(PlotTest, PngHasTheSizeAndDrawsEverySeriesColour) {
  const test::DecodedPng png(render_plot(sample_figure(), "x.png", 900, 300));
  EXPECT_EQ(png.width(), 900);
  EXPECT_EQ(png.height(), 300);
  const Colour white{255, 255, 255};
  EXPECT_GT(png.count_not(white), 900 * 300 / 20);
  // Both series colours appear (lines, legend, bars).
  bool first = false, second = false;
  for (int y = 0; y < png.height(); ++y)
    for (int x = 0; x < png.width(); ++x) {
      first = first || png.at(x, y) == colours::kSeries[0];
      second = second || png.at(x, y) == colours::kSeries[1];
    }
  EXPECT_TRUE(first);
  EXPECT_TRUE(second);
}

TEST(PlotTest, SvgHasTheSizeAndText) {
  const std::string svg = render_plot(sample_figure(), "x.svg", 800, 260);
  EXPECT_THAT(svg, HasSubstr("width=\"800px\""));
  EXPECT_THAT(svg, HasSubstr("height=\"260px\""));
  EXPECT_THAT(svg, HasSubstr("glyph"));  // cairo draws text as glyph outlines
}

TEST(PlotTest, BadFiguresAreClearErrors) {
  const auto error_of = [](const PlotFigure& f, const std::string& path = "x.png", int w = 400, int h = 300) {
    try {
      render_plot(f, path, w, h);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(PlotFigure{}), HasSubstr("no chart"));
  EXPECT_THAT(error_of(PlotFigure{"", {LineChart{"c", "", "", {}}}, 0}), HasSubstr("chart 'c' has no series"));
  EXPECT_THAT(error_of(PlotFigure{"", {LineChart{"c", "", "", {{"s", {1, 2}, {1}}}}}, 0}),
              HasSubstr("series 's' has 2 x and 1 y values"));
  EXPECT_THAT(error_of(PlotFigure{"", {LineChart{"c", "", "", {{"s", {1}, {std::nan("")}}}}}, 0}),
              HasSubstr("no finite point"));
  EXPECT_THAT(error_of(PlotFigure{"", {MatrixChart{"m", "", "", {"a", "b"}, {"a", "b"}, {{1, 2}, {3}}}}, 0}),
              HasSubstr("ragged"));
  EXPECT_THAT(error_of(PlotFigure{"", {BarChart{"b", "", {"x"}, {"s"}, {}, true}}, 0}),
              HasSubstr("one value row per series"));
  EXPECT_THAT(error_of(sample_figure(), "x.gif"), HasSubstr("not .gif"));
  EXPECT_THAT(error_of(sample_figure(), "x.png", 0, 10), HasSubstr("width and height"));
  EXPECT_THAT(error_of(sample_figure(), "x.png", 100, 50), HasSubstr("at least 120 x 80"));
}

}  // namespace
}  // namespace motion::render
