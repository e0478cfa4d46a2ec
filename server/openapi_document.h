// The OpenAPI 3 document of motiond's HTTP/JSON API (http_gateway.h),
// served at GET /v1/openapi.json. Its schemas are derived from the proto
// messages' descriptors (protobuf's canonical JSON mapping: lowerCamelCase
// names, 64-bit integers as strings, enums as their names, bytes as
// base64), so the document cannot drift from the messages the routes take.
#pragma once

#include <string>

namespace motion::server {

// The document as JSON text (built once).
const std::string& openapi_document();

}  // namespace motion::server
