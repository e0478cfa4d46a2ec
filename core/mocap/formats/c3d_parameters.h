// The parameter section of a C3D file, read as BTK and ezc3d read it.
//
// An item is a group or a parameter: a name length (negative = locked) and a
// group id (negative = group), the name, a 16-bit offset from that word to the
// next item (0 = last item), then for a group a description, for a parameter
// its type (-1 char, 1 byte, 2 int16, 4 float), dimensions, data and
// description. Parameters may come before their group. The walk ends at an
// offset 0, at a zero name length or group id, or at the end of the section.
//
// Recovery, each with a warning ("byte N: ..."):
//   - an offset to the next item that points outside the section, or to a
//     byte where no item starts (a name of printable ASCII whose offset word
//     fits in the section), is replaced by the end of the item's own content
//     (type, dimensions, data, description) when an item or the end of the
//     parameters is found there. MIPS files whose writer stored an offset
//     little-endian read this way. When neither place holds an item, the walk
//     stops and the parameters read so far are kept.
//   - a parameter whose data runs past its next item (or the section), that
//     has an unknown type or more than 7 dimensions is not stored; the walk
//     goes on at its next item.
//   - a parameter defined twice in a group: the first is kept.
//   - a group id given two names: the first is kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mocap/formats/c3d_codec.h"

namespace motion::c3d {

struct Parameter {
  int group_id = 0;
  std::string name;  // upper case
  int type = 0;      // ParameterType
  std::vector<int> dimensions;
  std::size_t offset = 0;       // of the item (its name-length byte)
  std::size_t data_offset = 0;  // of the data
  std::size_t data_bytes = 0;

  int64_t elements() const;
};

class ParameterSection {
 public:
  // `bytes` is the whole file; errors name `source` and a byte offset.
  ParameterSection(const unsigned char* bytes, std::size_t size, const std::string& source, const Codec& codec);

  // Walks the items of the section [start, end): start is its first byte
  // (the 4-byte section header). Appends warnings to `warnings`.
  void read(std::size_t start, std::size_t end, std::vector<std::string>& warnings);

  bool empty() const { return parameters_.empty(); }
  const Parameter* find(const std::string& group, const std::string& name) const;
  std::string qualified(const Parameter& p) const;  // "POINT:USED"

  // A count: unsigned byte or 16-bit word, or an integral float >= 0.
  uint64_t count_value(const Parameter& p) const;
  double real_value(const Parameter& p) const;
  float float_value(const Parameter& p) const;  // the first value of a float parameter
  // Character data [length, count...] as count strings (one for rank <= 1).
  std::vector<std::string> strings(const Parameter& p) const;

 private:
  struct Item {
    std::size_t pos = 0;
    int id = 0;
    std::string name;
    std::size_t offset_at = 0;  // the next-item offset word
    uint16_t to_next = 0;
  };

  [[noreturn]] void fail(std::size_t offset, const std::string& what) const;
  bool is_end(std::size_t pos) const;
  std::optional<Item> item_at(std::size_t pos) const;
  bool is_successor(std::size_t pos) const { return is_end(pos) || item_at(pos).has_value(); }
  std::optional<std::size_t> next_position(const Item& item, std::size_t own_end, std::vector<std::string>& warnings);
  std::size_t store_group(const Item& item, std::vector<std::string>& warnings);
  std::size_t store_parameter(const Item& item, std::size_t limit, std::vector<std::string>& warnings);
  void need_scalar(const Parameter& p) const;

  const unsigned char* bytes_;
  std::size_t size_;
  const std::string& source_;
  const Codec& codec_;
  std::size_t start_ = 0;
  std::size_t end_ = 0;
  std::map<int, std::string> group_names_;  // id -> name
  std::map<std::string, int> group_ids_;    // name -> id
  std::map<std::pair<int, std::string>, Parameter> parameters_;
};

// A float as the shortest decimal that gives it back (119.88f -> 119.88, not
// 119.87999725...).
double decimal_value(float f);

}  // namespace motion::c3d
