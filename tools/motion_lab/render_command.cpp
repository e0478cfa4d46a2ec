// motion-lab render: a trial's stick figure, its solved skeleton or both as a
// PNG filmstrip, an SVG or an animated GIF (render/trial_render.h).
//   motion-lab render FILE --out OUT.png|.svg|.gif [--width W] [--height H] [--frames N]
//                     [--view front|side|top|three-quarter] [--first F] [--last L]
//                     [--camera fixed|follow] [--aliases FILE] [--no-captions]
//                     [--draw markers|skeleton|both]
#include <cstdio>
#include <memory>

#include "core/mocap/formats/trial_file.h"
#include "core/mocap/naming/marker_mapping.h"
#include "render/projection.h"
#include "render/trial_render.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

namespace {

struct RenderArgs {
  std::string file, out, view = "three-quarter", camera, aliases, draw = "markers";
  int width = 1200, height = 300, frames = 0;
  int64_t first = 0, last = -1;
  bool no_captions = false;
};

}  // namespace

void add_render_command(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render",
                                     "draw a trial's stick figure and/or its solved skeleton: PNG filmstrip, SVG "
                                     "filmstrip or animated GIF (by --out's "
                                     "extension)");
  cmd->add_option("file", a->file, "a trial: Vicon Nexus CSV, C3D or trial JSON (motionctl generate --format json)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "OUT.png (filmstrip), OUT.svg (filmstrip) or OUT.gif (animation)")->required();
  cmd->add_option("--width", a->width, "picture width in pixels")->capture_default_str();
  cmd->add_option("--height", a->height, "picture height in pixels")->capture_default_str();
  cmd->add_option("--frames", a->frames,
                  "filmstrip panels or animation frames, evenly spaced (0: 6 panels; GIF: every frame, at most "
                  "25 a second and 300)")
      ->capture_default_str();
  cmd->add_option("--view", a->view, "front, side, top or three-quarter")->capture_default_str();
  cmd->add_option("--first", a->first, "first frame of the range (0-based)")->capture_default_str();
  cmd->add_option("--last", a->last, "last frame of the range, inclusive (-1: the trial's last)")
      ->capture_default_str();
  cmd->add_option("--camera", a->camera,
                  "fixed (the whole scene in every panel) or follow (each panel centred on its figure); "
                  "default: follow for PNG/SVG, fixed for GIF");
  cmd->add_option("--aliases", a->aliases, "marker alias file: lab_name,canonical_name per line")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-captions", a->no_captions, "no time caption under each panel / frame");
  cmd->add_option("--draw", a->draw,
                  "markers (the stick figure), skeleton (the skeleton solved from the markers: joints, bones with "
                  "elbows and knees) or both over each other")
      ->check(CLI::IsMember({"markers", "skeleton", "both"}))
      ->capture_default_str();
  cmd->callback([a] {
    render::RenderOptions o;
    o.width = a->width;
    o.height = a->height;
    o.frames = a->frames;
    o.view = render::parse_view(a->view);
    if (!a->camera.empty()) o.camera = render::parse_camera(a->camera);
    o.first_frame = a->first;
    o.last_frame = a->last;
    o.captions = !a->no_captions;
    o.draw = render::parse_figure_draw(a->draw);
    if (!a->aliases.empty()) o.aliases = read_marker_aliases_file(a->aliases);
    render::image_format_of(a->out);  // an unknown extension fails before the trial is read
    const Trial trial = read_trial_file(a->file);
    const render::RenderResult r = render::render_trial_file(a->out, trial, o);
    std::printf("%s\n", r.summary.c_str());
    std::printf("wrote %s (%dx%d, %zu frame(s) of %lld, %s view, %zu bytes)\n", a->out.c_str(), o.width, o.height,
                r.frames.size(), static_cast<long long>(trial.frames), render::view_name(o.view).c_str(), r.bytes);
  });
}

}  // namespace motion::lab
