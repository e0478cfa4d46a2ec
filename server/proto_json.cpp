#include "server/proto_json.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <charconv>
#include <cmath>
#include <vector>

#include "server/json_log_format.h"

namespace motion::server {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

void append_string(std::string_view text, std::string& out) {
  out += '"';
  append_json_escaped(text, out);
  out += '"';
}

template <class Number>
void append_number(Number v, std::string& out) {
  if constexpr (std::is_floating_point_v<Number>) {
    if (std::isnan(v)) return void(out += "\"NaN\"");
    if (std::isinf(v)) return void(out += v > 0 ? "\"Infinity\"" : "\"-Infinity\"");
  }
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  out.append(text, end);
}

void append_base64(const std::string& bytes, std::string& out) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out += '"';
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t n = (static_cast<uint8_t>(bytes[i]) << 16) | (static_cast<uint8_t>(bytes[i + 1]) << 8) |
                       static_cast<uint8_t>(bytes[i + 2]);
    for (int shift : {18, 12, 6, 0}) out += kAlphabet[(n >> shift) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t n = static_cast<uint8_t>(bytes[i]) << 16;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t n = (static_cast<uint8_t>(bytes[i]) << 16) | (static_cast<uint8_t>(bytes[i + 1]) << 8);
    for (int shift : {18, 12, 6}) out += kAlphabet[(n >> shift) & 63];
    out += '=';
  }
  out += '"';
}

void append_message(const Message& m, std::string& out);

// Element `index` of a repeated field (index < 0: the singular field's value).
void append_value(const Message& m, const FieldDescriptor* f, int index, std::string& out) {
  const Reflection* r = m.GetReflection();
  const bool rep = index >= 0;
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      return append_number(rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f), out);
    case FieldDescriptor::CPPTYPE_UINT32:
      return append_number(rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f), out);
    case FieldDescriptor::CPPTYPE_INT64:
      out += '"';
      append_number(rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f), out);
      return void(out += '"');
    case FieldDescriptor::CPPTYPE_UINT64:
      out += '"';
      append_number(rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f), out);
      return void(out += '"');
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return append_number(rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f), out);
    case FieldDescriptor::CPPTYPE_FLOAT:
      return append_number(rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f), out);
    case FieldDescriptor::CPPTYPE_BOOL:
      return void(out += (rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f)) ? "true" : "false");
    case FieldDescriptor::CPPTYPE_ENUM: {
      const int number = rep ? r->GetRepeatedEnumValue(m, f, index) : r->GetEnumValue(m, f);
      const auto* value = f->enum_type()->FindValueByNumber(number);
      if (value) return append_string(value->name(), out);
      return append_number(number, out);
    }
    case FieldDescriptor::CPPTYPE_STRING: {
      std::string scratch;
      const std::string& s =
          rep ? r->GetRepeatedStringReference(m, f, index, &scratch) : r->GetStringReference(m, f, &scratch);
      if (f->type() == FieldDescriptor::TYPE_BYTES) return append_base64(s, out);
      return append_string(s, out);
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return append_message(rep ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f), out);
  }
}

// The elements of a repeated float, double, int32 or uint32 field, comma-separated, read
// through one RepeatedFieldRef (the per-element reflection lookups cost as much as the
// formatting for a marker array); false for other types.
template <class Number>
void append_numbers(const Message& m, const FieldDescriptor* f, std::string& out) {
  const auto values = m.GetReflection()->GetRepeatedFieldRef<Number>(m, f);
  for (int i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    append_number(values.Get(i), out);
  }
}

bool append_packed_numbers(const Message& m, const FieldDescriptor* f, std::string& out) {
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_FLOAT:
      return append_numbers<float>(m, f, out), true;
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return append_numbers<double>(m, f, out), true;
    case FieldDescriptor::CPPTYPE_INT32:
      return append_numbers<int32_t>(m, f, out), true;
    case FieldDescriptor::CPPTYPE_UINT32:
      return append_numbers<uint32_t>(m, f, out), true;
    default:
      return false;
  }
}

// A map entry's key as a JSON object key (always a string).
void append_map_key(const Message& entry, const FieldDescriptor* key, std::string& out) {
  if (key->cpp_type() == FieldDescriptor::CPPTYPE_STRING) return append_value(entry, key, -1, out);
  std::string number;
  append_value(entry, key, -1, number);
  if (number.front() == '"') return void(out += number);  // 64-bit keys are quoted already
  out += '"' + number + '"';
}

void append_field(const Message& m, const FieldDescriptor* f, std::string& out) {
  const Reflection* r = m.GetReflection();
  append_string(f->json_name(), out);
  out += ':';
  if (f->is_map()) {
    out += '{';
    const FieldDescriptor* key = f->message_type()->map_key();
    const FieldDescriptor* value = f->message_type()->map_value();
    for (int i = 0; i < r->FieldSize(m, f); ++i) {
      const Message& entry = r->GetRepeatedMessage(m, f, i);
      if (i) out += ',';
      append_map_key(entry, key, out);
      out += ':';
      append_value(entry, value, -1, out);
    }
    return void(out += '}');
  }
  if (f->is_repeated()) {
    out += '[';
    if (!append_packed_numbers(m, f, out)) {
      for (int i = 0; i < r->FieldSize(m, f); ++i) {
        if (i) out += ',';
        append_value(m, f, i, out);
      }
    }
    return void(out += ']');
  }
  append_value(m, f, -1, out);
}

void append_message(const Message& m, std::string& out) {
  std::vector<const FieldDescriptor*> fields;
  m.GetReflection()->ListFields(m, &fields);  // set fields only, in field-number order
  out += '{';
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    append_field(m, fields[i], out);
  }
  out += '}';
}

}  // namespace

std::string to_canonical_json(const google::protobuf::Message& message) {
  std::string out;
  out.reserve(static_cast<std::size_t>(message.ByteSizeLong()) * 2 + 64);
  append_message(message, out);
  return out;
}

}  // namespace motion::server
