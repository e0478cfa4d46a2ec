// A message as protobuf's canonical JSON (the HTTP/JSON API's answers): the
// field names' lowerCamelCase JSON names, default values left out (proto3
// optional fields printed when set), 64-bit integers as decimal strings, enums
// by name, bytes as base64, maps as objects, NaN and infinities as the strings
// "NaN", "Infinity", "-Infinity". Numbers are written by std::to_chars (the
// shortest text that reads back as the same float or double), which makes a
// motion of 1,536 floats about ten times faster to write than protobuf's
// MessageToJsonString (measured in docs/benchmarks.md); protobuf's
// JsonStringToMessage reads the output back to an equal message.
#pragma once

#include <google/protobuf/message.h>

#include <string>

namespace motion::server {

std::string to_canonical_json(const google::protobuf::Message& message);

}  // namespace motion::server
