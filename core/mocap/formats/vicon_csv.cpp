#include "core/mocap/formats/vicon_csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/mocap/mocap_file.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/mocap/reader_limits.h"
#include "core/mocap/trial_check.h"

namespace motion {
namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
constexpr std::string_view kBlockTitle = "Trajectories";
constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;
constexpr int kFirstDataLine = 6;
constexpr std::string_view kTimeAxis = "Time (s)";
constexpr std::size_t kTimeColumn = 2;  // 0-based: column 3, in a timed file

// Reads LF- or CRLF-terminated lines, counting them and the bytes read, with
// the limits of reader_limits.h enforced while reading (a line is never held
// beyond kMaxLineBytes).
class LineReader {
 public:
  LineReader(std::istream& in, const std::string& source) : buffer_(in.rdbuf()), source_(source) {
    if (!in.good() || buffer_ == nullptr) throw MocapFormatError(source_, -1, -1, "the input stream is not readable");
  }

  // The next line without its terminator; false at the end of the input.
  bool next(std::string& line) {
    line.clear();
    int c = buffer_->sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    ++number_;
    while (c != std::char_traits<char>::eof() && c != '\n') {
      if (++bytes_ > kMaxMocapFileBytes) {
        throw MocapFormatError(source_, number_, -1,
                               "the input is longer than " + std::to_string(kMaxMocapFileBytes) + " bytes");
      }
      line.push_back(static_cast<char>(c));
      if (line.size() > kMaxLineBytes) {
        throw MocapFormatError(source_, number_, -1,
                               "the line is longer than " + std::to_string(kMaxLineBytes) + " bytes");
      }
      c = buffer_->sbumpc();
    }
    ++bytes_;  // the '\n'
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }

  int64_t line_number() const { return number_; }

 private:
  std::streambuf* buffer_;
  const std::string& source_;
  int64_t number_ = 0;
  int64_t bytes_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Comma-separated cells, trimmed.
void split_cells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

// For messages: a cell's text, shortened.
std::string shown(std::string_view cell) {
  constexpr std::size_t kMaxShown = 40;
  if (cell.size() <= kMaxShown) return "'" + std::string(cell) + "'";
  return "'" + std::string(cell.substr(0, kMaxShown)) + "...'";
}

std::string column_name(std::size_t index) { return "column " + std::to_string(index + 1); }

bool parse_double(std::string_view cell, double& value) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty() || cell.front() == '+') return false;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return error == std::errc() && end == cell.data() + cell.size() && std::isfinite(value);
}

bool parse_count(std::string_view cell, int64_t& value) {
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return error == std::errc() && end == cell.data() + cell.size() && value >= 0;
}

// Metres per unit of a unit-row cell, or 0.
double metres_per_unit(std::string_view unit) {
  if (unit == "mm") return 1e-3;
  if (unit == "cm") return 1e-2;
  if (unit == "m") return 1.0;
  return 0.0;
}

class ViconCsvParser {
 public:
  ViconCsvParser(std::istream& in, const std::string& source) : source_(source), lines_(in, source) {}

  ViconCsvRead parse() {
    read_title();
    read_rate();
    read_marker_names();
    read_axes();
    read_units();
    read_rows();
    return {std::move(trial_), units_, first_frame_};
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw MocapFormatError(source_, lines_.line_number(), -1, what);
  }

  // Reads header line `number` into cells_; fails at the end of the input.
  void next_header_line(int number, const char* what) {
    if (!lines_.next(line_)) {
      throw MocapFormatError(source_, number, -1,
                             std::string("the file ends before line ") + std::to_string(number) + " (" + what + ")");
    }
    split_cells(line_, cells_);
  }

  // Cells from `first` on must be empty (trailing commas are tolerated).
  void expect_empty_from(std::size_t first, const char* line_kind) const {
    for (std::size_t i = first; i < cells_.size(); ++i) {
      if (!cells_[i].empty())
        fail(std::string("unexpected ") + shown(cells_[i]) + " in " + column_name(i) + " of the " + line_kind);
    }
  }

  void read_title() {
    next_header_line(1, "the block title 'Trajectories'");
    std::string_view line = line_;
    if (line.substr(0, 2) == "\xFF\xFE" || line.substr(0, 2) == "\xFE\xFF") {
      fail("the file is UTF-16; save it as UTF-8 (or ASCII)");
    }
    if (line.substr(0, kByteOrderMark.size()) == kByteOrderMark) line.remove_prefix(kByteOrderMark.size());
    split_cells(line, cells_);
    if (cells_[0] != kBlockTitle) {
      fail("expected the block title 'Trajectories', found " + shown(cells_[0]) +
           " (only a Vicon Nexus Trajectories export is read)");
    }
    expect_empty_from(1, "title line");
  }

  void read_rate() {
    next_header_line(2, "the frame rate");
    double rate = 0;
    if (!parse_double(cells_[0], rate)) fail("expected the frame rate in Hz, found " + shown(cells_[0]));
    if (rate <= 0) fail("the frame rate must be > 0 Hz, found " + shown(cells_[0]));
    expect_empty_from(1, "frame-rate line");
    trial_.frame_rate_hz = rate;
  }

  void read_marker_names() {
    next_header_line(3, "the marker names");
    std::size_t last = cells_.size();
    while (last > 0 && cells_[last - 1].empty()) --last;  // one past the last non-empty cell
    if (last <= 2) fail("no marker names (expected one every third column from column 3)");
    if (!cells_[0].empty() || !cells_[1].empty()) {
      fail("columns 1 and 2 of the marker-name line must be empty, found " +
           shown(cells_[0].empty() ? cells_[1] : cells_[0]));
    }
    // A timed file's names start after its time column (confirmed by the axis line).
    leading_ = last > 3 && cells_[2].empty() ? 3 : 2;
    const std::string columns_named = leading_ == 3 ? " (marker names are in columns 4, 7, 10, ... after a time column)"
                                                    : " (marker names are in columns 3, 6, 9, ...)";
    const std::size_t last_name = last - 1;
    if ((last_name - leading_) % 3 != 0)
      fail("unexpected " + shown(cells_[last_name]) + " in " + column_name(last_name) + columns_named);
    const std::size_t count = (last_name - leading_) / 3 + 1;
    if (static_cast<int64_t>(count) > kMaxMocapMarkers) {
      fail(std::to_string(count) + " markers, more than the " + std::to_string(kMaxMocapMarkers) + " a trial may have");
    }
    std::map<std::string, std::size_t> column_of;
    for (std::size_t m = 0; m < count; ++m) {
      const std::size_t column = leading_ + 3 * m;
      for (std::size_t k = column + 1; k < column + 3 && k < cells_.size(); ++k)
        if (!cells_[k].empty()) fail("unexpected " + shown(cells_[k]) + " in " + column_name(k) + columns_named);
      const std::string_view full = cells_[column];
      if (full.empty()) fail("the marker name in " + column_name(column) + " is missing");
      const std::string name(strip_subject_prefix(full));
      if (name.empty())
        fail("the marker name " + shown(full) + " in " + column_name(column) + " is empty after its subject prefix");
      const auto [it, inserted] = column_of.emplace(name, column);
      if (!inserted) {
        fail("marker '" + name + "' appears twice, in " + column_name(it->second) + " and " + column_name(column));
      }
      trial_.marker_names.push_back(name);
    }
    columns_ = leading_ + 3 * count;
  }

  // The line must have at least columns_ cells, any beyond them empty.
  void expect_columns(const char* line_kind) const {
    if (cells_.size() < columns_) {
      fail("the " + std::string(line_kind) + " has " + std::to_string(cells_.size()) + " columns, expected " +
           std::to_string(columns_) + " for " + std::to_string(trial_.markers()) + " markers");
    }
    for (std::size_t i = columns_; i < cells_.size(); ++i) {
      if (!cells_[i].empty()) {
        fail("the " + std::string(line_kind) + " has more than the " + std::to_string(columns_) + " columns of " +
             std::to_string(trial_.markers()) + " markers: " + shown(cells_[i]) + " in " + column_name(i));
      }
    }
  }

  void read_axes() {
    next_header_line(4, "the axis line 'Frame,Sub Frame,X,Y,Z,...'");
    if (cells_[0] != "Frame" || cells_.size() < 2 || cells_[1] != "Sub Frame") {
      fail("expected the axis line 'Frame,Sub Frame,X,Y,Z,...', found " + shown(line_));
    }
    expect_columns("axis line");
    if (leading_ == 3 && cells_[kTimeColumn] != kTimeAxis) {
      fail("expected '" + std::string(kTimeAxis) + "' in column 3 of the axis line (the marker names start in " +
           "column 4), found " + shown(cells_[kTimeColumn]));
    }
    static constexpr std::string_view kAxes[3] = {"X", "Y", "Z"};
    for (std::size_t i = leading_; i < columns_; ++i) {
      if (cells_[i] != kAxes[(i - leading_) % 3]) {
        fail("expected '" + std::string(kAxes[(i - leading_) % 3]) + "' in " + column_name(i) +
             " of the axis line, found " + shown(cells_[i]));
      }
    }
  }

  void read_units() {
    next_header_line(5, "the unit line ',,mm,mm,mm,...'");
    if (!cells_[0].empty() || (cells_.size() > 1 && !cells_[1].empty())) {
      fail("columns 1 and 2 of the unit line must be empty, found " + shown(line_));
    }
    expect_columns("unit line");
    if (leading_ == 3 && cells_[kTimeColumn] != "s")
      fail("the time column's unit must be 's', found " + shown(cells_[kTimeColumn]) + " in column 3");
    metres_per_unit_.resize(columns_ - leading_);
    for (std::size_t i = leading_; i < columns_; ++i) {
      const double factor = metres_per_unit(cells_[i]);
      if (factor == 0) fail("unknown unit " + shown(cells_[i]) + " in " + column_name(i) + " (expected mm, cm or m)");
      metres_per_unit_[i - leading_] = factor;
    }
    units_ = std::string(cells_[leading_]);
  }

  void read_rows() {
    const std::size_t values_per_row = columns_ - leading_;
    int64_t previous_frame = -1;
    int64_t previous_sub_frame = 0;
    while (lines_.next(line_) && !is_blank(line_)) {
      if (trial_.frames >= kMaxMocapFrames) {
        fail("more than " + std::to_string(kMaxMocapFrames) + " frames, the most a trial may have");
      }
      if ((trial_.frames + 1) * static_cast<int64_t>(values_per_row) > kMaxMocapCoordinates) {
        fail("more than " + std::to_string(kMaxMocapCoordinates) + " coordinates (frames x markers x 3)");
      }
      split_cells(line_, cells_);
      if (cells_.size() < columns_) {
        fail("the row has " + std::to_string(cells_.size()) + " columns, expected " + std::to_string(columns_) +
             (leading_ == 3 ? " (frame, sub frame, time" : " (frame, sub frame") + " and x,y,z for " +
             std::to_string(trial_.markers()) + " markers; a gap is an empty cell): truncated?");
      }
      expect_columns("row");
      int64_t frame = 0;
      int64_t sub_frame = 0;
      if (!parse_count(cells_[0], frame)) fail("expected a frame number in column 1, found " + shown(cells_[0]));
      if (!parse_count(cells_[1], sub_frame))
        fail("expected a sub frame number in column 2, found " + shown(cells_[1]));
      if (frame < previous_frame || (frame == previous_frame && sub_frame <= previous_sub_frame)) {
        fail("frame " + std::to_string(frame) + " sub frame " + std::to_string(sub_frame) + " does not follow frame " +
             std::to_string(previous_frame) + " sub frame " + std::to_string(previous_sub_frame));
      }
      if (trial_.frames == 0) first_frame_ = frame;
      previous_frame = frame;
      previous_sub_frame = sub_frame;
      if (leading_ == 3) read_time();
      for (std::size_t i = leading_; i < columns_; ++i) {
        double value = std::numeric_limits<double>::quiet_NaN();
        if (!cells_[i].empty()) {
          if (!parse_double(cells_[i], value))
            fail("expected a number or an empty cell in " + column_name(i) + ", found " + shown(cells_[i]));
          value *= metres_per_unit_[i - leading_];
        }
        trial_.positions.push_back(value);
      }
      ++trial_.frames;
    }
    if (trial_.frames == 0) {
      throw MocapFormatError(source_, kFirstDataLine, -1, "no data rows after the unit line");
    }
  }

  // The row's time (column 3 of a timed file): a finite number of seconds, above the previous row's.
  void read_time() {
    const std::string_view cell = cells_[kTimeColumn];
    double time = 0;
    if (cell.empty()) fail("the time in column 3 is missing (a file with a time column gives every row's time)");
    if (!parse_double(cell, time)) fail("expected a time in seconds in column 3, found " + shown(cell));
    if (!trial_.timestamps_s.empty() && time <= trial_.timestamps_s.back()) {
      std::ostringstream message;
      message.precision(17);
      message << "the time " << time << " s in column 3 does not follow the previous row's "
              << trial_.timestamps_s.back() << " s (times must increase from row to row)";
      fail(message.str());
    }
    trial_.timestamps_s.push_back(time);
  }

  const std::string& source_;
  LineReader lines_;
  std::string line_;
  std::vector<std::string_view> cells_;
  std::size_t leading_ = 2;              // frame, sub frame (and the time in a timed file)
  std::size_t columns_ = 0;              // leading_ + 3 x markers
  std::vector<double> metres_per_unit_;  // per coordinate column
  std::string units_;                    // of the first coordinate column
  int64_t first_frame_ = 0;
  Trial trial_;
};

constexpr int kTimeDecimals = 6;  // microseconds

bool any_present(const Trial& t, int64_t frame) {
  for (int64_t m = 0; m < t.markers(); ++m)
    if (t.present(frame, m)) return true;
  return false;
}

// A trial's frame times, if it has them: one per frame, finite, increasing by more than the written precision.
void check_frame_times(const Trial& t) {
  const std::vector<double>& times = t.timestamps_s;
  if (times.empty()) return;
  if (static_cast<int64_t>(times.size()) != t.frames)
    throw std::invalid_argument("Vicon CSV writer: " + std::to_string(times.size()) + " timestamps_s for " +
                                std::to_string(t.frames) + " frames");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || (i > 0 && !(times[i] - times[i - 1] >= 2e-6)))
      throw std::invalid_argument("Vicon CSV writer: timestamps_s[" + std::to_string(i) +
                                  "] is not finite or not 2 us after the previous one");
  }
}

void append_number(std::string& out, double value, int decimals) {
  char buffer[512];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  if (error != std::errc()) throw std::invalid_argument("Vicon CSV writer: cannot format " + std::to_string(value));
  out.append(buffer, end);
}

}  // namespace

ViconCsvRead read_vicon_csv_with_details(std::istream& in, const std::string& source) {
  return ViconCsvParser(in, source).parse();
}

ViconCsvRead read_vicon_csv_file_with_details(const std::string& path) {
  std::ifstream in = open_mocap_file(path);
  ViconCsvRead read = read_vicon_csv_with_details(in, path);
  read.trial.id = trial_id_from_path(path);
  return read;
}

Trial read_vicon_csv(std::istream& in, const std::string& source) {
  return read_vicon_csv_with_details(in, source).trial;
}

Trial read_vicon_csv_file(const std::string& path) { return read_vicon_csv_file_with_details(path).trial; }

void write_vicon_csv(std::ostream& out, const Trial& trial, const ViconCsvWriteOptions& options) {
  check_trial_for_writing(trial, "Vicon CSV");
  if (options.decimals < 0 || options.decimals > 15) {
    throw std::invalid_argument("Vicon CSV writer: decimals must be 0..15, got " + std::to_string(options.decimals));
  }
  if (options.first_frame < 0 || options.first_frame > std::numeric_limits<int64_t>::max() - trial.frames) {
    throw std::invalid_argument("Vicon CSV writer: first_frame must be >= 0, got " +
                                std::to_string(options.first_frame));
  }
  for (const char c : options.subject) {
    if (c == ':' || c == ',' || static_cast<unsigned char>(c) < 0x20) {
      throw std::invalid_argument("Vicon CSV writer: subject '" + options.subject +
                                  "' contains a ':', ',' or control character");
    }
  }
  check_frame_times(trial);
  const double units_per_metre = options.millimetres ? 1000.0 : 1.0;
  const std::string unit = options.millimetres ? "mm" : "m";
  const int64_t markers = trial.markers();
  const bool timed = !trial.timestamps_s.empty();

  std::string text;
  if (options.byte_order_mark) text += kByteOrderMark;
  text += kBlockTitle;
  text += '\n';
  {
    char buffer[64];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, trial.frame_rate_hz);
    (void)error;  // 64 characters hold any double
    text.append(buffer, end);
    text += '\n';
  }
  text += timed ? ",,," : ",,";
  for (const std::string& name : trial.marker_names) {
    if (!options.subject.empty()) text += options.subject + ":";
    text += name + ",,,";
  }
  text += "\nFrame,Sub Frame";
  if (timed) text += "," + std::string(kTimeAxis);
  for (int64_t m = 0; m < markers; ++m) text += ",X,Y,Z";
  text += timed ? "\n,,s," : "\n,,";
  for (int64_t i = 0; i < 3 * markers; ++i) {
    if (i > 0) text += ',';
    text += unit;
  }
  text += '\n';
  out.write(text.data(), static_cast<std::streamsize>(text.size()));

  for (int64_t f = 0; f < trial.frames; ++f) {
    if (timed && !any_present(trial, f)) continue;  // a frame without any point: the tracker delivered none
    text.clear();
    text += std::to_string(options.first_frame + f);
    text += ",0";
    if (timed) {
      text += ',';
      append_number(text, trial.timestamps_s[static_cast<std::size_t>(f)], kTimeDecimals);
    }
    for (int64_t i = 0; i < 3 * markers; ++i) {
      text += ',';
      const double value = trial.positions[static_cast<std::size_t>(f * 3 * markers + i)];
      if (!std::isnan(value)) append_number(text, value * units_per_metre, options.decimals);
    }
    text += '\n';
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  out.put('\n');
  if (!out) throw std::runtime_error("Vicon CSV writer: writing trial '" + trial.id + "' failed");
}

void write_vicon_csv_file(const std::string& path, const Trial& trial, const ViconCsvWriteOptions& options) {
  std::ostringstream out;
  write_vicon_csv(out, trial, options);
  write_file_atomically(path, out.view());
}

}  // namespace motion
