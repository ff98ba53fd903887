#include "model/import.hpp"

#include <cmath>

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
  if (!intensity || *intensity == Intensity::kUnknown) Fail(at, "expected an intensity (mild, strong), found " + Quote(i));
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

}  // namespace fapbayes
