// motionctl generate --render: a generated motion's stick-figure picture.
// motion_picture.cpp draws it with render/ (cairo, giflib); motionctl built
// with -DMOTION_CLIENT_RENDER=OFF links motion_picture_none.cpp instead, so
// the server image's motionctl loads no drawing libraries.
#pragma once

#include <cstddef>
#include <string>

#include "core/mocap/trial.h"

namespace motion::client {

// Whether this motionctl can draw (was built with MOTION_CLIENT_RENDER=ON).
bool can_draw_motions();

// Draws t to `path` as `format` (png, svg or gif) seen from `view` (front,
// side, top, three-quarter); returns the number of frames drawn. Throws
// std::exception on a bad view or a file that cannot be written, and when
// this motionctl cannot draw.
std::size_t draw_motion(const std::string& path, const std::string& format, const std::string& view, const Trial& t);

}  // namespace motion::client
