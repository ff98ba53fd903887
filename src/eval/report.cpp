#include "eval/report.hpp"

#include "core/version.hpp"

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
      {"log_loss", "", r.calibration.log_loss},            {"brier", "", r.calibration.brier},
      {"ece", "", r.calibration.ece},
  };
  for (const auto& [i, c] : r.calibration_by_intensity) {
    const std::string suffix = ":" + std::string(Name(i));
    m.emplace_back("log_loss" + suffix, "", c.log_loss);
    m.emplace_back("brier" + suffix, "", c.brier);
    m.emplace_back("ece" + suffix, "", c.ece);
  }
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

EvalReport Summarize(const EvalResult& result, const std::vector<FapRow>& rows, std::string method, const ClassifierOptions& options,
                     std::size_t skipped, std::size_t failed, std::uint64_t seed) {
  EvalReport r;
  r.method = std::move(method);
  r.covariance = result.covariance;
  r.classifier = result.classifier + "; " + (options.variance == VarianceEstimate::kMaximumLikelihood ? "maximum-likelihood" : "sample") +
                 " variances, " + (options.trained_priors ? "trained" : "uniform") + " priors";
  std::vector<Emotion> truth;
  std::vector<const Prediction*> predictions;
  std::map<Intensity, std::pair<std::vector<Emotion>, std::vector<const Prediction*>>> by_intensity;
  for (const auto& p : result.predictions) {
    const FapRow& row = rows[p.row];
    truth.push_back(*row.emotion);
    predictions.push_back(&p.prediction);
    if (row.intensity != Intensity::kUnknown) {
      by_intensity[row.intensity].first.push_back(*row.emotion);
      by_intensity[row.intensity].second.push_back(&p.prediction);
    }
  }
  r.calibration = Calibrate(truth, predictions);
  if (by_intensity.size() == 2) {
    for (const auto& [i, data] : by_intensity) r.calibration_by_intensity[i] = Calibrate(data.first, data.second);
  }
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
  out += "classifier: " + r.classifier + "\n";
  out += "software: fapbayes " + std::string(Version()) + "\n";
  out += "samples " + std::to_string(r.samples) + ", subjects " + std::to_string(r.subjects) + ", skipped inputs " + std::to_string(r.skipped) +
         ", failed inputs " + std::to_string(r.failed) + "\n";
  if (r.folds > 0) out += "folds " + std::to_string(r.folds) + ", repeats " + std::to_string(r.repeats) + ", seed " + std::to_string(r.seed) + "\n";
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  out += "\naccuracy " + Fixed(r.accuracy) + "  (95% Wilson interval [" + Fixed(r.interval.low) + ", " + Fixed(r.interval.high) + "])\n";
  if (r.folds > 0) out += "per fold   " + Fixed(r.fold_mean) + " +- " + Fixed(r.fold_sd) + " (mean +- sd)\n";
  if (r.repeats > 1) out += "per repeat " + Fixed(r.repeat_mean) + " +- " + Fixed(r.repeat_sd) + " (mean +- sd)\n";
  out += "macro-F1 " + Fixed(r.confusion.MacroF1()) + "\n";
  const auto calibration = [](const Calibration& c) {
    return "log-loss " + Fixed(c.log_loss) + ", Brier " + Fixed(c.brier) + ", ECE " + Fixed(c.ece) + " (" + std::to_string(c.samples) + " predictions)";
  };
  out += "calibration: " + calibration(r.calibration) + "\n";
  for (const auto& [i, c] : r.calibration_by_intensity) out += "  " + std::string(Name(i)) + ": " + calibration(c) + "\n";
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

namespace {
// The report's numbers (its predictions: WritePredictions).
nlohmann::json JsonReport(const EvalReport& r) {
  nlohmann::json j;
  j["method"] = r.method;
  j["software"] = "fapbayes " + std::string(Version());
  j["classifier"] = r.classifier;
  j["covariance"] = Name(r.covariance);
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
  return j;
}

constexpr nlohmann::json::error_handler_t kReplace = nlohmann::json::error_handler_t::replace;

// The predictions of a report as a JSON array, one object per line (written
// as they are formatted: an array of a million predictions is never held).
void WritePredictions(std::ostream& out, const EvalResult& result, const std::vector<FapRow>& rows, const std::string& indent) {
  out << "[";
  bool first = true;
  for (const auto& p : result.predictions) {
    const FapRow& row = rows[p.row];
    nlohmann::json posterior;
    for (Emotion e : PosteriorColumns(result.with_neutral)) posterior[std::string(Name(e))] = p.prediction.posterior[static_cast<std::size_t>(e)];
    const nlohmann::json one = {{"id", row.id}, {"subject", row.subject}, {"repeat", p.repeat + 1}, {"fold", p.fold + 1},
                                {"true", Name(*row.emotion)}, {"predicted", Name(p.prediction.emotion)},
                                {"intensity", Name(p.prediction.intensity)}, {"reference", Name(row.reference)}, {"posterior", posterior}};
    out << (first ? "\n" : ",\n") << indent << " " << one.dump(-1, ' ', false, kReplace);
    first = false;
  }
  out << (first ? "]" : "\n" + indent + "]");
}

// A placeholder for report k's predictions in the dumped tree (control characters never occur in a dumped key or value otherwise).
std::string Placeholder(std::size_t k) { return "\x01predictions " + std::to_string(k); }
}  // namespace

void WriteJsonReport(std::ostream& out, const std::vector<EvalReport>& reports, const std::vector<EvalResult>& results, const std::vector<FapRow>& rows,
                     const std::vector<Comparison>& comparisons) {
  nlohmann::json j;
  if (reports.size() == 1) {
    j = JsonReport(reports[0]);
    j["predictions"] = Placeholder(0);
  } else {
    j["evaluations"] = nlohmann::json::array();
    for (std::size_t k = 0; k < reports.size(); ++k) {
      j["evaluations"].push_back(JsonReport(reports[k]));
      j["evaluations"].back()["predictions"] = Placeholder(k);
    }
    j["comparisons"] = nlohmann::json::array();
    for (const auto& c : comparisons) {
      j["comparisons"].push_back({{"first", Name(c.first)}, {"second", Name(c.second)}, {"accuracy_first", c.accuracy_first},
                                  {"accuracy_second", c.accuracy_second}, {"right_only_first", c.test.only_first},
                                  {"right_only_second", c.test.only_second}, {"mcnemar_exact_p", c.test.p_value}});
    }
  }
  // The tree without its predictions, dumped; each placeholder (a quoted "\u0001predictions k") is where report k's predictions stream in.
  const std::string text = j.dump(1, ' ', false, kReplace);
  std::size_t at = 0;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const std::string quoted = "\"\\u0001predictions " + std::to_string(k) + "\"";
    const std::size_t found = text.find(quoted, at);
    const std::size_t line = text.rfind('\n', found) + 1;
    out.write(text.data() + at, static_cast<std::streamsize>(found - at));
    WritePredictions(out, results[k], rows, text.substr(line, text.find_first_not_of(' ', line) - line));
    at = found + quoted.size();
  }
  out.write(text.data() + at, static_cast<std::streamsize>(text.size() - at));
  out << "\n";
}

void WriteCsvReport(std::ostream& out, const std::vector<EvalReport>& reports, const std::vector<EvalResult>& results, const std::vector<FapRow>& rows,
                    const std::vector<Comparison>& comparisons) {
  out << "record,metric,emotion,value,repeat,fold,id,subject,true,predicted,intensity,reference";
  bool with_neutral = false;
  for (const auto& result : results) with_neutral = with_neutral || result.with_neutral;
  const std::vector<Emotion> columns = PosteriorColumns(with_neutral);
  for (Emotion e : columns) out << ",p_" << Name(e);
  out << ",covariance\n";
  const std::string empty_prediction(8 + columns.size(), ',');
  out << "info,software,," + CsvField("fapbayes " + std::string(Version())) + empty_prediction + ",\n";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const EvalReport& r = reports[k];
    const std::string covariance(Name(r.covariance));
    for (const auto& [name, emotion, value] : Metrics(r)) {
      out << "metric," + name + "," + emotion + "," + FormatNumber(value) + empty_prediction + "," + covariance + "\n";
    }
    for (const auto& p : results[k].predictions) {
      const FapRow& row = rows[p.row];
      out << "prediction,,,," << p.repeat + 1 << "," << p.fold + 1 << "," << CsvField(row.id) << "," << CsvField(row.subject) << "," << Name(*row.emotion)
          << "," << Name(p.prediction.emotion) << "," << Name(p.prediction.intensity) << "," << Name(row.reference);
      for (Emotion e : columns) out << "," << FormatNumber(p.prediction.posterior[static_cast<std::size_t>(e)]);
      out << "," + covariance + "\n";
    }
  }
  for (const auto& c : comparisons) {
    out << "comparison,mcnemar_exact_p,," + FormatNumber(c.test.p_value) + empty_prediction + "," + std::string(Name(c.first)) + " vs " +
           std::string(Name(c.second)) + "\n";
  }
}

HeatMap ConfusionHeatMap(const EvalReport& r) {
  HeatMap map;
  map.title = "Confusion matrix, " + std::string(Name(r.covariance)) + " covariance: accuracy " + Fixed(r.accuracy, 3);
  map.subtitle = r.method + "; " +
                 (r.repeats > 1 ? std::to_string(static_cast<long long>(r.confusion.total())) + " predictions (" + std::to_string(r.repeats) + " repeats x " +
                                      std::to_string(r.samples) + " samples)"
                                : std::to_string(static_cast<long long>(r.confusion.total())) + " predictions") +
                 ", " + std::to_string(r.subjects) + " subjects";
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

ReliabilityPlot CalibrationPlot(const std::vector<EvalReport>& reports) {
  ReliabilityPlot plot;
  plot.title = "Reliability of the top posterior (" + std::to_string(kCalibrationBins) + " equal-width bins)";
  if (!reports.empty()) plot.subtitle = reports.front().method;
  const auto panel = [](const std::string& title, const Calibration& c) {
    ReliabilityPanel p;
    p.title = title + ": ECE " + Fixed(c.ece, 3) + ", log-loss " + Fixed(c.log_loss, 3);
    p.accuracy.assign(c.bin_accuracy.begin(), c.bin_accuracy.end());
    p.confidence.assign(c.bin_confidence.begin(), c.bin_confidence.end());
    p.count.assign(c.bin_count.begin(), c.bin_count.end());
    return p;
  };
  for (const EvalReport& r : reports) {
    const std::string name(Name(r.covariance));
    plot.panels.push_back(panel(name + ", all", r.calibration));
    for (const auto& [i, c] : r.calibration_by_intensity) plot.panels.push_back(panel(name + ", " + std::string(Name(i)), c));
  }
  return plot;
}

Comparison Compare(const EvalReport& a, const EvalResult& ra, const EvalReport& b, const EvalResult& rb, const std::vector<FapRow>& rows) {
  Comparison c{a.covariance, b.covariance, a.accuracy, b.accuracy, {}};
  // Paired on (repeat, row): the same sample tested in the same repeat by both.
  std::map<std::pair<int, std::size_t>, Emotion> second_prediction;
  for (const auto& p : rb.predictions) second_prediction[{p.repeat, p.row}] = p.prediction.emotion;
  std::vector<bool> first, second;
  for (const auto& p : ra.predictions) {
    const auto it = second_prediction.find({p.repeat, p.row});
    if (it == second_prediction.end()) continue;
    const Emotion truth = *rows[p.row].emotion;
    first.push_back(p.prediction.emotion == truth);
    second.push_back(it->second == truth);
  }
  c.test = McNemarExact(first, second);
  return c;
}

std::string FormatComparisons(const std::vector<Comparison>& comparisons) {
  std::string out;
  for (const auto& c : comparisons) {
    out += "\ncomparison: " + std::string(Name(c.first)) + " accuracy " + Fixed(c.accuracy_first) + ", " + std::string(Name(c.second)) +
           " accuracy " + Fixed(c.accuracy_second) + "; on the same test predictions " + std::to_string(c.test.only_first) + " right only with " +
           std::string(Name(c.first)) + ", " + std::to_string(c.test.only_second) + " right only with " + std::string(Name(c.second)) +
           "; McNemar's exact test p = " + Significant(c.test.p_value, 4) + "\n";
  }
  return out;
}

}  // namespace fapbayes
