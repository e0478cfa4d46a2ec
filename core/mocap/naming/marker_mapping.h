// From a lab's marker names to the canonical 16 (markers.h): a raw trial
// (any markers, any names) becomes one with exactly kMarkerNames in order.
//
// A source marker's name is first stripped of a subject prefix ("P01:LFHD"
// -> "LFHD"), then looked up in the alias table (lab name -> canonical name,
// e.g. RFIN -> RHND); a name not in the table maps to itself if it is a
// canonical name. Vicon's Plug-in Gait full-body set maps as it comes: where
// nothing maps onto LHND / RHND, its finger marker (LFIN / RFIN) stands in,
// else a wrist marker (LWRB, then LWRA; the same on the right). Everything
// else is unused. Canonical markers no source marker maps onto are all NaN
// (gaps) in the result.
//
// Alias files: one "lab_name,canonical_name" per line; '#' starts a comment
// (to the end of the line); blank lines, white space around names, a UTF-8
// byte-order mark and CRLF line ends are allowed. Lab names are stripped of a
// subject prefix like marker names.
#pragma once

#include <istream>
#include <map>
#include <string>
#include <vector>

#include "core/mocap/format_error.h"
#include "core/mocap/trial.h"

namespace motion {

using MarkerAliases = std::map<std::string, std::string>;  // lab name -> canonical name

// Throws MocapFormatError naming `source` and the line for: a line without
// exactly two comma-separated names, an empty name, a canonical name not in
// kMarkerNames, a lab name listed twice, and a canonical lab name mapped onto
// another canonical marker whose own name is not mapped elsewhere (a trial on
// the canonical names would have two columns for one marker; a swap is fine).
MarkerAliases parse_marker_aliases(std::istream& in, const std::string& source);
MarkerAliases read_marker_aliases_file(const std::string& path);  // unreadable file: MocapFormatError

struct MarkerMappingReport {
  // For each canonical marker (kMarkerNames order), the source marker name
  // mapped onto it as it appears in the raw trial, or "" when missing.
  std::vector<std::string> sources;
  std::vector<std::string> missing;  // canonical names without a source, in canonical order
  std::vector<std::string> unused;   // source marker names (as in the raw trial) that map nowhere, in trial order
};

struct MappedTrial {
  Trial trial;  // exactly kMarkerNames, in order; id, rate, frames and labels of the raw trial
  MarkerMappingReport report;
};

// Throws std::invalid_argument when an alias names an unknown canonical
// marker, two aliases give one lab name different targets, two source
// markers map onto the same canonical one (the message names both), or the
// raw trial's positions do not have frames x markers x 3 values.
MappedTrial map_to_canonical_markers(const Trial& raw, const MarkerAliases& aliases = {});

}  // namespace motion
