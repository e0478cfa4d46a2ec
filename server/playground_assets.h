// The browser playground's files (clients/playground: its page and script,
// and three.js from npm), assembled into motiond so it serves them with no
// network and no files at run time. Built when clients/playground's
// node_modules is installed (scripts/install-deps.sh runs npm ci there);
// otherwise there are none and motiond serves no playground.
#pragma once

#include <string_view>
#include <vector>

namespace motion::server {

struct PlaygroundAsset {
  std::string_view path;  // the URL path, e.g. "/" or "/static/three.module.min.js"
  std::string_view content_type;
  std::string_view body;
};

// Empty when motiond was built without the playground.
const std::vector<PlaygroundAsset>& playground_assets();

}  // namespace motion::server
