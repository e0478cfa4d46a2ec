// Dataset folders: manifest.csv parsing and validation, trial loading, and the
// atomic manifest writer (contract in dataset.h).
//
// The manifest is the study's trial table (report chapter 4.1,
// ../shared/spec/markers.md "Labels of a trial") as a CSV file:
//   - line 1 must be the header, these names in this order:
//     trial_id,participant,size,weight,balance,orientation,strategy,file
//     (a UTF-8 byte-order mark, blanks around names and CR-LF line ends are
//     tolerated);
//   - every further non-blank line is one trial with exactly 8 fields; fields
//     may be double-quoted ("" is a quote inside a quoted field), blanks around
//     a field are trimmed;
//   - trial_id, participant and file must be non-empty; trial ids unique;
//     size, weight, balance, orientation and strategy must be in the study's
//     vocabulary (label_vocabulary.h); file is a relative path ending in .csv
//     or .c3d (case-insensitive) naming an existing regular file.
// Every violation throws MocapFormatError(<root>/manifest.csv, line, -1, what),
// with the 1-based line number. Blank lines are skipped (they still count for
// line numbers).
#include "core/mocap/dataset/dataset.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string_view>

#include "core/io/atomic_file.h"
#include "core/mocap/format_error.h"
#include "core/mocap/formats/c3d.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/label_vocabulary.h"
#include "core/mocap/preprocessing/irregular_sampling.h"

namespace motion {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kHeader = "trial_id,participant,size,weight,balance,orientation,strategy,file";
constexpr std::size_t kColumns = 8;

std::string manifest_path(const std::string& root) { return (fs::path(root) / "manifest.csv").string(); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string join(const std::vector<std::string>& values) {
  std::string s;
  for (const auto& v : values) s += (s.empty() ? "" : ", ") + v;
  return s;
}

// Splits one CSV line into fields (RFC 4180 quoting, no embedded newlines).
std::vector<std::string> split_fields(std::string_view line, const std::string& source, int64_t line_no) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  for (;;) {
    // Skip blanks before a field so that ` "x"` is recognised as quoted.
    std::size_t j = i;
    while (j < line.size() && (line[j] == ' ' || line[j] == '\t')) ++j;
    std::string field;
    if (j < line.size() && line[j] == '"') {
      ++j;
      bool closed = false;
      while (j < line.size()) {
        if (line[j] == '"') {
          if (j + 1 < line.size() && line[j + 1] == '"') {
            field += '"';
            j += 2;
            continue;
          }
          closed = true;
          ++j;
          break;
        }
        field += line[j++];
      }
      if (!closed) throw MocapFormatError(source, line_no, -1, "unterminated quoted field");
      while (j < line.size() && (line[j] == ' ' || line[j] == '\t')) ++j;
      if (j < line.size() && line[j] != ',')
        throw MocapFormatError(source, line_no, -1, "unexpected text after a quoted field");
      fields.push_back(field);
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      fields.emplace_back(trim(line.substr(i, end - i)));
      j = end;
    }
    if (j >= line.size()) break;
    i = j + 1;  // past the comma
    if (i == line.size()) {
      fields.emplace_back();  // trailing comma: one more (empty) field
      break;
    }
  }
  return fields;
}

bool has_trial_extension(const std::string& file) {
  const std::string ext = lower(fs::path(file).extension().string());
  return ext == ".csv" || ext == ".c3d";
}

// The label checks shared by the reader and the writer; returns "" when valid.
std::string label_problem(const TrialLabels& l) {
  if (l.participant.empty()) return "participant is empty";
  if (!is_one_of(l.size, size_labels())) return "unknown size '" + l.size + "' (" + join(size_labels()) + ")";
  if (!is_one_of(l.weight, weight_labels())) return "unknown weight '" + l.weight + "' (" + join(weight_labels()) + ")";
  if (!is_one_of(l.balance, balance_labels()))
    return "unknown balance '" + l.balance + "' (" + join(balance_labels()) + ")";
  if (!is_one_of(l.orientation, orientation_labels()))
    return "unknown orientation '" + l.orientation + "' (" + join(orientation_labels()) + ")";
  if (!is_one_of(l.strategy, strategy_labels()))
    return "unknown strategy '" + l.strategy + "' (" + join(strategy_labels()) + ")";
  return "";
}

std::string entry_problem(const DatasetEntry& e) {
  if (e.trial_id.empty()) return "trial_id is empty";
  if (std::string p = label_problem(e.labels); !p.empty()) return p;
  if (e.file.empty()) return "file is empty";
  if (fs::path(e.file).is_absolute()) return "file '" + e.file + "' must be relative to the dataset folder";
  if (!has_trial_extension(e.file)) return "file '" + e.file + "' is neither .csv (Vicon) nor .c3d";
  return "";
}

std::string quote_if_needed(const std::string& s) {
  const bool needs =
      s.find_first_of(",\"\r\n") != std::string::npos || (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!needs) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// Whether `path`, resolved (symlinks, `..`), lies under the resolved folder `root`.
bool resolves_under(const fs::path& path, const fs::path& root) {
  std::error_code ec;
  const fs::path target = fs::weakly_canonical(path, ec);
  if (ec) return false;
  const fs::path base = fs::weakly_canonical(root, ec);
  if (ec) return false;
  auto b = base.begin();
  auto t = target.begin();
  for (; b != base.end() && t != target.end(); ++b, ++t)
    if (*b != *t) break;
  return b == base.end();
}

}  // namespace

Dataset Dataset::open(const std::string& root, const std::string& confine_to) {
  const std::string source = manifest_path(root);
  std::string text;
  try {
    text = read_file_bytes(source);
  } catch (const std::exception& e) {
    throw MocapFormatError(source, -1, -1, std::string("cannot read the manifest: ") + e.what());
  }
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);

  Dataset ds;
  ds.root_ = root;
  ds.confine_to_ = confine_to;
  std::map<std::string, int64_t> id_lines;
  int64_t line_no = 0;
  bool header_seen = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;

    if (!header_seen) {
      std::string got;
      for (const std::string& name : split_fields(line, source, line_no)) got += (got.empty() ? "" : ",") + name;
      if (got != kHeader)
        throw MocapFormatError(source, line_no, -1,
                               "expected the header '" + std::string(kHeader) + "', got '" + std::string(line) + "'");
      header_seen = true;
      continue;
    }
    if (line.empty()) continue;

    const std::vector<std::string> f = split_fields(line, source, line_no);
    if (f.size() != kColumns)
      throw MocapFormatError(source, line_no, -1,
                             "expected " + std::to_string(kColumns) + " columns, got " + std::to_string(f.size()));
    DatasetEntry e;
    e.trial_id = f[0];
    e.labels = TrialLabels{f[1], f[2], f[3], f[4], f[5], f[6]};
    e.file = f[7];
    if (std::string p = entry_problem(e); !p.empty()) throw MocapFormatError(source, line_no, -1, p);
    if (auto it = id_lines.find(e.trial_id); it != id_lines.end())
      throw MocapFormatError(
          source, line_no, -1,
          "duplicate trial_id '" + e.trial_id + "' (first on line " + std::to_string(it->second) + ")");
    std::error_code ec;
    const fs::path file_path = fs::path(root) / e.file;
    if (!confine_to.empty() && !resolves_under(file_path, confine_to))
      throw MocapFormatError(source, line_no, -1,
                             "file '" + e.file + "' of trial '" + e.trial_id + "' resolves outside the data root");
    if (!fs::is_regular_file(file_path, ec))
      throw MocapFormatError(source, line_no, -1, "file '" + e.file + "' of trial '" + e.trial_id + "' does not exist");
    id_lines.emplace(e.trial_id, line_no);
    ds.entries_.push_back(std::move(e));
  }
  if (!header_seen) throw MocapFormatError(source, 1, -1, "empty manifest: the header line is missing");
  return ds;
}

Trial Dataset::load(std::size_t i) const {
  if (i >= entries_.size())
    throw std::out_of_range("Dataset::load: index " + std::to_string(i) + " of " + std::to_string(entries_.size()));
  const DatasetEntry& e = entries_[i];
  const std::string path = (fs::path(root_) / e.file).string();
  if (!confine_to_.empty() && !resolves_under(path, confine_to_))
    throw MocapFormatError(path, -1, -1, "trial '" + e.trial_id + "' resolves outside the data root");
  const std::string ext = lower(fs::path(e.file).extension().string());
  Trial t;
  if (ext == ".csv") {
    t = read_vicon_csv_file(path);
  } else if (ext == ".c3d") {
    t = read_c3d_file(path);
  } else {
    throw MocapFormatError(path, -1, -1, "unknown trial file type '" + ext + "'");
  }
  // A timed file (a tracker's frame times) is read at its nominal rate, as the models expect.
  if (!t.timestamps_s.empty()) {
    try {
      t = resample_to_nominal_rate(t, t.timestamps_s);
    } catch (const std::invalid_argument& error) {
      throw MocapFormatError(path, -1, -1, error.what());
    }
  }
  t.id = e.trial_id;
  t.labels = e.labels;
  return t;
}

std::vector<Trial> Dataset::load_all(const std::function<void(std::size_t, std::size_t)>& progress) const {
  std::vector<Trial> trials;
  trials.reserve(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    trials.push_back(load(i));
    if (progress) progress(i + 1, entries_.size());
  }
  return trials;
}

void write_manifest(const std::string& root, const std::vector<DatasetEntry>& entries) {
  std::map<std::string, std::size_t> seen;
  std::string out(kHeader);
  out += '\n';
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const DatasetEntry& e = entries[i];
    if (std::string p = entry_problem(e); !p.empty())
      throw std::invalid_argument("write_manifest: entry " + std::to_string(i) + " ('" + e.trial_id + "'): " + p);
    if (!seen.emplace(e.trial_id, i).second)
      throw std::invalid_argument("write_manifest: duplicate trial_id '" + e.trial_id + "'");
    const TrialLabels& l = e.labels;
    for (const std::string* field :
         {&e.trial_id, &l.participant, &l.size, &l.weight, &l.balance, &l.orientation, &l.strategy, &e.file}) {
      if (field != &e.trial_id) out += ',';
      if (field->find_first_of("\r\n") != std::string::npos)
        throw std::invalid_argument("write_manifest: a field of '" + e.trial_id + "' contains a line break");
      out += quote_if_needed(*field);
    }
    out += '\n';
  }
  write_file_atomically(manifest_path(root), out);
}

}  // namespace motion
