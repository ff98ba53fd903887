// Classifying FAP rows (measured or read from a FAP table) in one batch: the
// one path that `classify` and the evaluations share.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "classify/classifier.hpp"
#include "measure/fap_source.hpp"
#include "measure/fap_table.hpp"

namespace fapbayes {

// Classifies rows[indices[k]] (every row when indices is null) with their
// genders and intensities; `columns` picks the model's FAP columns out of
// the rows' (null: the rows have the model's columns). Result k is for
// the k-th row classified; a row that could not be classified carries the reason.
// A row measured against another reference than the classifier's model
// (own-neutral vs mean-neutral) fails, naming both.
RowPredictions ClassifyFapRows(const Classifier& classifier, const std::vector<FapRow>& rows, const std::vector<std::size_t>* indices,
                               const ColumnSelection* columns);

// Rows of both references: each classified with the classifier of its
// reference (`columns` for that model); a row whose reference has none
// fails, naming the models there are (`names`) and the row's reference.
RowPredictions ClassifyByReference(const std::map<Reference, std::unique_ptr<Classifier>>& classifiers, const std::map<Reference, std::string>& names,
                                   const std::map<Reference, ColumnSelection>& columns, const std::vector<FapRow>& rows);

}  // namespace fapbayes
