// A model's training.log (models/*/N/training.log, written by `motion-lab
// train ...`): '#' comment lines (the command, options, corpus, and a final
// "# validation: {...}" or "# summary: {...}" JSON line), one CSV header line
// of column names, then one row of numbers per epoch. The columns differ
// between logs (classifier: train_loss, train_accuracy, val_loss,
// val_accuracy, ...; generator: critic_loss, wasserstein, gradient_penalty,
// generator_loss, [mismatch_gap,] ...); the reader takes whatever the header
// names. Cells may be "nan"/"inf" or empty (NaN).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motion::render {

struct TrainingLog {
  std::string source;
  std::vector<std::string> comments;  // text of the '#' lines, without "# "
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  // values[column][row]

  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  bool has_column(std::string_view name) const;
  // std::invalid_argument naming the source, the column and the columns there are.
  const std::vector<double>& column(std::string_view name) const;
  // The text after "key: " of the last comment starting with it ("validation" -> "{...}").
  std::optional<std::string> comment_value(std::string_view key) const;
  // "classifier", "generator", ... from a "motion-lab train KIND" comment; "" if none.
  std::string kind() const;
};

// Throws std::runtime_error "<source>:<line>: ..." for: no header line, an
// empty or duplicate column name, a row with another number of cells than
// the header, a cell that is not a number, no data row.
TrainingLog parse_training_log(std::string_view text, const std::string& source);
TrainingLog read_training_log_file(const std::string& path);  // unreadable file: std::runtime_error naming it

}  // namespace motion::render
