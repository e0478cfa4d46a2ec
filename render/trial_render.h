// Pictures of a trial's stick figure (stick_figure.h, scene_painter.h):
//   .png  a filmstrip: `frames` evenly spaced frames side by side, as in the
//         study's figures (default 6)
//   .svg  the same filmstrip as vector graphics
//   .gif  an animation of `frames` evenly spaced frames (default: every frame
//         of the range, at most 25 a second and 300 in all), playing in real
//         time and looping
// over the frame range [first_frame, last_frame], seen from one view.
//
// Camera: kFixed frames the whole scene (every selected frame's figure and
// the floor) identically in every panel, so the figure moves across the
// picture; kFollow keeps one scale for all panels but centres each on its
// own frame's figure, so the figure is as large as the panel allows and
// the floor grid shows the motion. Default: follow for filmstrips, fixed
// for animations.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/trial.h"
#include "render/canvas.h"
#include "render/projection.h"
#include "render/skeleton_figure.h"
#include "render/stick_figure.h"

namespace motion::render {

enum class Camera { kFixed, kFollow };
Camera parse_camera(const std::string& name);  // "fixed" | "follow", else std::invalid_argument

struct RenderOptions {
  int width = 1200;
  int height = 300;
  int frames = 0;  // panels or animation frames; 0: the default above
  View view = View::kThreeQuarter;
  std::optional<Camera> camera;  // default: follow for PNG / SVG, fixed for GIF
  int64_t first_frame = 0;
  int64_t last_frame = -1;  // inclusive; -1: the trial's last frame
  bool captions = true;     // the time of each panel / frame, when there is room
  // The markers' stick figure, the skeleton solved from them
  // (core/mocap/skeleton/skeleton.h; the bowl ring stays), or both over each other.
  FigureDraw draw = FigureDraw::kMarkers;
  MarkerAliases aliases;
};

// `count` frames evenly spaced over [first, last] (both ends included,
// rounded to the nearest frame, no repeats: at most last - first + 1).
std::vector<int64_t> evenly_spaced_frames(int64_t first, int64_t last, int count);

// Where each panel of a filmstrip goes and how the world maps into it. The
// panels are width / frames pixels wide (the last takes the rounding) and a
// caption strip is kept at the bottom when there is room. An animation's
// layout has one panel per frame too, each the whole picture.
class FilmstripLayout {
 public:
  FilmstripLayout(const FigureSource& source, const std::vector<int64_t>& frames, View view, Camera camera, int width,
                  int height, bool captions, bool animation = false);
  std::size_t panels() const { return rects_.size(); }
  const PixelRect& panel(std::size_t i) const { return rects_.at(i); }
  const Projection& projection(std::size_t i) const { return projections_.at(i); }
  bool captions() const { return caption_height_ > 0; }
  double caption_height() const { return caption_height_; }

 private:
  std::vector<PixelRect> rects_;
  std::vector<Projection> projections_;
  double caption_height_ = 0;
};

struct RenderResult {
  ImageFormat format;
  std::vector<int64_t> frames;  // the frames drawn
  std::string summary;          // what of the trial was drawn (FigureSource::summary)
  std::size_t bytes = 0;
};

// The frames a render would draw (validates the range and count).
std::vector<int64_t> frames_to_render(const Trial& trial, ImageFormat format, const RenderOptions& options);

// The picture's bytes. Throws std::invalid_argument naming the problem for a
// bad size (canvas.h), a frame range outside the trial (or first > last), a
// negative frame count, an empty trial, a skeleton to draw that the source
// lacks (FigureSource::solved); std::runtime_error if cairo or giflib fail.
std::string render_trial(const FigureSource& source, ImageFormat format, const RenderOptions& options,
                         std::vector<int64_t>* frames_drawn = nullptr);
// Renders `trial` into `path` (format by extension; atomic write), fitting
// its skeleton first when options.draw shows it (std::invalid_argument for a
// trial without the 15 body markers then).
RenderResult render_trial_file(const std::string& path, const Trial& trial, const RenderOptions& options);

}  // namespace motion::render
