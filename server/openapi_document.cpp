#include "server/openapi_document.h"

#include <google/protobuf/descriptor.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

#include "motion/v1/motion.pb.h"

namespace motion::server {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using nlohmann::json;

// One HTTP route of the gateway as the document describes it.
struct OpenApiRoute {
  const char* method;  // "get", "post", "put"
  const char* path;    // OpenAPI path template, e.g. /v1/models/{name}/versions
  const char* summary;
  const char* request;   // the body's message (full name), or nullptr
  const char* response;  // the 200 answer's message (full name), or nullptr
  const char* statuses;  // the other statuses it answers, e.g. "400 401 429"
};

constexpr OpenApiRoute kRoutes[] = {
    {"post", "/v1/classify", "Classify sequences (weight, balance, strategy)", "motion.v1.ClassifyRequest",
     "motion.v1.ClassifyResponse", "400 401 404 413 415 429 500 503"},
    {"post", "/v1/classify:stream", "A whole ClassifyStream in one request: its chunks in, every event out",
     "motion.v1.ClassifyStreamChunks", "motion.v1.ClassifyStreamEvents", "400 413 415 429 500 503"},
    {"post", "/v1/generate", "Generate motions of a carry", "motion.v1.GenerateRequest", "motion.v1.GenerateResponse",
     "400 404 413 415 429 500 503"},
    {"get", "/v1/models", "The models, their versions and state", nullptr, "motion.v1.ListModelsResponse", "500"},
    {"post", "/v1/models:reload", "Rescan the model repository (bearer token)", "motion.v1.ReloadModelsRequest",
     "motion.v1.ReloadModelsResponse", "401 403 415 500"},
    {"put", "/v1/models/{name}/versions", "Version policy, labels and rollback of a model (bearer token)",
     "motion.v1.UpdateModelVersionsRequest", "motion.v1.UpdateModelVersionsResponse", "400 401 403 404 415 500"},
    {"get", "/v1/health", "Ready when a model serves", nullptr, nullptr, "503"},
    {"get", "/v1/openapi.json", "This document", nullptr, nullptr, ""},
};

std::string schema_name(const Descriptor* d) { return std::string(d->name()); }

json scalar_schema(const FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_UINT32:
      return {{"type", "integer"}, {"format", f->cpp_type() == FieldDescriptor::CPPTYPE_INT32 ? "int32" : "uint32"}};
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT64:  // canonical JSON: a decimal string (numbers are accepted too)
      return {{"type", "string"},
              {"format", f->cpp_type() == FieldDescriptor::CPPTYPE_INT64 ? "int64" : "uint64"},
              {"pattern", "^-?[0-9]+$"}};
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT:
      return {{"type", "number"}};
    case FieldDescriptor::CPPTYPE_BOOL:
      return {{"type", "boolean"}};
    case FieldDescriptor::CPPTYPE_ENUM: {
      json values = json::array();
      for (int i = 0; i < f->enum_type()->value_count(); ++i) values.push_back(f->enum_type()->value(i)->name());
      return {{"type", "string"}, {"enum", values}};
    }
    case FieldDescriptor::CPPTYPE_STRING:
      if (f->type() == FieldDescriptor::TYPE_BYTES) return {{"type", "string"}, {"format", "byte"}};
      return {{"type", "string"}};
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return {{"$ref", "#/components/schemas/" + schema_name(f->message_type())}};
  }
  return json::object();
}

json field_schema(const FieldDescriptor* f) {
  if (f->is_map()) {
    return {{"type", "object"}, {"additionalProperties", scalar_schema(f->message_type()->map_value())}};
  }
  if (f->is_repeated()) return {{"type", "array"}, {"items", scalar_schema(f)}};
  return scalar_schema(f);
}

// The schema of `d` and of every message it reaches, into `schemas`.
void add_schema(const Descriptor* d, json& schemas, std::set<const Descriptor*>& seen) {
  if (!seen.insert(d).second) return;
  json properties = json::object();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    properties[std::string(f->json_name())] = field_schema(f);
    const Descriptor* inner = f->is_map() ? f->message_type()->map_value()->message_type() : f->message_type();
    if (inner) add_schema(inner, schemas, seen);
  }
  schemas[schema_name(d)] = {{"type", "object"},
                             {"description", std::string(d->full_name()) + " (proto/motion/v1/motion.proto)"},
                             {"properties", properties}};
}

json error_response(const std::string& code) {
  return {{"description", "HTTP " + code},
          {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
}

json operation(const OpenApiRoute& r, json& schemas, std::set<const Descriptor*>& seen) {
  const auto* pool = google::protobuf::DescriptorPool::generated_pool();
  json op = {{"summary", r.summary}, {"responses", json::object()}};
  if (r.request) {
    const Descriptor* d = pool->FindMessageTypeByName(r.request);
    add_schema(d, schemas, seen);
    op["requestBody"] = {
        {"required", false},
        {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/" + schema_name(d)}}}}}}}};
  }
  json ok = {{"description", "OK"}};
  if (r.response) {
    const Descriptor* d = pool->FindMessageTypeByName(r.response);
    add_schema(d, schemas, seen);
    ok["content"] = {{"application/json", {{"schema", {{"$ref", "#/components/schemas/" + schema_name(d)}}}}}};
  } else if (std::string(r.path) == "/v1/health") {
    ok["content"] = {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Health"}}}}}};
  } else {
    ok["content"] = {{"application/json", {{"schema", {{"type", "object"}}}}}};
  }
  op["responses"]["200"] = ok;
  std::istringstream codes(r.statuses);
  for (std::string code; codes >> code;) {
    op["responses"][code] =
        code == "503" && std::string(r.path) == "/v1/health"
            ? json{{"description", "not serving"},
                   {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Health"}}}}}}}}
            : error_response(code);
  }
  if (std::string(r.path).find("{name}") != std::string::npos) {
    op["parameters"] = json::array({{{"name", "name"},
                                     {"in", "path"},
                                     {"required", true},
                                     {"schema", {{"type", "string"}, {"pattern", "^[A-Za-z0-9._-]{1,128}$"}}}}});
  }
  return op;
}

std::string build() {
  json schemas = {
      {"Error",
       {{"type", "object"},
        {"description", "Every refusal: the HTTP status, the gRPC status's name (when the service answered) and why"},
        {"required", json::array({"code", "message"})},
        {"properties",
         {{"code", {{"type", "integer"}}}, {"status", {{"type", "string"}}}, {"message", {{"type", "string"}}}}}}},
      {"Health",
       {{"type", "object"},
        {"properties", {{"status", {{"type", "string"}, {"enum", json::array({"SERVING", "NOT_SERVING"})}}}}}}}};
  std::set<const Descriptor*> seen;
  json paths = json::object();
  for (const OpenApiRoute& r : kRoutes) paths[r.path][r.method] = operation(r, schemas, seen);
  const json doc = {
      {"openapi", "3.0.3"},
      {"info",
       {{"title", "motiond HTTP/JSON API"},
        {"version", "v1"},
        {"description",
         "The MotionService over HTTP: bodies in protobuf's canonical JSON mapping of proto/motion/v1/motion.proto; "
         "errors as {code, status, message} with gRPC statuses mapped as Google's API design guide maps them. "
         "Admin routes need 'Authorization: Bearer <token>' when the server has one. Train is gRPC-only."}}},
      {"paths", paths},
      {"components",
       {{"schemas", schemas}, {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
  return doc.dump(2);
}

}  // namespace

const std::string& openapi_document() {
  static const std::string document = build();
  return document;
}

}  // namespace motion::server
