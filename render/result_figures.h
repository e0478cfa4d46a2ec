// The project's results as plots (plot.h):
//   training curves   a training log's columns, grouped into panels by
//                     scale: losses; accuracies; the critic's Wasserstein
//                     estimate, gradient penalty and mismatch gap; anything
//                     else numeric in one more panel (epoch, elapsed_s,
//                     critic_steps are the x axis or bookkeeping, not drawn)
//   confusion         the confusion matrices of a training log's
//                     "# validation: {...}" line, of `motion-lab eval
//                     classifier --json` output, or of each line of
//                     docs/results/classifier.jsonl ("confusion_sum")
//   generator metrics one bar pair (generated, real) per metric of `motion-lab
//                     eval generator --json` output, each metric on its own scale
#pragma once

#include <string>
#include <vector>

#include "render/plot.h"
#include "render/training_log.h"

namespace motion::render {

// `columns` non-empty: only those, in one panel (std::invalid_argument for an unknown one).
PlotFigure training_curves_figure(const TrainingLog& log, const std::vector<std::string>& columns = {});

struct Confusion {
  std::string title;
  std::vector<std::string> classes;
  std::vector<std::vector<double>> counts;  // [true][predicted]
};

// From a training log, a JSON object or JSON lines (by content). Throws
// std::runtime_error naming the file (and line) when it holds no confusion
// matrix or a malformed one (classes and matrix sizes disagree).
std::vector<Confusion> read_confusions_file(const std::string& path);
std::vector<Confusion> parse_confusions(const std::string& text, const std::string& source);
PlotFigure confusion_figure(const std::vector<Confusion>& confusions, const std::string& title = "");

// From `motion-lab eval generator --json` output: every numeric metric that
// both the top level and "real" have (except the sample count n). Throws
// std::runtime_error naming the source if there is none.
PlotFigure generator_metrics_figure(const std::string& json_text, const std::string& source);
PlotFigure generator_metrics_figure_from_file(const std::string& path);

}  // namespace motion::render
