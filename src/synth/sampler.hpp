// Drawing FAP vectors from a model: for an emotion, gender and intensity,
// the Gaussian that the model's default classifier assumes. A model with
// scatter matrices gives the full Gaussian: the cell's means and the shrunk
// covariance shared by the cells of that intensity (model/covariance.hpp),
// x = mean + L z with L its Cholesky factor and z standard normal, so
// synthetic FAPs are correlated as real ones are. Other models give
// independent Gaussians per FAP with the cell's sd.
//
// The cell used for each FAP is the classifier's: (emotion, gender,
// intensity) where the model has it, else (emotion, mixt, intensity); the
// neutral class's cells have intensity none and are drawn with the strong
// intensity's shared covariance; a FAP
// absent from both is 0 (no movement). With `within_range`, each value is
// drawn from the Gaussian truncated to the FAP's variation range (paper,
// equations 1 and 2): the ranges are per FAP, so these draws are
// independent per FAP (with the cell's sd) even for a full Gaussian.
#pragma once

#include <Eigen/Core>

#include "model/model.hpp"
#include "core/random.hpp"

namespace fapbayes {

struct FapDistribution {
  Eigen::VectorXd mean, sd;   // per model FAP column, FAPU; sd 0 = constant
  Eigen::VectorXd low, high;  // variation range (eq. 1, 2)
  Eigen::MatrixXd lower;      // Cholesky factor of the full covariance; empty = independent FAPs
};

// Throws InputError (naming `where`) when the model has no cell for the
// emotion at that intensity, or the intensity is unknown.
FapDistribution DistributionFor(const Model& model, Emotion emotion, Gender gender, Intensity intensity, const std::string& where);

Eigen::VectorXd SampleFaps(const FapDistribution& d, Random& rng, bool within_range);

}  // namespace fapbayes
