// Training: statistics of measured FAPs per emotion x gender x intensity.
//
// Each labelled sample adds its FAP values to the cell of its emotion,
// gender and intensity, and to the mixt cell of its emotion and intensity
// (every sample whatever its gender; unknown gender counts only in mixt).
// Neutral samples go to the neutral class's cells, of intensity none,
// whatever intensity they are labelled with.
// Unavailable FAPs (NaN): see the scatter matrices below. Samples
// without an emotion or an intensity cannot be placed in a cell and are
// counted as unusable. Cells keep every count, even n = 1, so that models
// trained on disjoint data merge exactly; the classifier leaves out
// statistics with fewer than 2 samples (see classify/naive_bayes.hpp for
// the fallback).
//
// Scatter matrices: each cell also accumulates the scatter of its samples,
// in blocks of rows (a block's own mean and scatter, then Chan, Golub and
// LeVeque's pairwise merge into the running ones: no raw sums of squares).
// The policy for unavailable values, the same for the command line and
// Python: with scatter matrices (the default; the shared covariance needs
// them), a sample that lacks a FAP is left out of the model altogether
// (its cells' statistics, scatter and counts), counted by left_out() for
// the caller to report: a covariance must come from complete rows, and a
// cell's per-FAP statistics are those of its scatter matrix (the model
// format checks that its diagonal is their m2). Without scatter matrices
// (the diagonal covariance), every available value counts: an unavailable
// FAP is left out of that FAP's statistics only. Cells with a scatter
// matrix take their per-FAP mean and m2 from the same accumulation, so the
// diagonal is m2 exactly.
//
// Thread safety: one Trainer per thread; Finish is const.
#pragma once

#include <map>

#include <Eigen/Core>

#include "model/model.hpp"

namespace fapbayes {

class Trainer {
 public:
  // with_scatter = false: per-FAP statistics only (a model for the diagonal
  // covariance, trained faster).
  explicit Trainer(std::vector<int> faps, bool with_scatter = true) : faps_(std::move(faps)), with_scatter_(with_scatter) {}
  // values: one per FAP column (NaN = unavailable). Returns false (and adds
  // nothing) when the sample has no emotion, or is one of the six
  // emotions without a mild or strong intensity. A sample left out for an
  // unavailable value (see the header) returns true and counts in left_out().
  bool Add(std::optional<Emotion> emotion, Gender gender, Intensity intensity, const Eigen::VectorXd& values);
  // Samples in the model.
  std::size_t added() const { return added_; }
  // Labelled samples with at least one unavailable FAP; with scatter matrices, left out of the model.
  std::size_t incomplete() const { return incomplete_; }
  std::size_t left_out() const { return with_scatter_ ? incomplete_ : 0; }
  bool with_scatter() const { return with_scatter_; }
  Model Finish(Provenance provenance) const;

 private:
  // Per cell and FAP: count, and the sums of (x - shift) and (x - shift)^2
  // about a shift (the first value seen), which keeps the sums exact enough
  // (no cancellation) and needs no division per sample.
  struct Sums {
    Eigen::ArrayXd n, shift, s1, s2;
    bool every_shift = false;  // every FAP has its shift: complete rows take the vectorised path
  };
  // Running scatter of a cell's complete samples, rows buffered in blocks.
  struct Scatter {
    double n = 0;
    Eigen::VectorXd mean;
    Eigen::MatrixXd scatter;
    Eigen::MatrixXd block;  // kBlock x F rows not merged yet
    Eigen::Index filled = 0;
    void Flush();
  };
  Sums& SumsFor(const CellKey& key);
  Scatter& ScatterFor(const CellKey& key);
  std::vector<int> faps_;
  bool with_scatter_ = true;
  std::map<CellKey, Sums> sums_;
  std::map<CellKey, Scatter> scatters_;
  std::size_t incomplete_ = 0;
  std::map<std::pair<Emotion, Intensity>, double> counts_;
  std::size_t added_ = 0;
};

}  // namespace fapbayes
