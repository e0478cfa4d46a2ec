// motiond built without the playground (clients/playground's node_modules was not installed).
#include "server/playground_assets.h"

namespace motion::server {

const std::vector<PlaygroundAsset>& playground_assets() {
  static const std::vector<PlaygroundAsset> none;
  return none;
}

}  // namespace motion::server
