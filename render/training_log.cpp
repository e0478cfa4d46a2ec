#include "render/training_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace motion::render {
namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool parse_number(std::string_view cell, double& out) {
  if (cell.empty()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const std::string s(cell);
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  if (errno == ERANGE && std::isinf(out)) return false;  // overflow; underflow to 0 or a subnormal is fine
  return true;
}

}  // namespace

bool TrainingLog::has_column(std::string_view name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

const std::vector<double>& TrainingLog::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return values[i];
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ", ") + c;
  throw std::invalid_argument(source + ": no column '" + std::string(name) + "' (columns: " + have + ")");
}

std::optional<std::string> TrainingLog::comment_value(std::string_view key) const {
  const std::string prefix = std::string(key) + ":";
  for (auto it = comments.rbegin(); it != comments.rend(); ++it)
    if (it->compare(0, prefix.size(), prefix) == 0)
      return std::string(trim(std::string_view(*it).substr(prefix.size())));
  return std::nullopt;
}

std::string TrainingLog::kind() const {
  const std::string prefix = "motion-lab train ";
  for (const auto& c : comments)
    if (c.compare(0, prefix.size(), prefix) == 0) return std::string(trim(std::string_view(c).substr(prefix.size())));
  return "";
}

TrainingLog parse_training_log(std::string_view text, const std::string& source) {
  TrainingLog log;
  log.source = source;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  int64_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    line = trim(line);
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(source + ":" + std::to_string(line_no) + ": " + what);
    };
    if (line.empty()) continue;
    if (line.front() == '#') {
      line.remove_prefix(1);
      log.comments.emplace_back(trim(line));
      continue;
    }
    const std::vector<std::string_view> cells = split_cells(line);
    if (log.columns.empty()) {
      std::set<std::string_view> seen;
      for (const auto c : cells) {
        if (c.empty()) fail("empty column name in the header");
        if (!seen.insert(c).second) fail("column '" + std::string(c) + "' is named twice");
        log.columns.emplace_back(c);
      }
      log.values.resize(log.columns.size());
      continue;
    }
    if (cells.size() != log.columns.size())
      fail("expected " + std::to_string(log.columns.size()) + " cells (as the header), found " +
           std::to_string(cells.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double v = 0;
      if (!parse_number(cells[i], v))
        fail("column '" + log.columns[i] + "': '" + std::string(cells[i]) + "' is not a number");
      log.values[i].push_back(v);
    }
  }
  if (log.columns.empty()) throw std::runtime_error(source + ": no header line (column names)");
  if (log.rows() == 0) throw std::runtime_error(source + ": no data row after the header");
  return log;
}

TrainingLog read_training_log_file(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_file_bytes(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read the training log '" + path + "': " + e.what());
  }
  return parse_training_log(bytes, path);
}

}  // namespace motion::render
