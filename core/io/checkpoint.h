// Model checkpoints: named float32 tensors plus string metadata in one
// versioned, checksummed binary file.
//
// File layout (format version 1). Every integer is little-endian and fixed
// width; floats are IEEE-754 binary32 stored as their little-endian bit
// pattern, so values (NaN payloads included) round-trip bit-identically. There
// is no padding anywhere.
//
//   offset  size  field
//   ------  ----  -----------------------------------------------------------
//        0     8  magic "MOTNCKPT" (4D 4F 54 4E 43 4B 50 54)
//        8     4  u32 format version (1)
//       12     4  u32 flags, reserved, must be 0
//       16     8  u64 file length in bytes, including the trailing checksum
//       24     4  u32 metadata entry count M (<= kCheckpointMaxMetadataEntries)
//       28     4  u32 tensor count N (<= kCheckpointMaxTensors)
//       32     -  M metadata entries (written in ascending key order; readers require unique keys):
//                   u32 key length K (1..kCheckpointMaxNameBytes), K key bytes,
//                   u64 value length V (<= kCheckpointMaxMetadataValueBytes), V value bytes
//        -     -  N tensor entries, in the order of Checkpoint::tensors:
//                   u32 name length L (1..kCheckpointMaxNameBytes), L name bytes,
//                   u32 rank R (0..kCheckpointMaxRank),
//                   R x i64 dimensions (each 0..kCheckpointMaxDimension),
//                   prod(dimensions) x f32 values, row-major (a rank-0 tensor holds 1 value)
//   len-4      4  u32 CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as
//                 zlib's crc32) of bytes [0, len-4)
//
// Names and keys are arbitrary non-empty byte strings (UTF-8 by convention);
// tensor names and metadata keys must each be unique. Metadata values are
// opaque strings: callers store e.g. normalisation statistics as JSON, the
// label schema, provenance.
//
// Loading validates in this order: magic, version, flags, declared length
// against the actual size (truncation), checksum (corruption), then every
// count, length, rank and dimension against the limits below and against the
// bytes that remain, so a hostile size field can never cause an allocation
// larger than the file itself. Every failure throws CheckpointError whose
// message names the file and the problem (with the byte offset where there is
// one); nothing is returned unless the whole file parsed.
//
// Saving is atomic: the bytes go to a fresh temporary file in the target's
// directory, which is flushed and fsync'ed, renamed over the target, and the
// directory is fsync'ed. If anything fails before the rename, the temporary
// file is removed and any previous file at the target path is untouched; a
// crash can at worst leave a stray ".<name>.tmp-XXXXXX" beside the target,
// never a partial target. A replaced file keeps its permission bits; a new
// one gets 0644.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

inline constexpr char kCheckpointMagic[8] = {'M', 'O', 'T', 'N', 'C', 'K', 'P', 'T'};
inline constexpr uint32_t kCheckpointFormatVersion = 1;
inline constexpr std::size_t kCheckpointHeaderBytes = 24;  // magic, version, flags, file length

inline constexpr std::size_t kCheckpointMaxNameBytes = 4096;  // tensor names and metadata keys
inline constexpr uint64_t kCheckpointMaxMetadataValueBytes = uint64_t{1} << 30;
inline constexpr uint32_t kCheckpointMaxMetadataEntries = 1u << 16;
inline constexpr uint32_t kCheckpointMaxTensors = 1u << 20;
inline constexpr uint32_t kCheckpointMaxRank = 8;
inline constexpr int64_t kCheckpointMaxDimension = int64_t{1} << 40;

// Every checkpoint failure: unreadable/unwritable file, malformed contents,
// a checkpoint that cannot be serialised, or a mismatch when assigning.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  std::vector<std::pair<std::string, TensorF>> tensors;  // file order; names unique
  std::map<std::string, std::string> metadata;

  // The tensor called `name`, or nullptr.
  const TensorF* find(const std::string& name) const;
};

// The bytes of a checkpoint file. Throws CheckpointError if the checkpoint
// breaks a rule of the format (empty, over-long or duplicate name, undefined
// tensor, rank or dimension over the limit, too many entries).
std::string serialize_checkpoint(const Checkpoint& checkpoint);

// Parses checkpoint bytes; `source_name` (a path, or a label) prefixes every
// error message. The returned tensors own fresh storage.
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& source_name);

// Atomically writes `checkpoint` to `path` (see the header comment).
void save_checkpoint(const std::string& path, const Checkpoint& checkpoint);

// Reads and parses the file at `path`.
Checkpoint load_checkpoint(const std::string& path);

// What assign_named_tensors does with checkpoint tensors that no destination asks for.
enum class UnexpectedTensors { kReject, kIgnore };

// Copies checkpoint values into existing tensors (e.g. a module's parameters),
// all or nothing: first checks that destination names are unique, that every
// destination is defined and has a checkpoint tensor of the same name and
// shape, and (by default) that the checkpoint has no tensor left over; only
// if every check passes are the values copied into the destinations' storage.
// Otherwise throws CheckpointError listing every problem and leaves all
// destinations unchanged.
void assign_named_tensors(const Checkpoint& checkpoint,
                          const std::vector<std::pair<std::string, TensorF>>& destinations,
                          UnexpectedTensors unexpected = UnexpectedTensors::kReject);

// CRC-32 as used by the checksum field (IEEE, same values as zlib's crc32).
// `crc` continues a previous call; start from 0.
uint32_t crc32_ieee(std::string_view bytes, uint32_t crc = 0);

}  // namespace motion
