#include <stdexcept>

#include "client/motion_picture.h"

namespace motion::client {

bool can_draw_motions() { return false; }

std::size_t draw_motion(const std::string&, const std::string&, const std::string&, const Trial&) {
  throw std::runtime_error("this motionctl was built without drawing (MOTION_CLIENT_RENDER=OFF)");
}

}  // namespace motion::client
