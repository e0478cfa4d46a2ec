// motion-lab plot: results as PNG or SVG charts (render/result_figures.h).
//   motion-lab plot training LOG --out OUT.png|.svg [--columns a,b,...]
//   motion-lab plot confusion FILE --out OUT.png|.svg [--index I ...]
//   motion-lab plot metrics EVAL.json --out OUT.png|.svg
// Each takes [--width W] [--height H] [--title TEXT].
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "render/plot.h"
#include "render/result_figures.h"
#include "tools/motion_lab/commands.h"

namespace motion::lab {

namespace {

struct PlotArgs {
  std::string file, out, title;
  bool title_set = false;
  int width = 0, height = 0;
  std::vector<std::string> columns;
  std::vector<int> indices;
};

CLI::App* add_plot_subcommand(CLI::App& plot, const char* name, const char* help, const char* file_help,
                              const std::shared_ptr<PlotArgs>& a, int width, int height) {
  a->width = width;
  a->height = height;
  CLI::App* cmd = plot.add_subcommand(name, help);
  cmd->add_option("file", a->file, file_help)->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "OUT.png or OUT.svg")->required();
  cmd->add_option("--width", a->width, "picture width in pixels")->capture_default_str();
  cmd->add_option("--height", a->height, "picture height in pixels")->capture_default_str();
  cmd->add_option("--title", a->title, "the figure's title (default: from the input)");
  return cmd;
}

void write(const std::shared_ptr<PlotArgs>& a, render::PlotFigure figure) {
  if (!a->title.empty()) figure.title = a->title;
  render::write_plot_file(a->out, figure, a->width, a->height);
  std::printf("wrote %s (%dx%d, %zu chart(s))\n", a->out.c_str(), a->width, a->height, figure.charts.size());
}

}  // namespace

void add_plot_command(CLI::App& app) {
  CLI::App* plot = app.add_subcommand("plot", "charts of results: training curves, confusion matrices, metrics");
  plot->require_subcommand(1);

  auto t = std::make_shared<PlotArgs>();
  CLI::App* training = add_plot_subcommand(
      *plot, "training", "training curves of a training log (losses, accuracy, Wasserstein estimate, ...)",
      "a training log (models/NAME/N/training.log)", t, 1000, 360);
  training->add_option("--columns", t->columns, "only these columns, in one chart")->delimiter(',');
  training->callback(
      [t] { write(t, render::training_curves_figure(render::read_training_log_file(t->file), t->columns)); });

  auto c = std::make_shared<PlotArgs>();
  CLI::App* confusion = add_plot_subcommand(
      *plot, "confusion",
      "confusion matrices: of a training log's validation line, 'eval classifier --json' output, or JSON lines",
      "a training log, a JSON object or a JSON-lines file (docs/results/classifier-calibration.jsonl)", c, 900, 420);
  confusion->add_option("--index", c->indices, "only these matrices of the file (0-based, in file order)");
  confusion->callback([c] {
    std::vector<render::Confusion> all = render::read_confusions_file(c->file);
    std::vector<render::Confusion> chosen;
    for (const int i : c->indices) {
      if (i < 0 || i >= static_cast<int>(all.size()))
        throw std::invalid_argument("--index " + std::to_string(i) + ": " + c->file + " has " +
                                    std::to_string(all.size()) + " confusion matrices (0 .. " +
                                    std::to_string(all.size() - 1) + ")");
      chosen.push_back(all[static_cast<std::size_t>(i)]);
    }
    write(c, render::confusion_figure(chosen.empty() ? all : chosen, "Confusion (rows true, columns predicted)"));
  });

  auto m = std::make_shared<PlotArgs>();
  CLI::App* metrics = add_plot_subcommand(*plot, "metrics", "generated vs real, one bar pair per metric",
                                          "'motion-lab eval generator --json' output", m, 1100, 560);
  metrics->callback([m] { write(m, render::generator_metrics_figure_from_file(m->file)); });
}

}  // namespace motion::lab
