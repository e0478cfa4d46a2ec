#include "render/trial_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/colour.h"
#include "render/gif_writer.h"
#include "render/scene_painter.h"

namespace motion::render {
namespace {

constexpr double kMargin = 6;
constexpr double kCaptionHeight = 16;
constexpr double kMinPanelHeightForCaption = 100;
constexpr int kDefaultPanels = 6;
constexpr double kMaxGifFramesPerSecond = 25;
constexpr int kMaxGifFrames = 300;

void fill_background(cairo_t* cr, double width, double height) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, colours::kBackground.red(), colours::kBackground.green(), colours::kBackground.blue());
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_fill(cr);
  cairo_restore(cr);
}

std::string time_caption(const Trial& t, int64_t frame) {
  char text[64];
  std::snprintf(text, sizeof text, "t = %.2f s", static_cast<double>(frame) / t.frame_rate_hz);
  return text;
}

void paint_caption(cairo_t* cr, const PixelRect& panel, double caption_height, const std::string& text) {
  cairo_save(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_set_source_rgb(cr, colours::kText.red(), colours::kText.green(), colours::kText.blue());
  cairo_move_to(cr, panel.x + 0.5 * (panel.width - ext.width) - ext.x_bearing,
                panel.y + panel.height - 0.5 * caption_height + 4);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

// One panel: floor and figures clipped to the panel, then the caption. The
// bowl ring is drawn with the skeleton alone too.
void paint_panel(cairo_t* cr, const FigureSource& source, const Floor& floor, const FilmstripLayout& layout,
                 std::size_t i, int64_t frame, FigureDraw draw) {
  const PixelRect& r = layout.panel(i);
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height - layout.caption_height());
  cairo_clip(cr);
  paint_floor(cr, layout.projection(i), floor);
  StickFigure markers = stick_figure(source, frame);
  if (!draws_markers(draw)) {  // the bowl alone
    StickFigure bowl;
    bowl.bowl = markers.bowl;
    bowl.bowl_radius_m = markers.bowl_radius_m;
    markers = bowl;
  }
  paint_figure(cr, layout.projection(i), markers);
  if (draws_skeleton(draw)) paint_skeleton(cr, layout.projection(i), skeleton_figure(*source.solved, frame));
  cairo_restore(cr);
  if (layout.captions()) paint_caption(cr, r, layout.caption_height(), time_caption(source.trial, frame));
}

int gif_delay_cs(const Trial& t, const std::vector<int64_t>& frames, std::size_t i) {
  if (frames.size() < 2) return 100;
  const std::size_t j = i + 1 < frames.size() ? i : i - 1;
  const double seconds = static_cast<double>(frames[j + 1] - frames[j]) / t.frame_rate_hz;
  return static_cast<int>(std::clamp(std::lround(100 * seconds), 2L, 65535L));
}

}  // namespace

Camera parse_camera(const std::string& name) {
  if (name == "fixed") return Camera::kFixed;
  if (name == "follow") return Camera::kFollow;
  throw std::invalid_argument("unknown camera '" + name + "' (use fixed or follow)");
}

std::vector<int64_t> evenly_spaced_frames(int64_t first, int64_t last, int count) {
  if (first > last)
    throw std::invalid_argument("frame range: first frame " + std::to_string(first) + " is after last frame " +
                                std::to_string(last));
  if (count < 1) throw std::invalid_argument("frame count must be >= 1, not " + std::to_string(count));
  const int64_t available = last - first + 1;
  const int64_t n = std::min<int64_t>(count, available);
  std::vector<int64_t> frames;
  for (int64_t i = 0; i < n; ++i) {
    const double pos = n == 1 ? 0.5 * static_cast<double>(last - first)
                              : static_cast<double>(i) * static_cast<double>(last - first) / static_cast<double>(n - 1);
    const int64_t f = first + std::llround(pos);
    if (frames.empty() || f > frames.back()) frames.push_back(f);
  }
  return frames;
}

FilmstripLayout::FilmstripLayout(const FigureSource& source, const std::vector<int64_t>& frames, View view,
                                 Camera camera, int width, int height, bool captions, bool animation) {
  if (frames.empty()) throw std::invalid_argument("filmstrip: no frame to draw");
  const int n = static_cast<int>(frames.size());
  if (!animation && width / n < 8)
    throw std::invalid_argument("filmstrip: " + std::to_string(width) + " px is too narrow for " + std::to_string(n) +
                                " panels (at least 8 px each)");
  if (captions && height >= kMinPanelHeightForCaption) caption_height_ = kCaptionHeight;
  const double panel_w = animation ? width : std::floor(static_cast<double>(width) / n);
  for (int i = 0; i < n; ++i) {
    const double x = animation ? 0 : panel_w * i;
    rects_.push_back({x, 0, i + 1 == n ? width - x : panel_w, static_cast<double>(height)});
  }
  const Floor floor = floor_under(source);
  const auto drawing_rect = [this](const PixelRect& r) {
    return PixelRect{r.x, r.y, r.width, r.height - caption_height_};
  };
  if (camera == Camera::kFixed) {
    const WorldBox box = scene_box(source, frames, floor);
    for (const PixelRect& r : rects_) projections_.emplace_back(view, box, drawing_rect(r), kMargin);
    return;
  }
  // Follow: one scale that fits the largest frame, each panel centred on its frame.
  std::vector<ScreenBox> boxes;
  double max_w = 0.5, max_h = 0.5;
  for (const int64_t f : frames) {
    const StickFigure fig = stick_figure(source, f);
    WorldBox b;
    for (const auto& p : fig.markers) {
      b.add(p);
      b.add(Eigen::Vector3d(p.x(), p.y(), floor.z));  // down to the floor
    }
    if (fig.bowl) {
      b.add(*fig.bowl + Eigen::Vector3d(fig.bowl_radius_m, fig.bowl_radius_m, 0));
      b.add(*fig.bowl - Eigen::Vector3d(fig.bowl_radius_m, fig.bowl_radius_m, 0));
    }
    if (b.empty()) b.add(Eigen::Vector3d(0.5 * (floor.x0 + floor.x1), 0.5 * (floor.y0 + floor.y1), floor.z));
    boxes.push_back(screen_box(view, b));
    max_w = std::max(max_w, boxes.back().width());
    max_h = std::max(max_h, boxes.back().height());
  }
  const PixelRect first = drawing_rect(rects_.front());
  const double inner_w = std::min(first.width, drawing_rect(rects_.back()).width) - 2 * kMargin;
  const double inner_h = first.height - 2 * kMargin;
  if (!(inner_w > 0) || !(inner_h > 0))
    throw std::invalid_argument("filmstrip: " + std::to_string(width) + " x " + std::to_string(height) +
                                " px leaves no room to draw " + std::to_string(n) + " panels");
  const double scale = std::min(inner_w / max_w, inner_h / max_h);
  for (std::size_t i = 0; i < rects_.size(); ++i) {
    const ScreenBox& s = boxes[i];
    projections_.emplace_back(view, 0.5 * (s.umin + s.umax), 0.5 * (s.vmin + s.vmax), scale, drawing_rect(rects_[i]));
  }
}

std::vector<int64_t> frames_to_render(const Trial& trial, ImageFormat format, const RenderOptions& o) {
  if (trial.frames < 1) throw std::invalid_argument("the trial has no frames: nothing to draw");
  const int64_t last = o.last_frame < 0 ? trial.frames - 1 : o.last_frame;
  if (o.first_frame < 0 || o.first_frame >= trial.frames)
    throw std::invalid_argument("first frame " + std::to_string(o.first_frame) + " is outside the trial's 0 .. " +
                                std::to_string(trial.frames - 1));
  if (last >= trial.frames)
    throw std::invalid_argument("last frame " + std::to_string(last) + " is outside the trial's 0 .. " +
                                std::to_string(trial.frames - 1));
  if (o.frames < 0)
    throw std::invalid_argument("frame count must be >= 0 (0: default), not " + std::to_string(o.frames));
  int count = o.frames;
  if (count == 0) {
    if (format == ImageFormat::kGif) {
      const double span_s = static_cast<double>(last - o.first_frame) / trial.frame_rate_hz;
      const auto by_rate = static_cast<int64_t>(std::floor(span_s * kMaxGifFramesPerSecond)) + 1;
      count = static_cast<int>(std::min<int64_t>({by_rate, last - o.first_frame + 1, kMaxGifFrames}));
    } else {
      count = kDefaultPanels;
    }
  }
  if (format == ImageFormat::kGif && count > 10000)
    throw std::invalid_argument("at most 10000 animation frames, not " + std::to_string(count));
  return evenly_spaced_frames(o.first_frame, last, count);
}

std::string render_trial(const FigureSource& source, ImageFormat format, const RenderOptions& o,
                         std::vector<int64_t>* frames_drawn) {
  check_image_size(o.width, o.height, "picture size");
  if (!(source.trial.frame_rate_hz > 0) || !std::isfinite(source.trial.frame_rate_hz))
    throw std::invalid_argument("the trial's frame rate must be > 0 Hz");
  if (draws_skeleton(o.draw) && !source.solved)
    throw std::invalid_argument("drawing the skeleton: the figure source has no solved skeleton");
  const std::vector<int64_t> frames = frames_to_render(source.trial, format, o);
  if (frames_drawn != nullptr) *frames_drawn = frames;
  const Floor floor = floor_under(source);
  if (format == ImageFormat::kGif) {
    const Camera camera = o.camera.value_or(Camera::kFixed);
    const FilmstripLayout layout(source, frames, o.view, camera, o.width, o.height, o.captions, true);
    GifWriter gif(o.width, o.height, GifPalette::for_figures());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      Canvas canvas(ImageFormat::kPng, o.width, o.height);
      cairo_t* cr = canvas.context();
      fill_background(cr, o.width, o.height);
      paint_panel(cr, source, floor, layout, i, frames[i], o.draw);
      if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string("drawing: cairo: ") + cairo_status_to_string(cairo_status(cr)));
      gif.add_frame(canvas.pixels(), canvas.stride(), gif_delay_cs(source.trial, frames, i));
    }
    return gif.finish();
  }
  const Camera camera = o.camera.value_or(Camera::kFollow);
  const FilmstripLayout layout(source, frames, o.view, camera, o.width, o.height, o.captions);
  Canvas canvas(format, o.width, o.height);
  cairo_t* cr = canvas.context();
  fill_background(cr, o.width, o.height);
  for (std::size_t i = 0; i < frames.size(); ++i) paint_panel(cr, source, floor, layout, i, frames[i], o.draw);
  return canvas.finish();
}

RenderResult render_trial_file(const std::string& path, const Trial& trial, const RenderOptions& options) {
  const ImageFormat format = image_format_of(path);
  FigureSource source = figure_source(trial, options.aliases);
  if (draws_skeleton(options.draw)) {
    if (!source.skeleton)
      throw std::invalid_argument("drawing the skeleton needs the canonical body markers; the trial has none of them");
    source.solved = fit_skeleton(source.trial);
  }
  RenderResult r;
  r.format = format;
  r.summary = source.summary();
  const std::string bytes = render_trial(source, format, options, &r.frames);
  write_picture_file(path, bytes);
  r.bytes = bytes.size();
  return r;
}

}  // namespace motion::render
