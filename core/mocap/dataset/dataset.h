// A dataset folder: manifest.csv plus the trial files it names.
//
// manifest.csv (header line required, this column order):
//   trial_id,participant,size,weight,balance,orientation,strategy,file
// `file` is relative to the folder (a Vicon CSV, or .c3d). Labels are checked
// against label_vocabulary.h; the loader rejects unknown labels, missing
// files, duplicate ids and malformed lines with an error naming the manifest
// line (MocapFormatError).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

struct DatasetEntry {
  std::string trial_id;
  TrialLabels labels;
  std::string file;  // relative to the dataset root
};

class Dataset {
 public:
  // Reads and validates <root>/manifest.csv (and that every file exists).
  // With `confine_to` (a folder) every entry's file, resolved with its
  // symlinks and `..`, must lie under it (its own resolution), else
  // MocapFormatError naming the line; load() checks again before reading.
  static Dataset open(const std::string& root, const std::string& confine_to = "");

  const std::string& root() const { return root_; }
  const std::vector<DatasetEntry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }

  // Reads entry i's file (by extension: .csv Vicon, .c3d C3D), sets id and labels.
  Trial load(std::size_t i) const;
  // All trials, in manifest order; progress(i, n) after each one when given.
  std::vector<Trial> load_all(const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

 private:
  std::string root_;
  std::string confine_to_;  // empty: not confined
  std::vector<DatasetEntry> entries_;
};

// Writes <root>/manifest.csv atomically (temporary file, fsync, rename).
void write_manifest(const std::string& root, const std::vector<DatasetEntry>& entries);

}  // namespace motion
