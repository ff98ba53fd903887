// The batch kernels: per-FAP quadratic (naive Bayes) or linear (shared
// covariance, labels only) scores of 8 rows at a time for up to seven class
// slots, straight from a column-major matrix. Internal to classify/; no
// state, safe on any thread.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "classify/sample_matrix.hpp"
#include "core/labels.hpp"

namespace fapbayes::nb_kernel {

// Class slots of the kernel (a model has at most seven classes: the six and neutral).
inline constexpr Eigen::Index kMaxClasses = kNumEmotions;
// Rows scored together: eight doubles, two AVX registers, per class slot.
inline constexpr Eigen::Index kLanes = 8;
// Rows per tile: the tile's share of X (rows x FAPs doubles) stays near 128 KiB.
inline Eigen::Index TileRows(Eigen::Index faps) {
  return std::max<Eigen::Index>(kLanes, 16384 / std::max<Eigen::Index>(faps, 1) / kLanes * kLanes);
}

// The kLanes rows of X from row n0 as the kernels read them: a pointer into
// X (leading dimension X.outerStride()) when X's columns are contiguous, or
// for the last, shorter group (lanes < kLanes) and for row-major X, a copy
// (padded with zeros) in `pad`, leading dimension kLanes.
const double* Lanes(const SampleMatrix& X, Eigen::Index n0, Eigen::Index lanes, std::vector<double>& pad, Eigen::Index& ld);

// acc[c][n] += sum_f x_nf * (lin_cf + x_nf * quad_cf) for kLanes rows of a
// column-major block x (leading dimension ld, F columns), with
// coef[f * 2 * kMaxClasses + c] = quad_cf and [... + kMaxClasses + c] = lin_cf;
// bad[n] turns NaN when a value of row n is NaN or infinite (x * 0 is NaN exactly then).
void ScoreLanes(const double* x, Eigen::Index ld, Eigen::Index F, const double* coef, double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]);
// The linear part only: acc[c][n] += sum_f x_nf * w[f * kMaxClasses + c]
// for the first `classes` slots at least (linear discriminants of the
// shared-covariance model; slots past them may be left as they were); bad as above.
void ScoreLinearLanes(const double* x, Eigen::Index ld, Eigen::Index F, Eigen::Index classes, const double* w, double (&acc)[kMaxClasses][kLanes],
                      double (&bad)[kLanes]);

// The same scores straight from row-major samples (a C-order numpy array):
// `rows` (at most kLanes) rows from x, row r at x + r * row_step, FAPs
// contiguous; w8[f * kRowSlots + c] = w_fc with slot 7 zero;
// acc[c][n] += the score for the first `classes` slots (slots past them
// may be left as they were). No NaN detector: bad[n] turns NaN when a
// score of row n ends non-finite (a NaN or an infinite value, or a
// non-finite start, makes it so; the caller then scores the row exactly).
inline constexpr Eigen::Index kRowSlots = 8;
void ScoreLinearRows(const double* x, Eigen::Index row_step, Eigen::Index F, Eigen::Index rows, Eigen::Index classes, const double* w8,
                     double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]);

}  // namespace fapbayes::nb_kernel
