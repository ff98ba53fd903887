// Classifying FAP rows (measured or read from a FAP table) in one batch: the
// one path that `classify` and the evaluations share.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "classify/classifier.hpp"
#include "measure/fap_source.hpp"
#include "measure/fap_table.hpp"
#include "measure/measure.hpp"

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

// Faces without a neutral frame (e.g. detected in a photograph), each
// measured against `mean_face` (MeanFaceReference) and classified with
// gender and intensity unknown; `columns` picks the model's FAP columns
// out of the measurement's. Face k is named "<where> face <k + 1>" in
// errors; a face that cannot be measured or classified carries the reason.
RowPredictions ClassifyFaces(const Classifier& classifier, const std::vector<LandmarkSet>& faces, const LandmarkSet& mean_face,
                             const MeasureOptions& measurement, const ColumnSelection& columns, const std::string& where);

}  // namespace fapbayes
