// Classifying FAP rows (measured or read from a FAP table) in one batch: the
// one path that `classify` and the evaluations share.
#pragma once

#include <vector>

#include "classify/classifier.hpp"
#include "measure/fap_source.hpp"
#include "measure/fap_table.hpp"

namespace fapbayes {

// Classifies rows[indices[k]] (every row when indices is null) with their
// genders and intensities; `columns` picks the model's FAP columns out of
// the rows' (null: the rows have the model's columns). Result k is for
// the k-th row classified; a row that could not be classified carries the reason.
RowPredictions ClassifyFapRows(const Classifier& classifier, const std::vector<FapRow>& rows, const std::vector<std::size_t>* indices,
                               const ColumnSelection* columns);

}  // namespace fapbayes
