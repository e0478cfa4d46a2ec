#include "render/result_figures.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace motion::render {
namespace {

using json = nlohmann::json;

enum class Group { kLoss, kAccuracy, kCritic, kOther, kSkip };

Group group_of(const std::string& column) {
  if (column == "epoch" || column == "elapsed_s" || column == "critic_steps" || column == "step") return Group::kSkip;
  if (column.find("accuracy") != std::string::npos) return Group::kAccuracy;
  if (column == "wasserstein" || column == "gradient_penalty" || column == "mismatch_gap") return Group::kCritic;
  if (column.find("loss") != std::string::npos) return Group::kLoss;
  return Group::kOther;
}

std::string pretty(std::string name) {
  for (char& c : name)
    if (c == '_') c = ' ';
  return name;
}

std::string read_text(const std::string& path, const char* what) {
  try {
    return read_file_bytes(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot read the ") + what + " '" + path + "': " + e.what());
  }
}

// A confusion matrix from an object with "classes" and "confusion" (or "confusion_sum").
std::optional<Confusion> confusion_of(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("classes")) return std::nullopt;
  const char* key = j.contains("confusion_sum") ? "confusion_sum" : (j.contains("confusion") ? "confusion" : nullptr);
  if (key == nullptr) return std::nullopt;
  Confusion c;
  try {
    c.classes = j.at("classes").get<std::vector<std::string>>();
    c.counts = j.at(key).get<std::vector<std::vector<double>>>();
  } catch (const json::exception& e) {
    throw std::runtime_error(where + ": malformed classes or " + key + ": " + e.what());
  }
  if (c.classes.empty() || c.counts.size() != c.classes.size())
    throw std::runtime_error(where + ": " + std::to_string(c.classes.size()) + " classes but " +
                             std::to_string(c.counts.size()) + " matrix rows");
  for (const auto& row : c.counts)
    if (row.size() != c.classes.size())
      throw std::runtime_error(where + ": a matrix row has " + std::to_string(row.size()) + " cells for " +
                               std::to_string(c.classes.size()) + " classes");
  std::string title;
  for (const char* k : {"task", "arch", "split", "augment"}) {
    if (j.contains(k) && j[k].is_string()) title += (title.empty() ? "" : " / ") + j[k].get<std::string>();
  }
  if (title.empty()) {
    for (const auto& cl : c.classes) title += (title.empty() ? "" : " vs ") + cl;
  }
  if (j.contains("accuracy") && j["accuracy"].is_number()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " (accuracy %.2f)", j["accuracy"].get<double>());
    title += buf;
  } else if (j.contains("accuracy_mean") && j["accuracy_mean"].is_number()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " (accuracy %.2f)", j["accuracy_mean"].get<double>());
    title += buf;
  }
  c.title = title;
  return c;
}

// Metric keys of the generator evaluation, with readable names.
const std::map<std::string, std::string>& metric_names() {
  static const std::map<std::string, std::string> names = {
      {"fid_train", "FID vs training"},
      {"fid_test", "FID vs held-out"},
      {"accuracy", "recognition accuracy"},
      {"diversity", "diversity"},
      {"multimodality", "multimodality"},
      {"impossible_rate", "impossible motions"},
      {"head_rigid_std_m", "head spread (m)"},
      {"shoulder_rigid_std_m", "shoulder spread (m)"},
      {"waist_rigid_std_m", "waist spread (m)"},
      {"bowl_hand_distance_m", "bowl to hand (m)"},
      {"foot_sliding_mps", "toe speed planted (m/s)"},
  };
  return names;
}

}  // namespace

PlotFigure training_curves_figure(const TrainingLog& log, const std::vector<std::string>& columns) {
  std::vector<double> x;
  std::string x_label = "epoch";
  if (log.has_column("epoch")) {
    x = log.column("epoch");
  } else {
    x_label = "row";
    for (std::size_t i = 0; i < log.rows(); ++i) x.push_back(static_cast<double>(i + 1));
  }
  const auto series = [&](const std::string& c) { return LineSeries{pretty(c), x, log.column(c)}; };
  PlotFigure fig;
  const std::string kind = log.kind();
  fig.title = "Training" + (kind.empty() ? std::string() : " (" + kind + ")") + ": " + log.source;
  if (!columns.empty()) {
    LineChart chart{"", x_label, "", {}};
    for (const auto& c : columns) chart.series.push_back(series(c));  // throws for an unknown column
    fig.charts.push_back(chart);
    return fig;
  }
  LineChart loss{"losses", x_label, "loss", {}}, accuracy{"accuracy", x_label, "accuracy", {}};
  LineChart critic{"critic", x_label, "value", {}}, other{"other", x_label, "", {}};
  for (const auto& c : log.columns) {
    switch (group_of(c)) {
      case Group::kLoss:
        loss.series.push_back(series(c));
        break;
      case Group::kAccuracy:
        accuracy.series.push_back(series(c));
        break;
      case Group::kCritic:
        critic.series.push_back(series(c));
        break;
      case Group::kOther:
        other.series.push_back(series(c));
        break;
      case Group::kSkip:
        break;
    }
  }
  if (critic.series.size() == 1) critic.y_label = critic.series[0].name;
  for (LineChart* c : {&loss, &accuracy, &critic, &other}) {
    // Drop series with nothing finite (e.g. a mismatch gap column of an old run).
    std::erase_if(c->series, [](const LineSeries& s) {
      for (double v : s.y)
        if (std::isfinite(v)) return false;
      return true;
    });
    if (!c->series.empty()) fig.charts.push_back(*c);
  }
  if (fig.charts.empty()) throw std::invalid_argument(log.source + ": no column to plot");
  return fig;
}

std::vector<Confusion> parse_confusions(const std::string& text, const std::string& source) {
  std::vector<Confusion> out;
  // A whole JSON document?
  try {
    const json j = json::parse(text);
    if (auto c = confusion_of(j, source)) out.push_back(*c);
    if (out.empty()) throw std::runtime_error(source + ": no confusion matrix (\"classes\" and \"confusion\") in it");
    return out;
  } catch (const json::parse_error&) {
    // not one document: JSON lines or a training log
  }
  std::size_t pos = 0;
  int64_t line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    std::size_t brace = std::string::npos;
    if (!line.empty() && line[0] == '{') {
      brace = 0;
    } else if (line.rfind("# validation:", 0) == 0) {
      brace = line.find('{');
    }
    if (brace == std::string::npos) continue;
    json j;
    try {
      j = json::parse(line.substr(brace));
    } catch (const json::parse_error& e) {
      throw std::runtime_error(where + ": not valid JSON: " + e.what());
    }
    if (auto c = confusion_of(j, where)) out.push_back(*c);
  }
  if (out.empty()) throw std::runtime_error(source + ": no confusion matrix found");
  return out;
}

std::vector<Confusion> read_confusions_file(const std::string& path) {
  return parse_confusions(read_text(path, "results file"), path);
}

PlotFigure confusion_figure(const std::vector<Confusion>& confusions, const std::string& title) {
  if (confusions.empty()) throw std::invalid_argument("confusion plot: no matrix");
  PlotFigure fig;
  fig.title = title;
  fig.columns = confusions.size() <= 3 ? 0 : (confusions.size() <= 4 ? 2 : 3);
  for (const Confusion& c : confusions) {
    MatrixChart m;
    m.title = c.title;
    m.x_label = "predicted";
    m.y_label = "true";
    m.row_labels = c.classes;
    m.column_labels = c.classes;
    m.cells = c.counts;
    fig.charts.push_back(m);
  }
  return fig;
}

PlotFigure generator_metrics_figure(const std::string& json_text, const std::string& source) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("real") || !j["real"].is_object())
    throw std::runtime_error(source +
                             ": expected the output of 'motion-lab eval generator --json' (an object with \"real\")");
  const json& real = j["real"];
  PlotFigure fig;
  fig.title = "Generated vs real";
  if (j.contains("n") && real.contains("n") && j["n"].is_number() && real["n"].is_number())
    fig.title += " (" + std::to_string(j["n"].get<int64_t>()) + " generated, " +
                 std::to_string(real["n"].get<int64_t>()) + " real held-out)";
  for (const auto& [key, value] : j.items()) {
    if (key == "n" || !value.is_number() || !real.contains(key) || !real[key].is_number()) continue;
    const auto it = metric_names().find(key);
    BarChart b;
    b.title = it != metric_names().end() ? it->second : pretty(key);
    b.categories = {"generated", "real"};
    b.series = {b.title};
    b.values = {{value.get<double>(), real[key].get<double>()}};
    fig.charts.push_back(b);
  }
  if (fig.charts.empty()) throw std::runtime_error(source + ": no metric that both generated and real have");
  // The known metrics first, in the table's order.
  std::vector<Chart> ordered;
  for (const char* key :
       {"fid_train", "fid_test", "accuracy", "diversity", "multimodality", "impossible_rate", "head_rigid_std_m",
        "shoulder_rigid_std_m", "waist_rigid_std_m", "bowl_hand_distance_m", "foot_sliding_mps"}) {
    const std::string name = metric_names().at(key);
    for (const Chart& c : fig.charts)
      if (std::get<BarChart>(c).title == name) ordered.push_back(c);
  }
  for (const Chart& c : fig.charts) {
    bool known = false;
    for (const auto& [k, name] : metric_names()) known = known || std::get<BarChart>(c).title == name;
    if (!known) ordered.push_back(c);
  }
  fig.charts = ordered;
  fig.columns = fig.charts.size() <= 4 ? 0 : 4;
  return fig;
}

PlotFigure generator_metrics_figure_from_file(const std::string& path) {
  return generator_metrics_figure(read_text(path, "evaluation file"), path);
}

}  // namespace motion::render
