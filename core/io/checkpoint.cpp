#include "core/io/checkpoint.h"

#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <unordered_map>

namespace motion {
namespace {

static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "the format stores IEEE-754 binary32");

constexpr bool kHostIsLittleEndian = std::endian::native == std::endian::little;
constexpr std::size_t kChecksumBytes = 4;
constexpr std::size_t kMinimumFileBytes = kCheckpointHeaderBytes + 8 + kChecksumBytes;  // header, counts, CRC
constexpr std::size_t kMinMetadataEntryBytes = 4 + 1 + 8;                               // key length, key, value length
constexpr std::size_t kMinTensorEntryBytes = 4 + 1 + 4 + 4;  // name length, name, rank, one value (rank 0)
constexpr std::size_t kMaxListedProblems = 20;

// ---------------------------------------------------------------------------
// Helpers.

constexpr std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    table[i] = c;
  }
  return table;
}

constexpr std::array<uint32_t, 256> kCrcTable = make_crc_table();

std::string hex32(uint32_t value) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%08x", value);
  return buffer;
}

std::string hex_bytes(std::string_view bytes) {
  std::string out;
  for (unsigned char c : bytes) {
    char buffer[4];
    std::snprintf(buffer, sizeof(buffer), "%s%02x", out.empty() ? "" : " ", c);
    out += buffer;
  }
  return out.empty() ? "(none)" : out;
}

// A short, printable rendering of a name for error messages.
std::string quote_name(std::string_view name) {
  constexpr std::size_t kMaxShown = 80;
  std::string out = "'";
  for (std::size_t i = 0; i < name.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", c);
      out += buffer;
    }
  }
  if (name.size() > kMaxShown) out += "...(" + std::to_string(name.size()) + " bytes)";
  return out + "'";
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw CheckpointError("checkpoint " + quote_name(source) + ": " + what);
}

[[noreturn]] void fail_serialize(const std::string& context, const std::string& what) {
  throw CheckpointError("cannot serialise checkpoint" + context + ": " + what);
}

[[noreturn]] void fail_save(const std::string& path, const std::string& what) {
  throw CheckpointError("cannot save checkpoint " + quote_name(path) + ": " + what);
}

uint32_t load_u32(const char* p) {
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(p[i]);
  return value;
}

uint64_t load_u64(const char* p) {
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(p[i]);
  return value;
}

void store_u32(char* p, uint32_t value) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<char>((value >> (8 * i)) & 0xffu);
}

void store_u64(char* p, uint64_t value) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<char>((value >> (8 * i)) & 0xffu);
}

// ---------------------------------------------------------------------------
// Encoding.

class ByteWriter {
 public:
  explicit ByteWriter(std::size_t capacity) { out_.reserve(capacity); }

  void u32(uint32_t value) {
    char buffer[4];
    store_u32(buffer, value);
    out_.append(buffer, 4);
  }
  void u64(uint64_t value) {
    char buffer[8];
    store_u64(buffer, value);
    out_.append(buffer, 8);
  }
  void bytes(std::string_view value) { out_.append(value); }
  void floats(const float* values, int64_t count) {
    if (count == 0) return;
    if constexpr (kHostIsLittleEndian) {
      out_.append(reinterpret_cast<const char*>(values), static_cast<std::size_t>(count) * 4);
    } else {
      for (int64_t i = 0; i < count; ++i) u32(std::bit_cast<uint32_t>(values[i]));
    }
  }

  std::string& buffer() { return out_; }

 private:
  std::string out_;
};

// Checks that `checkpoint` can be written and returns the exact file size.
std::size_t validate_for_writing(const Checkpoint& checkpoint, const std::string& context) {
  if (checkpoint.metadata.size() > kCheckpointMaxMetadataEntries) {
    fail_serialize(context, std::to_string(checkpoint.metadata.size()) + " metadata entries (maximum " +
                                std::to_string(kCheckpointMaxMetadataEntries) + ")");
  }
  if (checkpoint.tensors.size() > kCheckpointMaxTensors) {
    fail_serialize(context, std::to_string(checkpoint.tensors.size()) + " tensors (maximum " +
                                std::to_string(kCheckpointMaxTensors) + ")");
  }
  std::size_t total = kCheckpointHeaderBytes + 8 + kChecksumBytes;
  for (const auto& [key, value] : checkpoint.metadata) {
    if (key.empty() || key.size() > kCheckpointMaxNameBytes) {
      fail_serialize(context, "metadata key " + quote_name(key) + " has length " + std::to_string(key.size()) +
                                  " (must be 1.." + std::to_string(kCheckpointMaxNameBytes) + ")");
    }
    if (value.size() > kCheckpointMaxMetadataValueBytes) {
      fail_serialize(context, "metadata value for " + quote_name(key) + " is " + std::to_string(value.size()) +
                                  " bytes (maximum " + std::to_string(kCheckpointMaxMetadataValueBytes) + ")");
    }
    total += 4 + key.size() + 8 + value.size();
  }
  std::set<std::string_view> names;
  for (const auto& [name, tensor] : checkpoint.tensors) {
    if (name.empty() || name.size() > kCheckpointMaxNameBytes) {
      fail_serialize(context, "tensor name " + quote_name(name) + " has length " + std::to_string(name.size()) +
                                  " (must be 1.." + std::to_string(kCheckpointMaxNameBytes) + ")");
    }
    if (!names.insert(name).second) fail_serialize(context, "duplicate tensor name " + quote_name(name));
    if (!tensor.defined()) fail_serialize(context, "tensor " + quote_name(name) + " is undefined");
    const Shape& shape = tensor.shape();
    if (shape.size() > kCheckpointMaxRank) {
      fail_serialize(context, "tensor " + quote_name(name) + " has rank " + std::to_string(shape.size()) +
                                  " (maximum " + std::to_string(kCheckpointMaxRank) + ")");
    }
    for (int64_t d : shape) {
      if (d < 0 || d > kCheckpointMaxDimension) {
        fail_serialize(context, "tensor " + quote_name(name) + " has shape " + shape_to_string(shape) +
                                    " with a dimension outside 0.." + std::to_string(kCheckpointMaxDimension));
      }
    }
    total += 4 + name.size() + 4 + 8 * shape.size() + 4 * static_cast<std::size_t>(tensor.numel());
  }
  return total;
}

std::string serialize_with_context(const Checkpoint& checkpoint, const std::string& context) {
  const std::size_t total = validate_for_writing(checkpoint, context);
  ByteWriter writer(total);
  writer.bytes(std::string_view(kCheckpointMagic, sizeof(kCheckpointMagic)));
  writer.u32(kCheckpointFormatVersion);
  writer.u32(0);  // flags
  writer.u64(total);
  writer.u32(static_cast<uint32_t>(checkpoint.metadata.size()));
  writer.u32(static_cast<uint32_t>(checkpoint.tensors.size()));
  for (const auto& [key, value] : checkpoint.metadata) {
    writer.u32(static_cast<uint32_t>(key.size()));
    writer.bytes(key);
    writer.u64(value.size());
    writer.bytes(value);
  }
  for (const auto& [name, tensor] : checkpoint.tensors) {
    writer.u32(static_cast<uint32_t>(name.size()));
    writer.bytes(name);
    writer.u32(static_cast<uint32_t>(tensor.dim()));
    for (int64_t d : tensor.shape()) writer.u64(static_cast<uint64_t>(d));
    writer.floats(tensor.data(), tensor.numel());
  }
  std::string& out = writer.buffer();
  writer.u32(crc32_ieee(out));
  if (out.size() != total) throw std::logic_error("serialize_checkpoint: size bookkeeping is wrong");
  return std::move(out);
}

// ---------------------------------------------------------------------------
// Decoding.

// Bounds-checked reads from [offset, end) of a checkpoint's bytes.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::size_t begin, std::size_t end, const std::string& source)
      : bytes_(bytes), offset_(begin), end_(end), source_(source) {}

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return end_ - offset_; }

  uint32_t u32(const std::string& what) { return load_u32(take(4, what).data()); }
  uint64_t u64(const std::string& what) { return load_u64(take(8, what).data()); }

  std::string_view take(std::size_t count, const std::string& what) {
    if (count > remaining()) {
      fail(source_, "unexpected end of data at byte offset " + std::to_string(offset_) + " reading " + what +
                        ": need " + std::to_string(count) + " bytes, " + std::to_string(remaining()) +
                        " remain before the checksum");
    }
    std::string_view view = bytes_.substr(offset_, count);
    offset_ += count;
    return view;
  }

  [[noreturn]] void fail_at(std::size_t offset, const std::string& what) const {
    fail(source_, what + " at byte offset " + std::to_string(offset));
  }

 private:
  std::string_view bytes_;
  std::size_t offset_;
  std::size_t end_;
  const std::string& source_;
};

// Checks magic, version, flags, length and checksum; returns nothing on success.
void check_envelope(std::string_view bytes, const std::string& source) {
  const std::size_t size = bytes.size();
  if (size == 0) fail(source, "file is empty (truncated, or not a checkpoint)");
  const std::size_t magic_seen = std::min(size, sizeof(kCheckpointMagic));
  if (std::memcmp(bytes.data(), kCheckpointMagic, magic_seen) != 0) {
    fail(source, "bad magic bytes at byte offset 0: found " + hex_bytes(bytes.substr(0, magic_seen)) +
                     ", expected \"MOTNCKPT\" (not a motion checkpoint)");
  }
  if (size >= 12) {
    const uint32_t version = load_u32(bytes.data() + 8);
    if (version != kCheckpointFormatVersion) {
      fail(source, "unsupported format version " + std::to_string(version) + " at byte offset 8 (this build reads " +
                       "version " + std::to_string(kCheckpointFormatVersion) + ")");
    }
  }
  if (size >= 16) {
    const uint32_t flags = load_u32(bytes.data() + 12);
    if (flags != 0) fail(source, "unsupported flags " + hex32(flags) + " at byte offset 12 (expected 0)");
  }
  if (size < kCheckpointHeaderBytes) {
    fail(source, "truncated: file is " + std::to_string(size) + " bytes, shorter than the " +
                     std::to_string(kCheckpointHeaderBytes) + "-byte header");
  }
  const uint64_t declared = load_u64(bytes.data() + 16);
  if (declared > size) {
    fail(source, "truncated: file is " + std::to_string(size) + " bytes but its header declares " +
                     std::to_string(declared) + " (byte offset 16)");
  }
  if (declared < size) {
    fail(source, "file is " + std::to_string(size) + " bytes but its header declares " + std::to_string(declared) +
                     " at byte offset 16 (trailing data, or a corrupted length field)");
  }
  if (size < kMinimumFileBytes) {
    fail(source, "declared length " + std::to_string(size) + " at byte offset 16 is below the minimum of " +
                     std::to_string(kMinimumFileBytes) + " bytes");
  }
  const std::size_t checksum_offset = size - kChecksumBytes;
  const uint32_t stored = load_u32(bytes.data() + checksum_offset);
  const uint32_t computed = crc32_ieee(bytes.substr(0, checksum_offset));
  if (stored != computed) {
    fail(source, "checksum mismatch (file is corrupted): stored CRC-32 " + hex32(stored) + " at byte offset " +
                     std::to_string(checksum_offset) + ", computed " + hex32(computed) + " over bytes [0, " +
                     std::to_string(checksum_offset) + ")");
  }
}

std::string read_name(ByteReader& reader, const std::string& what) {
  const std::size_t at = reader.offset();
  const uint32_t length = reader.u32(what + " length");
  if (length == 0 || length > kCheckpointMaxNameBytes) {
    reader.fail_at(
        at, what + " length " + std::to_string(length) + " is outside 1.." + std::to_string(kCheckpointMaxNameBytes));
  }
  return std::string(reader.take(length, what));
}

TensorF read_tensor_values(ByteReader& reader, const std::string& label, const Shape& shape, std::size_t shape_at) {
  // Element count, bounded by the bytes left (so a lying header cannot trigger a large allocation).
  const uint64_t max_elements = reader.remaining() / 4;
  uint64_t numel = 1;
  const bool has_zero = std::find(shape.begin(), shape.end(), 0) != shape.end();
  if (has_zero) {
    numel = 0;
  } else {
    for (int64_t d : shape) {
      const uint64_t dim = static_cast<uint64_t>(d);
      if (numel > max_elements / dim) {
        reader.fail_at(shape_at, label + " shape " + shape_to_string(shape) + " needs more values than the " +
                                     std::to_string(reader.remaining()) + " bytes left in the file can hold");
      }
      numel *= dim;
    }
  }
  const std::string_view raw = reader.take(static_cast<std::size_t>(numel) * 4, label + " values");
  TensorF tensor = TensorF::empty(shape);
  if (numel > 0) {
    if constexpr (kHostIsLittleEndian) {
      std::memcpy(tensor.data(), raw.data(), raw.size());
    } else {
      float* out = tensor.data();
      for (uint64_t i = 0; i < numel; ++i) out[i] = std::bit_cast<float>(load_u32(raw.data() + 4 * i));
    }
  }
  return tensor;
}

}  // namespace

// ---------------------------------------------------------------------------
// Public API.

uint32_t crc32_ieee(std::string_view bytes, uint32_t crc) {
  crc = ~crc;
  for (unsigned char c : bytes) crc = kCrcTable[(crc ^ c) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

const TensorF* Checkpoint::find(const std::string& name) const {
  for (const auto& [tensor_name, tensor] : tensors) {
    if (tensor_name == name) return &tensor;
  }
  return nullptr;
}

std::string serialize_checkpoint(const Checkpoint& checkpoint) { return serialize_with_context(checkpoint, ""); }

Checkpoint parse_checkpoint(std::string_view bytes, const std::string& source_name) {
  check_envelope(bytes, source_name);
  ByteReader reader(bytes, kCheckpointHeaderBytes, bytes.size() - kChecksumBytes, source_name);

  const std::size_t metadata_count_at = reader.offset();
  const uint32_t metadata_count = reader.u32("metadata count");
  const std::size_t tensor_count_at = reader.offset();
  const uint32_t tensor_count = reader.u32("tensor count");
  if (metadata_count > kCheckpointMaxMetadataEntries || metadata_count > reader.remaining() / kMinMetadataEntryBytes) {
    reader.fail_at(metadata_count_at, "metadata count " + std::to_string(metadata_count) + " is impossible (maximum " +
                                          std::to_string(kCheckpointMaxMetadataEntries) + ", and the " +
                                          std::to_string(reader.remaining()) + " bytes left hold at most " +
                                          std::to_string(reader.remaining() / kMinMetadataEntryBytes) + ")");
  }
  if (tensor_count > kCheckpointMaxTensors || tensor_count > reader.remaining() / kMinTensorEntryBytes) {
    reader.fail_at(tensor_count_at, "tensor count " + std::to_string(tensor_count) + " is impossible (maximum " +
                                        std::to_string(kCheckpointMaxTensors) + ", and the " +
                                        std::to_string(reader.remaining()) + " bytes left hold at most " +
                                        std::to_string(reader.remaining() / kMinTensorEntryBytes) + ")");
  }

  Checkpoint result;  // filled completely before it is returned; any failure throws it away
  for (uint32_t i = 0; i < metadata_count; ++i) {
    const std::string label = "metadata entry #" + std::to_string(i);
    const std::size_t entry_at = reader.offset();
    std::string key = read_name(reader, label + " key");
    const std::size_t value_length_at = reader.offset();
    const uint64_t value_length = reader.u64(label + " value length");
    if (value_length > kCheckpointMaxMetadataValueBytes || value_length > reader.remaining()) {
      reader.fail_at(value_length_at, label + " (key " + quote_name(key) + ") value length " +
                                          std::to_string(value_length) + " exceeds the " +
                                          std::to_string(reader.remaining()) + " bytes left (maximum " +
                                          std::to_string(kCheckpointMaxMetadataValueBytes) + ")");
    }
    std::string value(reader.take(static_cast<std::size_t>(value_length), label + " value"));
    if (result.metadata.contains(key)) reader.fail_at(entry_at, "duplicate " + label + " key " + quote_name(key));
    result.metadata.emplace(std::move(key), std::move(value));
  }

  result.tensors.reserve(tensor_count);
  std::set<std::string, std::less<>> names;
  for (uint32_t i = 0; i < tensor_count; ++i) {
    const std::size_t entry_at = reader.offset();
    std::string name = read_name(reader, "tensor #" + std::to_string(i) + " name");
    const std::string label = "tensor #" + std::to_string(i) + " " + quote_name(name);
    if (!names.insert(name).second) reader.fail_at(entry_at, "duplicate " + label);
    const std::size_t rank_at = reader.offset();
    const uint32_t rank = reader.u32(label + " rank");
    if (rank > kCheckpointMaxRank) {
      reader.fail_at(rank_at, label + " rank " + std::to_string(rank) + " exceeds the maximum of " +
                                  std::to_string(kCheckpointMaxRank));
    }
    const std::size_t shape_at = reader.offset();
    Shape shape(rank);
    for (uint32_t d = 0; d < rank; ++d) {
      const std::size_t dim_at = reader.offset();
      const uint64_t raw = reader.u64(label + " dimension " + std::to_string(d));
      if (raw > static_cast<uint64_t>(kCheckpointMaxDimension)) {
        reader.fail_at(dim_at, label + " dimension " + std::to_string(d) + " is " +
                                   std::to_string(static_cast<int64_t>(raw)) + ", outside 0.." +
                                   std::to_string(kCheckpointMaxDimension));
      }
      shape[d] = static_cast<int64_t>(raw);
    }
    TensorF tensor = read_tensor_values(reader, label, shape, shape_at);
    result.tensors.emplace_back(std::move(name), std::move(tensor));
  }
  if (reader.remaining() != 0) {
    reader.fail_at(reader.offset(), std::to_string(reader.remaining()) + " unexpected bytes after the last tensor");
  }
  return result;
}

void save_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  const std::string bytes = serialize_with_context(checkpoint, " for " + quote_name(path));
  try {
    write_file_atomically(path, bytes);
  } catch (const AtomicWriteError& error) {
    fail_save(path, error.what());
  }
}

Checkpoint load_checkpoint(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_file_bytes(path);
  } catch (const std::runtime_error& error) {
    fail(path, error.what());
  }
  return parse_checkpoint(bytes, path);
}

void assign_named_tensors(const Checkpoint& checkpoint,
                          const std::vector<std::pair<std::string, TensorF>>& destinations,
                          UnexpectedTensors unexpected) {
  std::vector<std::string> problems;
  std::unordered_map<std::string_view, const TensorF*> sources;
  for (const auto& [name, tensor] : checkpoint.tensors) {
    if (!sources.emplace(name, &tensor).second)
      problems.push_back("checkpoint holds tensor " + quote_name(name) + " twice");
  }

  std::set<std::string_view> wanted;
  std::vector<std::pair<TensorF, const TensorF*>> copies;  // destination handle (shares storage), source
  copies.reserve(destinations.size());
  for (const auto& [name, destination] : destinations) {
    if (!wanted.insert(name).second) {
      problems.push_back("destination " + quote_name(name) + " is listed twice");
      continue;
    }
    if (!destination.defined()) {
      problems.push_back("destination " + quote_name(name) + " is an undefined tensor");
      continue;
    }
    const auto found = sources.find(name);
    if (found == sources.end()) {
      problems.push_back("tensor " + quote_name(name) + " (expected shape " + shape_to_string(destination.shape()) +
                         ") is missing from the checkpoint");
      continue;
    }
    const TensorF& source = *found->second;
    if (!source.defined()) {
      problems.push_back("checkpoint tensor " + quote_name(name) + " is undefined");
      continue;
    }
    if (source.shape() != destination.shape()) {
      problems.push_back("tensor " + quote_name(name) + ": expected shape " + shape_to_string(destination.shape()) +
                         ", found " + shape_to_string(source.shape()) + " in the checkpoint");
      continue;
    }
    copies.emplace_back(destination, &source);
  }
  if (unexpected == UnexpectedTensors::kReject) {
    for (const auto& [name, tensor] : checkpoint.tensors) {
      if (!wanted.contains(name)) {
        problems.push_back("checkpoint tensor " + quote_name(name) + " (shape " +
                           (tensor.defined() ? shape_to_string(tensor.shape()) : std::string("undefined")) +
                           ") matches no destination");
      }
    }
  }

  if (!problems.empty()) {
    std::string message = "cannot assign checkpoint tensors, nothing was copied (" + std::to_string(problems.size()) +
                          (problems.size() == 1 ? " problem): " : " problems): ");
    for (std::size_t i = 0; i < problems.size() && i < kMaxListedProblems; ++i) {
      message += (i ? "; " : "") + problems[i];
    }
    if (problems.size() > kMaxListedProblems) {
      message += "; and " + std::to_string(problems.size() - kMaxListedProblems) + " more";
    }
    throw CheckpointError(message);
  }

  for (auto& [destination, source] : copies) {
    const int64_t count = destination.numel();
    if (count > 0) std::memmove(destination.data(), source->data(), static_cast<std::size_t>(count) * sizeof(float));
  }
}

}  // namespace motion
