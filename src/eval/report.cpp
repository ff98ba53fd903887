#include "eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "core/text.hpp"

namespace fapbayes {

namespace {
std::pair<double, double> MeanSd(const std::vector<double>& v) {
  if (v.empty()) return {0, 0};
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  if (v.size() < 2) return {mean, 0};
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

std::string Fixed(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Pad(const std::string& s, std::size_t w) { return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' '); }
std::string PadLeft(const std::string& s, std::size_t w) { return s.size() >= w ? " " + s : std::string(w - s.size(), ' ') + s; }

// The metrics as (metric, emotion, value), shared by the CSV and JSON reports.
std::vector<std::tuple<std::string, std::string, double>> Metrics(const EvalReport& r) {
  std::vector<std::tuple<std::string, std::string, double>> m = {
      {"samples", "", static_cast<double>(r.samples)},     {"subjects", "", static_cast<double>(r.subjects)},
      {"skipped", "", static_cast<double>(r.skipped)},     {"failed", "", static_cast<double>(r.failed)},
      {"repeats", "", static_cast<double>(r.repeats)},     {"folds", "", static_cast<double>(r.folds)},
      {"accuracy", "", r.accuracy},                        {"accuracy_ci_low", "", r.interval.low},
      {"accuracy_ci_high", "", r.interval.high},           {"fold_accuracy_mean", "", r.fold_mean},
      {"fold_accuracy_sd", "", r.fold_sd},                 {"repeat_accuracy_mean", "", r.repeat_mean},
      {"repeat_accuracy_sd", "", r.repeat_sd},             {"macro_f1", "", r.confusion.MacroF1()},
  };
  for (Emotion e : r.classes) {
    const std::string name(Name(e));
    m.emplace_back("precision", name, r.confusion.Precision(e));
    m.emplace_back("recall", name, r.confusion.Recall(e));
    m.emplace_back("f1", name, r.confusion.F1(e));
    for (Emotion p : r.classes) m.emplace_back("confusion:" + std::string(Name(p)), name, r.confusion.counts()(static_cast<int>(e), static_cast<int>(p)));
  }
  return m;
}
}  // namespace

EvalReport Summarize(const EvalResult& result, const std::vector<FapRow>& rows, std::string method, std::size_t skipped, std::size_t failed,
                     std::uint64_t seed) {
  EvalReport r;
  r.method = std::move(method);
  r.samples = rows.size();
  std::set<std::string> subjects;
  for (const auto& row : rows) subjects.insert(row.subject);
  r.subjects = subjects.size();
  r.skipped = skipped;
  r.failed = failed;
  r.repeats = result.repeats;
  r.folds = result.folds_per_repeat;
  r.seed = seed;
  r.confusion = result.confusion;
  r.accuracy = result.confusion.Accuracy();
  const double n = result.confusion.total() / std::max(1, result.repeats);
  r.interval = WilsonInterval(r.accuracy * n, n);
  std::tie(r.fold_mean, r.fold_sd) = MeanSd(result.fold_accuracies);
  std::tie(r.repeat_mean, r.repeat_sd) = MeanSd(result.repeat_accuracies);
  for (const auto& info : Emotions()) {
    if (r.confusion.Occurs(info.emotion)) r.classes.push_back(info.emotion);
  }
  r.notes = result.notes;
  return r;
}

std::string FormatTextReport(const EvalReport& r) {
  std::string out = "fapbayes evaluate: " + r.method + "\n";
  out += "samples " + std::to_string(r.samples) + ", subjects " + std::to_string(r.subjects) + ", skipped inputs " + std::to_string(r.skipped) +
         ", failed inputs " + std::to_string(r.failed) + "\n";
  if (r.folds > 0) out += "folds " + std::to_string(r.folds) + ", repeats " + std::to_string(r.repeats) + ", seed " + std::to_string(r.seed) + "\n";
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  out += "\naccuracy " + Fixed(r.accuracy) + "  (95% Wilson interval [" + Fixed(r.interval.low) + ", " + Fixed(r.interval.high) + "])\n";
  if (r.folds > 0) out += "per fold   " + Fixed(r.fold_mean) + " +- " + Fixed(r.fold_sd) + " (mean +- sd)\n";
  if (r.repeats > 1) out += "per repeat " + Fixed(r.repeat_mean) + " +- " + Fixed(r.repeat_sd) + " (mean +- sd)\n";
  out += "macro-F1 " + Fixed(r.confusion.MacroF1()) + "\n";
  const auto table = [&](bool normalised) {
    const auto m = normalised ? r.confusion.RowNormalised() : r.confusion.counts();
    std::string t = std::string(normalised ? "\nconfusion (row-normalised)" : "\nconfusion (counts; rows true, columns predicted)") + "\n" + Pad("", 10);
    for (Emotion p : r.classes) t += PadLeft(std::string(Name(p)), 9);
    t += "\n";
    for (Emotion e : r.classes) {
      t += Pad(std::string(Name(e)), 10);
      for (Emotion p : r.classes) {
        const double v = m(static_cast<int>(e), static_cast<int>(p));
        t += PadLeft(normalised ? Fixed(v, 3) : Fixed(v, 0), 9);
      }
      t += "\n";
    }
    return t;
  };
  out += table(false) + table(true);
  out += "\n" + Pad("class", 10) + PadLeft("precision", 10) + PadLeft("recall", 10) + PadLeft("F1", 10) + PadLeft("support", 10) + "\n";
  for (Emotion e : r.classes) {
    out += Pad(std::string(Name(e)), 10) + PadLeft(Fixed(r.confusion.Precision(e)), 10) + PadLeft(Fixed(r.confusion.Recall(e)), 10) +
           PadLeft(Fixed(r.confusion.F1(e)), 10) + PadLeft(Fixed(r.confusion.counts().row(static_cast<int>(e)).sum(), 0), 10) + "\n";
  }
  return out;
}

std::string FormatJsonReport(const EvalReport& r, const EvalResult& result, const std::vector<FapRow>& rows) {
  nlohmann::json j;
  j["method"] = r.method;
  j["seed"] = r.seed;
  j["notes"] = r.notes;
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, emotion, value] : Metrics(r)) {
    if (emotion.empty()) {
      metrics[name] = value;
    } else {
      metrics["per_class"][emotion][name] = value;
    }
  }
  j["metrics"] = metrics;
  std::vector<std::string> classes;
  for (Emotion e : r.classes) classes.emplace_back(Name(e));
  j["classes"] = classes;
  nlohmann::json predictions = nlohmann::json::array();
  for (const auto& p : result.predictions) {
    const FapRow& row = rows[p.row];
    nlohmann::json posterior;
    for (const auto& info : Emotions()) posterior[std::string(info.name)] = p.prediction.posterior[static_cast<std::size_t>(info.emotion)];
    predictions.push_back({{"id", row.id}, {"subject", row.subject}, {"repeat", p.repeat + 1}, {"fold", p.fold + 1},
                           {"true", Name(*row.emotion)}, {"predicted", Name(p.prediction.emotion)},
                           {"intensity", Name(p.prediction.intensity)}, {"posterior", posterior}});
  }
  j["predictions"] = predictions;
  return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string FormatCsvReport(const EvalReport& r, const EvalResult& result, const std::vector<FapRow>& rows) {
  std::string out = "record,metric,emotion,value,repeat,fold,id,subject,true,predicted,intensity";
  for (const auto& info : Emotions()) out += ",p_" + std::string(info.name);
  out += "\n";
  const std::string empty_prediction(static_cast<std::size_t>(7 + kNumEmotions), ',');
  for (const auto& [name, emotion, value] : Metrics(r)) out += "metric," + name + "," + emotion + "," + FormatNumber(value) + empty_prediction + "\n";
  for (const auto& p : result.predictions) {
    const FapRow& row = rows[p.row];
    out += "prediction,,,," + std::to_string(p.repeat + 1) + "," + std::to_string(p.fold + 1) + "," + CsvField(row.id) + "," + CsvField(row.subject) + "," +
           std::string(Name(*row.emotion)) + "," + std::string(Name(p.prediction.emotion)) + "," + std::string(Name(p.prediction.intensity));
    for (double v : p.prediction.posterior) out += "," + FormatNumber(v);
    out += "\n";
  }
  return out;
}

HeatMap ConfusionHeatMap(const EvalReport& r) {
  HeatMap map;
  map.title = "Confusion matrix, accuracy " + Fixed(r.accuracy, 3) + " (" + std::to_string(r.samples) + " samples, " + std::to_string(r.subjects) + " subjects)";
  map.row_label = "true emotion";
  map.column_label = "predicted emotion (colour: share of the row; number: count)";
  const auto norm = r.confusion.RowNormalised();
  const int n = static_cast<int>(r.classes.size());
  map.values.resize(n, n);
  map.annotations.resize(n, n);
  for (int i = 0; i < n; ++i) {
    map.rows.emplace_back(Name(r.classes[static_cast<std::size_t>(i)]));
    map.columns.emplace_back(Name(r.classes[static_cast<std::size_t>(i)]));
    for (int k = 0; k < n; ++k) {
      const int a = static_cast<int>(r.classes[static_cast<std::size_t>(i)]), b = static_cast<int>(r.classes[static_cast<std::size_t>(k)]);
      map.values(i, k) = norm(a, b);
      map.annotations(i, k) = r.confusion.counts()(a, b);
    }
  }
  return map;
}

}  // namespace fapbayes
