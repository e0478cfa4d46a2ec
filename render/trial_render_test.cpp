#include "render/trial_render.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/mocap/formats/trial_file.h"
#include "core/sim/corpus.h"
#include "render/render_test_support.h"
#include "render/scene_painter.h"
#include "tests/support/golden.h"

namespace motion::render {
namespace {

using ::testing::HasSubstr;

Eigen::Vector3d marker(const Trial& t, int64_t m, int64_t frame) {
  return {t.at(frame, m, 0), t.at(frame, m, 1), t.at(frame, m, 2)};
}

RenderOptions options(int w, int h, int frames, View view, Camera camera) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.frames = frames;
  o.view = view;
  o.camera = camera;
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(TrialRenderTest, EvenlySpacedFramesIncludeBothEnds) {
  EXPECT_EQ(evenly_spaced_frames(0, 10, 3), (std::vector<int64_t>{0, 5, 10}));
  EXPECT_EQ(evenly_spaced_frames(4, 6, 10), (std::vector<int64_t>{4, 5, 6}));
  EXPECT_EQ(evenly_spaced_frames(0, 99, 1), (std::vector<int64_t>{50}));
  EXPECT_THROW(evenly_spaced_frames(5, 4, 2), std::invalid_argument);
  EXPECT_THROW(evenly_spaced_frames(0, 4, 0), std::invalid_argument);
}

TEST(TrialRenderTest, PngHasTheSizeIsNotBlankAndDrawsMarkersWhereTheyProject) {
  for (const View view : {View::kFront, View::kSide, View::kTop, View::kThreeQuarter}) {
    for (const Camera camera : {Camera::kFixed, Camera::kFollow}) {
      SCOPED_TRACE(view_name(view) + (camera == Camera::kFixed ? " fixed" : " follow"));
      const Trial t = test::standing_figure(21, 10, 0.5);  // walks 1 m along x in 2 s
      const FigureSource source = figure_source(t);
      const RenderOptions o = options(900, 300, 3, view, camera);
      std::vector<int64_t> frames;
      const test::DecodedPng png(render_trial(source, ImageFormat::kPng, o, &frames));
      ASSERT_EQ(png.width(), 900);
      ASSERT_EQ(png.height(), 300);
      ASSERT_EQ(frames, (std::vector<int64_t>{0, 10, 20}));
      EXPECT_GT(png.count_not(colours::kBackground), 900 * 300 / 50);
      const FilmstripLayout layout(source, frames, view, camera, 900, 300, true);
      for (std::size_t i = 0; i < frames.size(); ++i) {
        // Every marker's dot is at its projection, in the measured colour, in its own panel.
        for (int64_t m = 0; m < t.markers(); ++m) {
          const Eigen::Vector2d p = layout.projection(i).to_pixel(marker(t, m, frames[i]));
          ASSERT_GE(p.x(), layout.panel(i).x);
          ASSERT_LT(p.x(), layout.panel(i).x + layout.panel(i).width);
          EXPECT_TRUE(test::colour_near(png.at(static_cast<int>(p.x()), static_cast<int>(p.y())), colours::kMeasured))
              << t.marker_names[static_cast<std::size_t>(m)] << " in panel " << i << " at " << p.transpose();
        }
        {  // the pelvis point, between the waist markers, in the inferred colour
          const StickFigure f = stick_figure(source, frames[i]);
          const Eigen::Vector2d pelvis = layout.projection(i).to_pixel(*f.pelvis);
          EXPECT_TRUE(test::colour_near(png.at(static_cast<int>(pelvis.x()), static_cast<int>(pelvis.y())),
                                        colours::kInferred));
        }
      }
      if (view != View::kTop) {  // from above, the floor fills the panel
        EXPECT_EQ(png.at(0, 0), colours::kBackground);
      }
    }
  }
}

TEST(TrialRenderTest, AMarkerMovesAcrossTheFixedCamerasPanels) {
  const Trial t = test::standing_figure(11, 10, 1.0);
  const FigureSource source = figure_source(t);
  const FilmstripLayout layout(source, {0, 10}, View::kFront, Camera::kFixed, 400, 200, false);
  const int64_t rtoe = t.marker_index("RTOE");
  const double x0 = layout.projection(0).to_pixel(marker(t, rtoe, 0)).x() - layout.panel(0).x;
  const double x1 = layout.projection(1).to_pixel(marker(t, rtoe, 10)).x() - layout.panel(1).x;
  EXPECT_NEAR(x1 - x0, layout.projection(0).pixels_per_metre() * 1.0, 1e-9);  // moved 1 m to the right
}

TEST(TrialRenderTest, SvgHasTheSizeAndOneDotPerMarkerAndPanel) {
  const Trial t = test::standing_figure(5);
  RenderOptions o = options(640, 240, 2, View::kFront, Camera::kFollow);
  const std::string svg = render_trial(figure_source(t), ImageFormat::kSvg, o);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("width=\"640px\""));
  EXPECT_THAT(svg, HasSubstr("height=\"240px\""));
  // cairo writes each fill as a path with the fill colour in percent: the measured colour's dots.
  const Colour c = colours::kMeasured;
  char fill[96];
  std::snprintf(fill, sizeof fill, "fill:rgb(%f%%,%f%%,%f%%)", 100.0 * c.r / 255, 100.0 * c.g / 255,
                100.0 * c.b / 255);  // "fill:rgb(12.156863%,46.666667%,70.588235%)"
  const std::string needle = std::string(fill);
  std::size_t count = 0;
  for (std::size_t pos = svg.find(needle); pos != std::string::npos; pos = svg.find(needle, pos + 1)) ++count;
  EXPECT_EQ(count, 2u * 16u);
  std::size_t paths = 0;
  for (std::size_t pos = svg.find("<path"); pos != std::string::npos; pos = svg.find("<path", pos + 1)) ++paths;
  EXPECT_GT(paths, 2u * (16u + 16u));  // dots, bones, ring, floor, ...
}

TEST(TrialRenderTest, GifHasNFramesTheSizeAndTheMarkers) {
  const Trial t = test::standing_figure(30, 10, 0.3);
  const FigureSource source = figure_source(t);
  const RenderOptions o = options(200, 150, 7, View::kThreeQuarter, Camera::kFixed);
  std::vector<int64_t> frames;
  const test::DecodedGif gif(render_trial(source, ImageFormat::kGif, o, &frames));
  EXPECT_EQ(gif.width(), 200);
  EXPECT_EQ(gif.height(), 150);
  ASSERT_EQ(gif.frames(), 7);
  EXPECT_TRUE(gif.loops());
  EXPECT_EQ(gif.delay_cs(0), 50);  // frames 0, 5, ... at 10 Hz: 0.5 s apart
  const FilmstripLayout layout(source, frames, View::kThreeQuarter, Camera::kFixed, 200, 150, true, true);
  for (int i = 0; i < gif.frames(); ++i) {
    const Eigen::Vector2d p = layout.projection(static_cast<std::size_t>(i))
                                  .to_pixel(marker(t, t.marker_index("BOWL"), frames[static_cast<std::size_t>(i)]));
    EXPECT_EQ(gif.at(i, static_cast<int>(p.x()), static_cast<int>(p.y())), colours::kMeasured) << i;
  }
  // The default: every frame of a 10 Hz trial (under 25 a second).
  RenderOptions all = o;
  all.frames = 0;
  EXPECT_EQ(frames_to_render(t, ImageFormat::kGif, all).size(), 30u);
  EXPECT_EQ(frames_to_render(t, ImageFormat::kPng, all).size(), 6u);
}

TEST(TrialRenderTest, RealAndSimulatedTrialsRenderToFiles) {
  const std::string dir = (std::filesystem::temp_directory_path() / "motion-render-test").string();
  std::filesystem::create_directories(dir);
  RenderOptions o = options(600, 200, 4, View::kFront, Camera::kFollow);
  const Trial adl = read_trial_file(motion::test::shared_dir() + "/data/vicon-ue-adl/ADL001DR1.csv");
  const RenderResult r = render_trial_file(dir + "/adl.png", adl, o);
  EXPECT_THAT(r.summary, HasSubstr("as dots"));
  const test::DecodedPng png(test::read_file(dir + "/adl.png"));
  EXPECT_EQ(png.width(), 600);
  EXPECT_GT(png.count_not(colours::kBackground), 1000);

  sim::SimulatorConfig config;
  config.participants = 1;
  config.trial_limit = 1;
  config.threads = 1;
  const Trial simulated = sim::simulate_corpus_trial(sim::plan_corpus(config), 0);
  const RenderResult s =
      render_trial_file(dir + "/sim.gif", simulated, options(160, 120, 5, View::kThreeQuarter, Camera::kFixed));
  EXPECT_EQ(s.frames.size(), 5u);
  EXPECT_THAT(s.summary, HasSubstr("drawing"));
  const test::DecodedGif gif(test::read_file(dir + "/sim.gif"));
  EXPECT_EQ(gif.frames(), 5);
  std::filesystem::remove_all(dir);
}

TEST(TrialRenderTest, BadRequestsAreClearErrors) {
  const Trial t = test::standing_figure(10);
  const FigureSource s = figure_source(t);
  EXPECT_THAT(error_of([&] { render_trial(s, ImageFormat::kPng, options(0, 100, 2, View::kFront, Camera::kFixed)); }),
              HasSubstr("width and height must be 1 .."));
  EXPECT_THAT(error_of([&] { render_trial(s, ImageFormat::kPng, options(60, 100, 10, View::kFront, Camera::kFixed)); }),
              HasSubstr("too narrow"));
  EXPECT_THAT(
      error_of([&] { render_trial(s, ImageFormat::kPng, options(100, 100, -1, View::kFront, Camera::kFixed)); }),
      HasSubstr("frame count"));
  RenderOptions o = options(100, 100, 2, View::kFront, Camera::kFixed);
  o.first_frame = 10;
  EXPECT_THAT(error_of([&] { render_trial(s, ImageFormat::kPng, o); }), HasSubstr("first frame 10 is outside"));
  o.first_frame = 5;
  o.last_frame = 3;
  EXPECT_THAT(error_of([&] { render_trial(s, ImageFormat::kPng, o); }), HasSubstr("is after last frame"));
  o.first_frame = 0;
  o.last_frame = 12;
  EXPECT_THAT(error_of([&] { render_trial(s, ImageFormat::kPng, o); }), HasSubstr("last frame 12 is outside"));
  EXPECT_THAT(error_of([&] { render_trial_file("x.bmp", t, {}); }), HasSubstr("unknown picture format"));
  EXPECT_THAT(error_of([&] { render_trial_file("/tmp/x.png", Trial::empty({"A"}, 0, 10), {}); }),
              HasSubstr("no frames"));
  EXPECT_THAT(error_of([&] { render_trial_file("/nonexistent-dir/x.png", t, {}); }),
              HasSubstr("/nonexistent-dir/x.png"));
  EXPECT_THAT(error_of([] { parse_camera("orbit"); }), HasSubstr("unknown camera 'orbit'"));
  // A trial whose markers are all gaps draws only the floor, without failing.
  const Trial gaps = Trial::empty({"LFHD", "BOWL"}, 3, 10);
  const test::DecodedPng png(
      render_trial(figure_source(gaps), ImageFormat::kPng, options(300, 100, 3, View::kTop, Camera::kFollow)));
  EXPECT_EQ(png.width(), 300);
}

}  // namespace
}  // namespace motion::render
