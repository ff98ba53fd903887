// Writing predictions: one row per sample with its id, true emotion (empty
// when unknown), predicted emotion and intensity, the reference its FAPs
// were measured against, and the posterior of each of the six emotions
// (and of neutral, for classifiers that have it: PosteriorColumns).
// Formats: an aligned text table, CSV, JSON Lines.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "classify/classifier.hpp"

namespace fapbayes {

enum class PredictionFormat { kTable, kCsv, kJsonl };
PredictionFormat ParsePredictionFormat(const std::string& name);  // table, csv, jsonl

// Posteriors (and detector scores) in CSV and JSON Lines have `precision`
// significant digits (default 6: a posterior is not known to 17); 0 writes
// the shortest text that reads back as the same double. The table shows 3
// decimals, aligned, and is written by Close.
class PredictionWriter {
 public:
  // `with_neutral`: a p_neutral column after the six.
  PredictionWriter(std::ostream& out, PredictionFormat format, bool with_neutral, int precision = 6);
  void Write(std::string_view id, std::optional<Emotion> truth, Reference reference, const Prediction& p);
  // Many rows at once, the same text as Write row by row: CSV and JSON
  // Lines rows are formatted on `threads` threads (0 = every core) and
  // written in their order.
  struct Row {
    std::string_view id;
    std::optional<Emotion> truth;
    Reference reference = Reference::kOwnNeutral;
    const Prediction* prediction = nullptr;
  };
  void WriteRows(const std::vector<Row>& rows, int threads);

  // Faces found in photographs instead of samples: one row per face with the
  // image, the face's index in it (1 = largest), its box (pixels) and the
  // detector's score instead of id and true emotion. Call before any Write.
  void StartFaces();
  struct Face {
    std::string image;
    int index = 0;
    double left = 0, top = 0, width = 0, height = 0, score = 0;
  };
  void WriteFace(const Face& face, Reference reference, const Prediction& p);
  // Writes the header when no row was written (an output of no rows still
  // has its columns), and the table, which is held until here so that its
  // columns are aligned (two spaces between columns, none at the ends of
  // lines; a legend line when a wrong prediction is marked with *).
  void Close();

 private:
  void AppendNumber(std::string& line, double v) const;
  void Header(const std::vector<std::pair<std::string, std::size_t>>& keys);
  // StartLine: the header before the first row, line_ emptied. AppendRow:
  // the whole CSV or JSON line of a sample, newline included, appended to
  // `line`; AppendRest: its part after the key fields (predicted emotion,
  // intensity, reference, posteriors). Finish: a row whose key fields are
  // given as text (faces), or a table row held until Close.
  void StartLine();
  void AppendRow(std::string& line, std::string_view id, std::optional<Emotion> truth, Reference reference, const Prediction& p) const;
  void AppendRest(std::string& line, Reference reference, const Prediction& p) const;
  void Finish(const std::vector<std::pair<std::string, std::size_t>>& keys, bool wrong, Reference reference, const Prediction& p);
  std::ostream& out_;
  PredictionFormat format_;
  int precision_;
  std::vector<Emotion> columns_;
  std::string header_;  // written before the first row (or by Close for an empty output)
  std::vector<std::vector<std::string>> table_;  // the table's header and rows
  bool any_wrong_ = false;
  std::string line_;                // reused for every row
  std::vector<std::string> parts_;  // WriteRows' text of each thread, reused
};

}  // namespace fapbayes
