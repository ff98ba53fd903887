#include "eval/classify_rows.hpp"

namespace fapbayes {

RowPredictions ClassifyFapRows(const Classifier& classifier, const std::vector<FapRow>& rows, const std::vector<std::size_t>* indices,
                               const ColumnSelection* columns) {
  const std::size_t n = indices ? indices->size() : rows.size();
  const auto row_of = [&](std::size_t k) -> const FapRow& { return rows[indices ? (*indices)[k] : k]; };
  std::vector<Eigen::VectorXd> selected;
  if (columns && !columns->identity()) {
    selected.reserve(n);
    for (std::size_t k = 0; k < n; ++k) selected.push_back(columns->Select(row_of(k).values));
  }
  std::vector<ClassifierInput> samples;
  samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const FapRow& row = row_of(k);
    samples.push_back({selected.empty() ? &row.values : &selected[k], row.gender, row.intensity});
  }
  return ClassifyMany(classifier, samples);
}

}  // namespace fapbayes
