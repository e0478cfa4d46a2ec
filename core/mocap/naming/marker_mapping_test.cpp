// Mapping a lab's markers onto the canonical 16: identity and alias
// mapping, subject prefixes, the report of missing and unused markers, the
// errors for ambiguous or unknown mappings, the alias-file parser, and a
// real Vicon export mapped with an alias table.
#include "core/mocap/naming/marker_mapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/formats/trial_test_support.h"
#include "core/mocap/formats/vicon_csv.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

using test::TempDir;

std::vector<std::string> canonical_names() { return {kMarkerNames.begin(), kMarkerNames.end()}; }

// Marker m of the raw trial has x = 100 m + f, y = m, z = -f, so every value tells where it came from.
Trial labelled_trial(std::vector<std::string> names, int64_t frames = 4) {
  Trial t = Trial::empty(std::move(names), frames, 119.88);
  t.id = "raw";
  t.labels.participant = "P05";
  t.labels.strategy = "G";
  for (int64_t f = 0; f < frames; ++f) {
    for (int64_t m = 0; m < t.markers(); ++m) {
      t.at(f, m, 0) = 100.0 * static_cast<double>(m) + static_cast<double>(f);
      t.at(f, m, 1) = static_cast<double>(m);
      t.at(f, m, 2) = -static_cast<double>(f);
    }
  }
  return t;
}

int canonical(const char* name) {
  return static_cast<int>(std::find(kMarkerNames.begin(), kMarkerNames.end(), name) - kMarkerNames.begin());
}

void expect_from(const Trial& mapped, const char* canonical_name, int64_t raw_marker) {
  SCOPED_TRACE(canonical_name);
  const int c = canonical(canonical_name);
  ASSERT_LT(c, kMarkerCount);
  for (int64_t f = 0; f < mapped.frames; ++f) {
    EXPECT_EQ(mapped.at(f, c, 0), 100.0 * static_cast<double>(raw_marker) + static_cast<double>(f));
    EXPECT_EQ(mapped.at(f, c, 1), static_cast<double>(raw_marker));
    EXPECT_EQ(mapped.at(f, c, 2), -static_cast<double>(f));
  }
}

void expect_missing(const Trial& mapped, const char* canonical_name) {
  SCOPED_TRACE(canonical_name);
  const int c = canonical(canonical_name);
  for (int64_t f = 0; f < mapped.frames; ++f) EXPECT_FALSE(mapped.present(f, c));
}

TEST(MarkerMappingTest, CanonicalNamesMapToThemselvesInCanonicalOrder) {
  // Scrambled order, a subject prefix, extras, and four canonical markers absent.
  const Trial raw = labelled_trial({"BOWL", "P01:LFHD", "C7", "EXTRA1", "RHND", "LHND", "RFHD", "LBHD", "RBHD", "LSHO",
                                    "RSHO", "LASI", "RASI", "lpsi", "RTOE", "EXTRA2"});
  const MappedTrial out = map_to_canonical_markers(raw);
  const Trial& t = out.trial;
  EXPECT_EQ(t.marker_names, canonical_names());
  EXPECT_EQ(t.frames, raw.frames);
  EXPECT_EQ(t.frame_rate_hz, raw.frame_rate_hz);
  EXPECT_EQ(t.id, "raw");
  EXPECT_EQ(t.labels, raw.labels);
  EXPECT_EQ(t.positions.size(), static_cast<std::size_t>(raw.frames * kFeatureCount));
  expect_from(t, "BOWL", 0);
  expect_from(t, "LFHD", 1);
  expect_from(t, "C7", 2);
  expect_from(t, "RHND", 4);
  expect_from(t, "LHND", 5);
  expect_from(t, "RTOE", 14);
  for (const char* name : {"LPSI", "RPSI", "LTOE"}) expect_missing(t, name);
  EXPECT_EQ(out.report.missing, (std::vector<std::string>{"LPSI", "RPSI", "LTOE"}));
  EXPECT_EQ(out.report.unused, (std::vector<std::string>{"EXTRA1", "lpsi", "EXTRA2"}));  // names are case-sensitive
  ASSERT_EQ(out.report.sources.size(), static_cast<std::size_t>(kMarkerCount));
  EXPECT_EQ(out.report.sources[0], "P01:LFHD");
  EXPECT_EQ(out.report.sources[static_cast<std::size_t>(canonical("LPSI"))], "");
}

TEST(MarkerMappingTest, AliasesRenameLabMarkersAndWinOverIdentity) {
  const Trial raw = labelled_trial({"RFIN", "LFIN", "CLAV", "S2:LHND", "BOWL1"});
  const MarkerAliases aliases = {
      {"RFIN", "RHND"}, {"LFIN", "LHND"}, {"BOWL1", "BOWL"}, {"LHND", "LTOE"}, {"NOT_IN_TRIAL", "C7"}};
  const MappedTrial out = map_to_canonical_markers(raw, aliases);
  expect_from(out.trial, "RHND", 0);
  expect_from(out.trial, "LHND", 1);
  expect_from(out.trial, "LTOE", 3);  // the lab's "LHND" is aliased away
  expect_from(out.trial, "BOWL", 4);
  expect_missing(out.trial, "C7");
  EXPECT_EQ(out.report.unused, std::vector<std::string>{"CLAV"});
  EXPECT_EQ(out.report.missing.size(), 12u);
  EXPECT_EQ(out.report.sources[static_cast<std::size_t>(canonical("LTOE"))], "S2:LHND");
}

TEST(MarkerMappingTest, AliasKeysMayCarryASubjectPrefix) {
  const MappedTrial out = map_to_canonical_markers(labelled_trial({"P09:RFIN"}), {{"P01:RFIN", "RHND"}});
  expect_from(out.trial, "RHND", 0);
}

TEST(MarkerMappingTest, TwoSourcesOntoOneCanonicalMarkerIsAnError) {
  const auto message_of = [](const Trial& raw, const MarkerAliases& aliases) -> std::string {
    try {
      map_to_canonical_markers(raw, aliases);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  std::string m = message_of(labelled_trial({"RHND", "RFIN"}), {{"RFIN", "RHND"}});
  EXPECT_NE(m.find("'RHND' and 'RFIN' both map onto RHND"), std::string::npos) << m;
  m = message_of(labelled_trial({"P01:LFHD", "P02:LFHD"}), {});
  EXPECT_NE(m.find("'P01:LFHD' and 'P02:LFHD'"), std::string::npos) << m;
  m = message_of(labelled_trial({"A1", "A2"}), {{"A1", "C7"}, {"A2", "C7"}});
  EXPECT_NE(m.find("both map onto C7"), std::string::npos) << m;
  // Not an error when only one of them is in the trial.
  EXPECT_NO_THROW(map_to_canonical_markers(labelled_trial({"A1", "X"}), {{"A1", "C7"}, {"A2", "C7"}}));
}

TEST(MarkerMappingTest, PlugInGaitFingerOrWristMarkersStandInForTheHands) {
  // Plug-in Gait full body (a part): no LHND / RHND; fingers and wrists instead.
  const Trial t = labelled_trial({"LFHD", "C7", "LWRA", "LWRB", "LFIN", "RWRA", "RWRB", "BOWL"});
  const MappedTrial mapped = map_to_canonical_markers(t);
  EXPECT_EQ(mapped.report.sources[11], "LFIN");  // LHND
  EXPECT_EQ(mapped.report.sources[12], "RWRB");  // RHND: no RFIN
  EXPECT_EQ(std::count(mapped.report.unused.begin(), mapped.report.unused.end(), "LFIN"), 0);
  EXPECT_EQ(std::count(mapped.report.unused.begin(), mapped.report.unused.end(), "LWRA"), 1);
  for (int64_t f = 0; f < t.frames; ++f) EXPECT_EQ(mapped.trial.at(f, 11, 0), t.at(f, t.marker_index("LFIN"), 0));
  // A real hand marker (or an alias onto it) wins.
  const Trial with_hand = labelled_trial({"LHND", "LFIN", "BOWL"});
  EXPECT_EQ(map_to_canonical_markers(with_hand).report.sources[11], "LHND");
  EXPECT_EQ(map_to_canonical_markers(labelled_trial({"LFIN", "LHAND"}), {{"LHAND", "LHND"}}).report.sources[11],
            "LHAND");
}

TEST(MarkerMappingTest, UnknownCanonicalNamesAndBadTrialsAreErrors) {
  EXPECT_THROW(map_to_canonical_markers(labelled_trial({"RFIN"}), {{"RFIN", "RFIN"}}), std::invalid_argument);
  EXPECT_THROW(map_to_canonical_markers(labelled_trial({"X"}), {{"X", "rhnd"}}), std::invalid_argument);
  EXPECT_THROW(map_to_canonical_markers(labelled_trial({"X"}), {{"P1:X", "C7"}, {"X", "BOWL"}}), std::invalid_argument);
  Trial broken = labelled_trial({"C7"});
  broken.positions.pop_back();
  EXPECT_THROW(map_to_canonical_markers(broken), std::invalid_argument);
}

TEST(MarkerMappingTest, ARealViconExportWithAnAliasTable) {
  const Trial raw = read_vicon_csv_file(test::vicon_ue_adl_file("ADL001DL1.csv"));
  std::istringstream table(
      "# UE-ADL upper-limb set onto the study's markers\n"
      "RFTP,RHND   # right fingertip\n"
      "LFTP,LHND\n"
      "RSHO1,RSHO\n"
      "LSHO1,LSHO\n"
      "RGTH,RASI   # anatomical: empty in movement trials\n");
  const MappedTrial out = map_to_canonical_markers(raw, parse_marker_aliases(table, "ue-adl.aliases"));
  const Trial& t = out.trial;
  EXPECT_EQ(t.frames, 836);
  EXPECT_EQ(t.frame_rate_hz, 100.0);
  const int64_t rftp = raw.marker_index("RFTP");
  for (int64_t f = 0; f < t.frames; ++f) {
    for (int a = 0; a < 3; ++a) ASSERT_EQ(t.at(f, canonical("RHND"), a), raw.at(f, rftp, a));
  }
  EXPECT_EQ(test::gap_runs(t, canonical("RASI")), std::vector<int64_t>{836});
  EXPECT_EQ(out.report.missing, (std::vector<std::string>{"LFHD", "RFHD", "LBHD", "RBHD", "C7", "LASI", "LPSI", "RPSI",
                                                          "LTOE", "RTOE", "BOWL"}));
  EXPECT_EQ(out.report.unused.size(), 49u - 5u);
}

// ---------------------------------------------------------------------------
// Alias files.

MarkerAliases parse(const std::string& text) {
  std::istringstream in(text);
  return parse_marker_aliases(in, "lab.aliases");
}

TEST(MarkerMappingAliasFileTest, ParsesCommentsBlankLinesCrlfBomAndPrefixes) {
  const MarkerAliases aliases = parse(
      "\xEF\xBB\xBF# lab -> canonical\r\n"
      "\r\n"
      "RFIN,RHND\r\n"
      "  LFIN , LHND  # spaces are trimmed\n"
      "P01:CLAV,C7\n"
      "   # indented comment\n"
      "BOWL,BOWL");
  const MarkerAliases expected = {{"RFIN", "RHND"}, {"LFIN", "LHND"}, {"CLAV", "C7"}, {"BOWL", "BOWL"}};
  EXPECT_EQ(aliases, expected);
  EXPECT_TRUE(parse("# only comments\n\n").empty());
}

TEST(MarkerMappingAliasFileTest, MalformedLinesFailNamingSourceAndLine) {
  struct Case {
    const char* name;
    std::string text;
    int64_t line;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"no comma", "RFIN,RHND\nLFIN LHND\n", 2, "expected 'lab_name,canonical_name'"},
      {"three fields", "RFIN,RHND,extra\n", 1, "expected 'lab_name,canonical_name'"},
      {"empty lab name", "# c\n,RHND\n", 2, "empty marker name"},
      {"empty canonical name", "RFIN,\n", 1, "empty marker name"},
      {"prefix only", "P01:,RHND\n", 1, "empty marker name"},
      {"unknown canonical", "\nRFIN,RFINGER\n", 2, "'RFINGER' is not a canonical marker"},
      {"lower-case canonical", "RFIN,rhnd\n", 1, "'rhnd' is not a canonical marker"},
      {"lab name twice", "RFIN,RHND\n\nRFIN,LHND\n", 3, "already mapped on line 1"},
      {"lab name twice via prefix", "P1:RFIN,RHND\nRFIN,RHND\n", 2, "already mapped on line 1"},
      {"header line", "lab_name,canonical_name\n", 1, "'canonical_name' is not a canonical marker"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      parse(c.text);
      ADD_FAILURE() << "no error for " << c.name;
    } catch (const MocapFormatError& e) {
      EXPECT_EQ(e.source(), "lab.aliases");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("lab.aliases:" + std::to_string(c.line) + ": ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

TEST(MarkerMappingAliasFileTest, ReadsFilesAndNamesAMissingOne) {
  TempDir dir;
  const std::string path = dir.file("lab.aliases");
  test::write_text_file(path, "RFIN,RHND\n");
  EXPECT_EQ(read_marker_aliases_file(path), (MarkerAliases{{"RFIN", "RHND"}}));
  const std::string missing = dir.file("none.aliases");
  try {
    read_marker_aliases_file(missing);
    ADD_FAILURE() << "no error";
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(e.source(), missing);
  }
  test::write_text_file(path, "RFIN,RHND\nbad\n");
  try {
    read_marker_aliases_file(path);
    ADD_FAILURE() << "no error";
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":2: ", 0), 0u) << e.what();
  }
}

// Found by fuzz/marker_aliases_fuzz (crash-965e1da6...): "RFHD,BOWL" parsed, then every trial
// with both an RFHD and a BOWL column failed to map ("both map onto BOWL"), blaming the trial
// for the table. Now the table is refused, naming its line; a swap still parses.
TEST(MarkerMappingTest, AliasTableMappingTwoCanonicalMarkersOntoOneIsRefused) {
  std::istringstream found(
      "#canonical\xff\x17"
      "07:BFIN,RHND\nLF\tN , LHND\nRFHD,BOWL\n");
  try {
    parse_marker_aliases(found, "fuzz.aliases");
    ADD_FAILURE() << "parsed";
  } catch (const MocapFormatError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("'RFHD' and 'BOWL' would both map onto BOWL"), std::string::npos) << e.what();
  }
  std::istringstream swap("LHND,RHND\nRHND,LHND\n");
  const MarkerAliases swapped = parse_marker_aliases(swap, "swap.aliases");
  const Trial carry = labelled_trial(canonical_names());
  EXPECT_NO_THROW(map_to_canonical_markers(carry, swapped));
}

}  // namespace
}  // namespace motion
