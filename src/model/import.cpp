#include "model/import.hpp"

#include <cmath>
#include <map>

#include <Eigen/Core>

#include "core/error.hpp"
#include "core/text.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {
struct Labels {
  Emotion emotion;
  CellGender gender;
  Intensity intensity;
};

Labels ParseLabels(const std::string& e, const std::string& g, const std::string& i, const Location& at) {
  const auto emotion = ParseEmotion(e);
  if (!emotion) Fail(at, "expected an emotion (" + EmotionNameList() + "), found " + Quote(e));
  const auto gender = ParseCellGender(g);
  if (!gender) Fail(at, "expected a gender (female, male, mixt), found " + Quote(g));
  const auto intensity = ParseIntensity(i);
  if (*emotion == Emotion::kNeutral) {
    if (intensity != Intensity::kNone) Fail(at, "expected the intensity none for the neutral class, found " + Quote(i));
  } else if (!intensity || *intensity == Intensity::kUnknown || *intensity == Intensity::kNone) {
    Fail(at, "expected an intensity (mild, strong), found " + Quote(i));
  }
  return {*emotion, *gender, *intensity};
}

double Sd(const std::string& text, const Location& at) {
  const double sd = ParseDouble(text, at, "a standard deviation");
  if (!(sd > 0)) Fail(at, "expected a standard deviation > 0, found " + Quote(text));
  return sd;
}
}  // namespace

Model ImportStatisticsCsv(const std::string& path, const Provenance& provenance) {
  const std::string text = ReadTextFile(path);
  const auto lines = SplitLines(text);
  Model model(Table1Faps());
  model.provenance = provenance;
  const auto header = SplitCsvLine(lines.front(), {path, 1});
  const bool ckplus = header == std::vector<std::string>{"emotion", "intensity", "gender", "fap", "name", "unit", "n", "mean", "sd"};
  const bool paper = header == std::vector<std::string>{"row", "faps", "emotion", "gender", "intensity", "mean", "sd"};
  if (!ckplus && !paper) {
    Fail({path, 1}, "expected the header emotion,intensity,gender,fap,name,unit,n,mean,sd or row,faps,emotion,gender,intensity,mean,sd, found " +
                        Quote(lines.front(), 80));
  }
  int rows = 0;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    const Location at{path, r + 1};
    const auto f = SplitCsvLine(lines[r], at);
    if (f.size() != header.size()) Fail(at, "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()));
    std::vector<int> faps;
    FapStats stats;
    Labels labels{};
    if (ckplus) {
      labels = ParseLabels(f[0], f[2], f[1], at);
      const long long number = ParseInteger(f[3], at, "a FAP number");
      if (number < 1 || number > kNumFaps) Fail(at, "expected a FAP number 1-68, found " + Quote(f[3]));
      const FapInfo& fap = Fap(static_cast<int>(number));
      if (f[4] != fap.name) Fail(at, "FAP " + f[3] + " is " + std::string(fap.name) + ", found the name " + Quote(f[4]));
      if (f[5] != Name(fap.unit)) Fail(at, "FAP " + f[3] + " is measured in " + std::string(Name(fap.unit)) + ", found the unit " + Quote(f[5]));
      const double n = ParseDouble(f[6], at, "a sample count");
      if (n < 0 || n != std::floor(n)) Fail(at, "expected a whole sample count >= 0, found " + Quote(f[6]));
      stats = FapStats::FromMeanSd(n, ParseDouble(f[7], at, "a mean"), Sd(f[8], at));
      faps.push_back(fap.number);
      model.SetCount(labels.emotion, labels.intensity, std::max(n, model.counts().count({labels.emotion, labels.intensity})
                                                                      ? model.counts().at({labels.emotion, labels.intensity}) : 0.0));
    } else {
      labels = ParseLabels(f[2], f[3], f[4], at);
      for (auto token : SplitWhitespace(f[1])) {
        const long long number = ParseInteger(token, at, "a FAP number");
        if (number < 1 || number > kNumFaps) Fail(at, "expected FAP numbers 1-68, found " + Quote(token));
        faps.push_back(static_cast<int>(number));
      }
      if (faps.empty()) Fail(at, "expected FAP numbers in the faps column, found none");
      stats = FapStats::FromMeanSd(0, ParseDouble(f[5], at, "a mean"), Sd(f[6], at));
    }
    const CellKey key{labels.emotion, labels.gender, labels.intensity};
    for (int fap : faps) {
      const int column = model.Column(fap);
      if (column < 0) Fail(at, "FAP " + std::to_string(fap) + " is not one of the 33 FAPs of Table 1");
      const Model::Cell* cell = model.FindCell(key);
      if (cell && (*cell)[static_cast<std::size_t>(column)]) Fail(at, "statistics for " + ToString(key) + " " + FapColumnName(fap) + " given twice");
      model.SetStats(key, column, stats);
    }
    ++rows;
  }
  if (rows == 0) throw InputError(path, "expected statistics rows after the header, found none");
  return model;
}

namespace {

// cells.csv of a ckplus-2 folder: the rows of `reference` as the model's statistics and counts.
void ReadCkplus2Cells(const std::string& cells_path, const std::string& reference, Model& model) {
  const std::string text = ReadTextFile(cells_path);
  const auto lines = SplitLines(text);
  const std::vector<std::string> expected{"reference", "emotion", "intensity", "gender", "fap", "name", "unit", "n", "mean", "sd"};
  if (lines.empty() || SplitCsvLine(lines.front(), {cells_path, 1}) != expected) {
    Fail({cells_path, 1}, "expected the header reference,emotion,intensity,gender,fap,name,unit,n,mean,sd, found " + Quote(lines.empty() ? "" : lines.front(), 80));
  }
  for (std::size_t r = 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    const Location at{cells_path, r + 1};
    const auto f = SplitCsvLine(lines[r], at);
    if (f.size() != expected.size()) Fail(at, "expected " + std::to_string(expected.size()) + " fields, found " + std::to_string(f.size()));
    if (f[0] != reference) continue;
    const Labels labels = ParseLabels(f[1], f[3], f[2], at);
    const long long number = ParseInteger(f[4], at, "a FAP number");
    const int column = number >= 1 && number <= kNumFaps ? model.Column(static_cast<int>(number)) : -1;
    if (column < 0) Fail(at, "expected one of the 33 FAPs of Table 1, found " + Quote(f[4]));
    const FapInfo& fap = Fap(static_cast<int>(number));
    if (f[5] != fap.name) Fail(at, "FAP " + f[4] + " is " + std::string(fap.name) + ", found the name " + Quote(f[5]));
    if (f[6] != Name(fap.unit)) Fail(at, "FAP " + f[4] + " is measured in " + std::string(Name(fap.unit)) + ", found the unit " + Quote(f[6]));
    const double n = ParseDouble(f[7], at, "a sample count");
    if (n < 2 || n != std::floor(n)) Fail(at, "expected a whole sample count >= 2, found " + Quote(f[7]));
    const CellKey key{labels.emotion, labels.gender, labels.intensity};
    const Model::Cell* cell = model.FindCell(key);
    if (cell && (*cell)[static_cast<std::size_t>(column)]) Fail(at, "statistics for " + ToString(key) + " " + FapColumnName(fap.number) + " given twice");
    model.SetStats(key, column, FapStats::FromMeanSd(n, ParseDouble(f[8], at, "a mean"), Sd(f[9], at)));
    model.SetCount(labels.emotion, labels.intensity, n);
  }
}

// scatter.csv of a ckplus-2 folder: the upper triangles of `reference`'s cells (of those the model has), made symmetric.
std::map<CellKey, Eigen::MatrixXd> ReadCkplus2Scatters(const std::string& scatter_path, const std::string& reference, const Model& model) {
  std::map<CellKey, Eigen::MatrixXd> scatters;
  const std::string text = ReadTextFile(scatter_path);
  const auto lines = SplitLines(text);
  const std::vector<std::string> expected{"reference", "emotion", "intensity", "gender", "fap_i", "fap_j", "scatter"};
  if (lines.empty() || SplitCsvLine(lines.front(), {scatter_path, 1}) != expected) {
    Fail({scatter_path, 1}, "expected the header reference,emotion,intensity,gender,fap_i,fap_j,scatter, found " + Quote(lines.empty() ? "" : lines.front(), 80));
  }
  const auto F = static_cast<Eigen::Index>(model.num_faps());
  std::vector<std::string> f;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    const Location at{scatter_path, r + 1};
    SplitCsvLine(lines[r], at, f);
    if (f.size() != expected.size()) Fail(at, "expected " + std::to_string(expected.size()) + " fields, found " + std::to_string(f.size()));
    if (f[0] != reference) continue;
    const Labels labels = ParseLabels(f[1], f[3], f[2], at);
    const CellKey key{labels.emotion, labels.gender, labels.intensity};
    if (!model.FindCell(key)) Fail(at, "a scatter matrix for " + ToString(key) + ", which cells.csv does not have");
    const auto column = [&](const std::string& token) {
      const long long number = ParseInteger(token, at, "a FAP number");
      const int c = number >= 1 && number <= kNumFaps ? model.Column(static_cast<int>(number)) : -1;
      if (c < 0) Fail(at, "expected one of the 33 FAPs of Table 1, found " + Quote(token));
      return static_cast<Eigen::Index>(c);
    };
    const Eigen::Index i = column(f[4]), j = column(f[5]);
    if (i > j) Fail(at, "expected the upper triangle (fap_i before fap_j in FAP order), found " + f[4] + " after " + f[5]);
    auto it = scatters.find(key);
    if (it == scatters.end()) it = scatters.emplace(key, Eigen::MatrixXd::Constant(F, F, NAN)).first;
    if (!std::isnan(it->second(i, j))) Fail(at, "the scatter of " + ToString(key) + " at " + f[4] + "," + f[5] + " given twice");
    it->second(i, j) = it->second(j, i) = ParseDouble(f[6], at, "a scatter value");
  }
  return scatters;
}

}  // namespace

Model ImportCkplus2(const std::string& folder, const std::string& reference, const Provenance& provenance) {
  if (reference != "own-neutral" && reference != "mean-neutral") {
    throw InputError(folder, "expected the reference own-neutral or mean-neutral, found " + Quote(reference));
  }
  const std::string cells_path = folder + "/cells.csv", scatter_path = folder + "/scatter.csv";
  Model model(Table1Faps());
  model.provenance = provenance;
  model.provenance.reference = *ParseReference(reference);
  ReadCkplus2Cells(cells_path, reference, model);
  if (model.cells().empty()) throw InputError(cells_path, "no cells of the reference " + reference);
  const std::map<CellKey, Eigen::MatrixXd> scatters = ReadCkplus2Scatters(scatter_path, reference, model);
  for (const auto& [key, cell] : model.cells()) {
    const auto it = scatters.find(key);
    if (it == scatters.end()) throw InputError(scatter_path, "no scatter matrix for the cell " + ToString(key));
    if (it->second.hasNaN()) throw InputError(scatter_path, "the scatter matrix of " + ToString(key) + " lacks entries of its upper triangle");
    for (std::size_t c = 0; c < cell.size(); ++c) {
      if (!cell[c]) throw InputError(cells_path, "the cell " + ToString(key) + " lacks " + FapColumnName(model.faps()[c]));
      FapStats s = *cell[c];
      const double m2 = it->second(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c));
      const double sd = std::sqrt(m2 / (s.n - 1));
      if (!(std::abs(sd - s.sd) <= 1e-4 * s.sd + 1e-4)) {
        throw InputError(scatter_path, "the scatter diagonal of " + ToString(key) + " " + FapColumnName(model.faps()[c]) + " gives sd " + FormatNumber(sd) +
                                           ", cells.csv says " + FormatNumber(s.sd));
      }
      s.m2 = m2;
      s.sd = sd;
      model.SetStats(key, static_cast<int>(c), s);
    }
    model.SetScatter(key, it->second);
  }
  return model;
}

}  // namespace fapbayes
