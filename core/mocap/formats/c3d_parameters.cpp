#include "core/mocap/formats/c3d_parameters.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/mocap/format_error.h"

namespace motion::c3d {
namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);
constexpr int kMaxDimensions = 7;

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return out;
}

void warn(std::vector<std::string>& warnings, std::size_t at, const std::string& what) {
  warnings.push_back("byte " + std::to_string(at) + ": " + what);
}

}  // namespace

int64_t Parameter::elements() const {
  int64_t n = 1;
  for (const int d : dimensions) n *= d;
  return n;
}

double decimal_value(float f) {
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, f);
  double value = f;
  std::from_chars(buffer, written.ptr, value);
  return value;
}

ParameterSection::ParameterSection(const unsigned char* bytes, std::size_t size, const std::string& source,
                                   const Codec& codec)
    : bytes_(bytes), size_(size), source_(source), codec_(codec) {}

void ParameterSection::fail(std::size_t offset, const std::string& what) const {
  throw MocapFormatError(source_, -1, static_cast<int64_t>(offset), what);
}

// The end of the parameters: the end of the section, or a zero name length
// or group id.
bool ParameterSection::is_end(std::size_t pos) const {
  return pos + 2 > end_ || bytes_[pos] == 0 || bytes_[pos + 1] == 0;
}

// The item starting at `pos`, if one plausibly does: a non-zero group id, a
// name of printable ASCII and an offset word inside the section.
std::optional<ParameterSection::Item> ParameterSection::item_at(std::size_t pos) const {
  if (pos < start_ + 4 || is_end(pos)) return std::nullopt;
  const auto length = static_cast<std::size_t>(std::abs(static_cast<int>(static_cast<signed char>(bytes_[pos]))));
  Item item;
  item.pos = pos;
  item.id = static_cast<signed char>(bytes_[pos + 1]);
  item.offset_at = pos + 2 + length;
  if (item.offset_at + 2 > end_) return std::nullopt;
  for (std::size_t i = pos + 2; i < item.offset_at; ++i) {
    if (bytes_[i] < 0x20 || bytes_[i] > 0x7e) return std::nullopt;
  }
  item.name = upper(std::string_view(reinterpret_cast<const char*>(bytes_ + pos + 2), length));
  item.to_next = codec_.u16(bytes_ + item.offset_at);
  return item;
}

void ParameterSection::read(std::size_t start, std::size_t end, std::vector<std::string>& warnings) {
  start_ = start;
  end_ = std::min(end, size_);
  std::size_t pos = start + 4;
  if (!is_end(pos) && !item_at(pos)) {
    warn(warnings, pos, "no group or parameter starts at the beginning of the parameter section; no parameters read");
    return;
  }
  while (!is_end(pos)) {
    const Item item = *item_at(pos);
    const std::size_t declared = item.offset_at + item.to_next;
    const bool declared_ok = item.to_next >= 2 && declared <= end_ && is_successor(declared);
    const std::size_t limit = item.to_next != 0 && declared_ok ? declared : end_;
    const std::size_t own_end = item.id < 0 ? store_group(item, warnings) : store_parameter(item, limit, warnings);
    if (item.to_next == 0) break;
    if (declared_ok) {
      pos = declared;
      continue;
    }
    const std::optional<std::size_t> next = next_position(item, own_end, warnings);
    if (!next) break;
    pos = *next;
  }
}

// Where the walk goes on after an item whose offset is broken: the end of
// its own content when an item (or the end) is found there.
std::optional<std::size_t> ParameterSection::next_position(const Item& item, std::size_t own_end,
                                                           std::vector<std::string>& warnings) {
  const std::size_t declared = item.offset_at + item.to_next;
  const std::string problem =
      "the offset " + std::to_string(item.to_next) + " to the next item after '" + item.name + "' " +
      (item.to_next < 2 || declared > end_
           ? "points outside the parameter section (bytes " + std::to_string(start_) + " to " + std::to_string(end_) +
                 ")"
           : "points to byte " + std::to_string(declared) + ", where no group or parameter starts");
  if (own_end != kNone && own_end > item.offset_at && own_end <= end_ && is_successor(own_end)) {
    warn(warnings, item.offset_at,
         problem + "; read on at byte " + std::to_string(own_end) + ", where the item's content ends");
    return own_end;
  }
  warn(warnings, item.offset_at,
       problem + ", and no item starts where its content ends; the parameters after it are not read");
  return std::nullopt;
}

// A group: its name under its id. Returns the end of its description.
std::size_t ParameterSection::store_group(const Item& item, std::vector<std::string>& warnings) {
  const int id = -item.id;
  const auto known = group_names_.find(id);
  if (known != group_names_.end() && known->second != item.name) {
    warn(warnings, item.pos,
         "group id " + std::to_string(id) + " is named '" + known->second + "' and '" + item.name +
             "'; the first is kept");
  } else if (known == group_names_.end()) {
    group_names_[id] = item.name;
    group_ids_.emplace(item.name, id);
  }
  const std::size_t description = item.offset_at + 2;
  if (description >= end_) return kNone;
  return description + 1 + bytes_[description];
}

// A parameter, unless it is damaged. Returns the end of its description (or
// kNone when its layout cannot be decoded); `limit` is where the next item
// starts.
std::size_t ParameterSection::store_parameter(const Item& item, std::size_t limit, std::vector<std::string>& warnings) {
  const std::size_t body = item.offset_at + 2;
  const auto skip = [&](std::size_t at, const std::string& why) {
    warn(warnings, at, "parameter '" + item.name + "' (group " + std::to_string(item.id) + ") " + why + "; not read");
  };
  if (body + 2 > end_) {
    skip(body, "is cut by the end of the parameter section");
    return kNone;
  }
  Parameter p;
  p.group_id = item.id;
  p.name = item.name;
  p.offset = item.pos;
  p.type = static_cast<signed char>(bytes_[body]);
  const int rank = bytes_[body + 1];
  if (p.type != kChar && p.type != kByte && p.type != kInt16 && p.type != kFloat32) {
    skip(body, "has data type " + std::to_string(p.type) + " (expected -1, 1, 2 or 4)");
    return kNone;
  }
  if (rank > kMaxDimensions || body + 2 + static_cast<std::size_t>(rank) > end_) {
    skip(body + 1, "has " + std::to_string(rank) + " dimensions (at most 7 that fit in the section)");
    return kNone;
  }
  for (int d = 0; d < rank; ++d) p.dimensions.push_back(bytes_[body + 2 + static_cast<std::size_t>(d)]);
  p.data_offset = body + 2 + static_cast<std::size_t>(rank);
  p.data_bytes = static_cast<std::size_t>(p.elements()) * static_cast<std::size_t>(std::abs(p.type));
  const std::size_t data_end = p.data_offset + p.data_bytes;
  const std::size_t own_end = data_end < end_ ? data_end + 1 + bytes_[data_end] : kNone;
  if (data_end > limit) {
    skip(p.data_offset, "has " + std::to_string(p.data_bytes) + " bytes of data, which run past its item (to byte " +
                            std::to_string(limit) + ")");
    return own_end;
  }
  const auto key = std::make_pair(p.group_id, p.name);
  if (parameters_.count(key) != 0) {
    warn(warnings, item.pos,
         "parameter '" + p.name + "' is defined twice in group " + std::to_string(p.group_id) + "; the first is kept");
    return own_end;
  }
  parameters_.emplace(key, std::move(p));
  return own_end;
}

const Parameter* ParameterSection::find(const std::string& group, const std::string& name) const {
  const auto g = group_ids_.find(group);
  if (g == group_ids_.end()) return nullptr;
  const auto p = parameters_.find(std::make_pair(g->second, name));
  return p == parameters_.end() ? nullptr : &p->second;
}

std::string ParameterSection::qualified(const Parameter& p) const {
  const auto g = group_names_.find(p.group_id);
  return (g == group_names_.end() ? std::to_string(p.group_id) : g->second) + ":" + p.name;
}

void ParameterSection::need_scalar(const Parameter& p) const {
  if (p.elements() < 1) fail(p.data_offset, qualified(p) + " has no value");
  if (p.type == kChar) fail(p.offset, qualified(p) + " is text, expected a number");
}

uint64_t ParameterSection::count_value(const Parameter& p) const {
  need_scalar(p);
  const unsigned char* data = bytes_ + p.data_offset;
  if (p.type == kByte) return data[0];
  if (p.type == kInt16) return codec_.u16(data);
  const float f = codec_.f32(data);
  if (!(f >= 0) || f != std::floor(f) || f > 1e15f) {
    fail(p.data_offset, qualified(p) + " is " + std::to_string(f) + ", expected a whole number >= 0");
  }
  return static_cast<uint64_t>(f);
}

double ParameterSection::real_value(const Parameter& p) const {
  need_scalar(p);
  const unsigned char* data = bytes_ + p.data_offset;
  if (p.type == kByte) return static_cast<signed char>(data[0]);
  if (p.type == kInt16) return codec_.i16(data);
  return codec_.f32(data);
}

float ParameterSection::float_value(const Parameter& p) const {
  need_scalar(p);
  if (p.type != kFloat32) return static_cast<float>(real_value(p));
  return codec_.f32(bytes_ + p.data_offset);
}

std::vector<std::string> ParameterSection::strings(const Parameter& p) const {
  if (p.type != kChar) fail(p.data_offset, qualified(p) + " is not text");
  std::vector<std::string> out;
  const std::size_t length = p.dimensions.empty() ? 1 : static_cast<std::size_t>(p.dimensions[0]);
  const std::size_t count = length == 0 ? 0 : p.data_bytes / length;
  for (std::size_t i = 0; i < count; ++i) {
    out.emplace_back(reinterpret_cast<const char*>(bytes_ + p.data_offset + i * length), length);
  }
  return out;
}

}  // namespace motion::c3d
