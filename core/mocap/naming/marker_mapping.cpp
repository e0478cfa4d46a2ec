#include "core/mocap/naming/marker_mapping.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string_view>

#include "core/mocap/invalid_trial.h"
#include "core/mocap/mocap_file.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/subject_prefix.h"

namespace motion {
namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

// Index in kMarkerNames, or -1.
int canonical_index(std::string_view name) {
  const auto it = std::find(kMarkerNames.begin(), kMarkerNames.end(), name);
  return it == kMarkerNames.end() ? -1 : static_cast<int>(it - kMarkerNames.begin());
}

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string canonical_list() {
  std::string list;
  for (const std::string_view name : kMarkerNames) {
    if (!list.empty()) list += ' ';
    list += name;
  }
  return list;
}

// A trial on the canonical names must map without two columns onto one marker: a table that
// maps canonical X onto C while C's own column still maps onto C (found by fuzzing) made every
// such trial fail, blaming the trial for the table. Swaps (X -> C and C -> X) are fine.
void reject_ambiguous_canonical_targets(const MarkerAliases& aliases, const std::map<std::string, int64_t>& line_of,
                                        const std::string& source) {
  std::map<std::string, std::string> source_of;  // target -> the canonical column mapping onto it
  for (const std::string_view name : kMarkerNames) {
    const std::string column(name);
    const auto alias = aliases.find(column);
    const std::string target = alias == aliases.end() ? column : alias->second;
    const auto [it, inserted] = source_of.emplace(target, column);
    if (inserted) continue;
    const std::string& remapped = alias != aliases.end() ? column : it->second;
    throw MocapFormatError(source, line_of.at(remapped), -1,
                           "canonical markers '" + it->second + "' and '" + column + "' would both map onto " + target +
                               ": a trial with both columns would be ambiguous (a swap of two markers is fine)");
  }
}

}  // namespace

MarkerAliases parse_marker_aliases(std::istream& in, const std::string& source) {
  MarkerAliases aliases;
  std::map<std::string, int64_t> line_of;
  std::string text;
  int64_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::string_view view = text;
    if (line == 1 && view.substr(0, kByteOrderMark.size()) == kByteOrderMark) view.remove_prefix(kByteOrderMark.size());
    view = trim(view.substr(0, view.find('#')));
    if (view.empty()) continue;
    const auto fail = [&](const std::string& what) { throw MocapFormatError(source, line, -1, what); };
    const std::size_t comma = view.find(',');
    if (comma == std::string_view::npos || view.find(',', comma + 1) != std::string_view::npos) {
      fail("expected 'lab_name,canonical_name', found '" + std::string(view) + "'");
    }
    const std::string lab(trim(strip_subject_prefix(trim(view.substr(0, comma)))));
    const std::string canonical(trim(view.substr(comma + 1)));
    if (lab.empty() || canonical.empty()) fail("empty marker name in '" + std::string(view) + "'");
    if (canonical_index(canonical) < 0) {
      fail("'" + canonical + "' is not a canonical marker (" + canonical_list() + ")");
    }
    const auto [it, inserted] = line_of.emplace(lab, line);
    if (!inserted) fail("lab marker '" + lab + "' is already mapped on line " + std::to_string(it->second));
    aliases.emplace(lab, canonical);
  }
  if (in.bad()) throw MocapFormatError(source, line + 1, -1, "reading the alias file failed");
  reject_ambiguous_canonical_targets(aliases, line_of, source);
  return aliases;
}

MarkerAliases read_marker_aliases_file(const std::string& path) {
  std::ifstream in = open_mocap_file(path);
  return parse_marker_aliases(in, path);
}

namespace {

// Vicon's Plug-in Gait full-body set has no hand marker of the study's: where
// nothing maps onto LHND / RHND, its finger marker stands in (LFIN / RFIN),
// else the little-finger-side wrist marker (LWRB / RWRB), else the thumb-side
// one (LWRA / RWRA), when that marker maps nowhere else.
void use_plug_in_gait_hands(const Trial& raw, std::vector<int64_t>& source_column, MarkerMappingReport& report) {
  static const std::array<std::pair<int, std::array<const char*, 3>>, 2> kStandIns = {
      {{canonical_index("LHND"), {"LFIN", "LWRB", "LWRA"}}, {canonical_index("RHND"), {"RFIN", "RWRB", "RWRA"}}}};
  for (const auto& [hand, candidates] : kStandIns) {
    const auto h = static_cast<std::size_t>(hand);
    if (source_column[h] >= 0) continue;
    for (const char* candidate : candidates) {
      const auto unused = std::find_if(report.unused.begin(), report.unused.end(),
                                       [&](const std::string& n) { return strip_subject_prefix(n) == candidate; });
      if (unused == report.unused.end()) continue;
      source_column[h] = raw.marker_index(*unused);
      report.sources[h] = *unused;
      report.unused.erase(unused);
      break;
    }
  }
}

}  // namespace

MappedTrial map_to_canonical_markers(const Trial& raw, const MarkerAliases& aliases) {
  if (raw.frames < 0 || static_cast<int64_t>(raw.positions.size()) != raw.frames * raw.markers() * 3) {
    throw InvalidTrial("trial '" + raw.id + "': positions has " + std::to_string(raw.positions.size()) +
                       " values for " + std::to_string(raw.frames) + " frames x " + std::to_string(raw.markers()) +
                       " markers x 3");
  }
  // Keyed by lab name without subject prefix.
  std::map<std::string, int> alias_target;
  for (const auto& [lab, canonical] : aliases) {
    const int index = canonical_index(canonical);
    if (index < 0) {
      throw std::invalid_argument("marker alias '" + lab + "' -> '" + canonical + "': not a canonical marker (" +
                                  canonical_list() + ")");
    }
    const std::string key(strip_subject_prefix(lab));
    const auto [it, inserted] = alias_target.emplace(key, index);
    if (!inserted && it->second != index) {
      throw std::invalid_argument("marker aliases map '" + key + "' onto both " +
                                  std::string(kMarkerNames[static_cast<std::size_t>(it->second)]) + " and " +
                                  canonical);
    }
  }

  MappedTrial out;
  MarkerMappingReport& report = out.report;
  report.sources.assign(kMarkerCount, std::string());
  std::vector<int64_t> source_column(kMarkerCount, -1);
  for (int64_t m = 0; m < raw.markers(); ++m) {
    const std::string& name = raw.marker_names[static_cast<std::size_t>(m)];
    const std::string bare(strip_subject_prefix(name));
    int target = -1;
    if (const auto it = alias_target.find(bare); it != alias_target.end()) {
      target = it->second;
    } else {
      target = canonical_index(bare);
    }
    if (target < 0) {
      report.unused.push_back(name);
      continue;
    }
    const auto t = static_cast<std::size_t>(target);
    if (source_column[t] >= 0) {
      throw InvalidTrial("trial '" + raw.id + "': markers '" + report.sources[t] + "' and '" + name +
                         "' both map onto " + std::string(kMarkerNames[t]));
    }
    source_column[t] = m;
    report.sources[t] = name;
  }
  use_plug_in_gait_hands(raw, source_column, report);

  std::vector<std::string> names(kMarkerNames.begin(), kMarkerNames.end());
  out.trial = Trial::empty(std::move(names), raw.frames, raw.frame_rate_hz);
  out.trial.id = raw.id;
  out.trial.labels = raw.labels;
  for (int c = 0; c < kMarkerCount; ++c) {
    const int64_t m = source_column[static_cast<std::size_t>(c)];
    if (m < 0) {
      report.missing.emplace_back(kMarkerNames[static_cast<std::size_t>(c)]);
      continue;
    }
    for (int64_t f = 0; f < raw.frames; ++f) {
      for (int a = 0; a < 3; ++a) out.trial.at(f, c, a) = raw.at(f, m, a);
    }
  }
  return out;
}

}  // namespace motion
