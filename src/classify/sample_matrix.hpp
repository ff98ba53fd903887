// The samples a batch classifies: one row per sample, one column per model
// FAP (FAPU; NaN = unavailable), in any memory layout. A column-major
// Eigen::MatrixXd binds to it as it is, and so does a row-major (C-order)
// numpy array: the batch kernels read the samples where they are, copying
// only a tile of 8 rows at a time into cache when rows are not contiguous
// in a column.
#pragma once

#include <Eigen/Core>

namespace fapbayes {

using SampleMatrix = Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

}  // namespace fapbayes
