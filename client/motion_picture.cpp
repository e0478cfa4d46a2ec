#include "client/motion_picture.h"

#include "render/trial_render.h"

namespace motion::client {

bool can_draw_motions() { return true; }

std::size_t draw_motion(const std::string& path, const std::string& format, const std::string& view, const Trial& t) {
  render::RenderOptions picture;
  picture.view = render::parse_view(view);
  if (format == "gif") {
    picture.width = 360;
    picture.height = 270;
  }
  return render::render_trial_file(path, t, picture).frames.size();
}

}  // namespace motion::client
