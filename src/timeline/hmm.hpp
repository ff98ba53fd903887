// The temporal Bayesian filter of emotion timelines: a hidden Markov model
// whose states are the classifier's classes (the six emotions and neutral),
// whose emissions are the per-frame posteriors, and whose transitions are
// sticky.
//
// Emissions: with uniform priors the classifier's posterior p(c | x_t) is
// proportional to the likelihood p(x_t | c), so log p(c | x_t) is the log
// emission (a frame without a face has a flat emission: it carries the
// state through). Intensity is not part of the state: the classifier's
// per-frame intensity of the filtered class is reported.
//
// Transitions: `stay` is the probability of staying in the same state for
// one second; over a step of dt seconds it is stay^dt, and the rest is
// shared equally by the other classes: P(i -> j) = (1 - stay^dt) / (K - 1).
// With timestamps the step is each interval; steps of 0 (duplicate
// timestamps) keep the state.
//
// Numerics: the forward and backward passes are normalised at every step
// (the scaled recursions; the log of each normaliser is kept), emissions
// enter as exp(log e - max) per frame, so nothing underflows over any
// length. Each step costs O(K): the sticky matrix is stay * I + (1 - stay) / (K - 1) (J - I).
//
// Thread safety: stateless functions.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace fapbayes {

struct FilterOptions {
  double stay = 0.5;  // probability of keeping the state for one second, in (0, 1) (the default: README, Timelines)
};

// Offline: the smoothed posteriors P(state_t = c | every frame), T x K,
// by forward-backward. log_emission: T x K (rows of -inf or NaN, or all
// equal, are flat); times: T seconds, non-decreasing.
Eigen::MatrixXd SmoothPosteriors(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, const FilterOptions& options);

// Streams: the filtered posteriors with a bounded delay, P(state_t = c |
// frames 0..t + lag) (fixed-lag smoothing; lag 0 is the forward filter).
Eigen::MatrixXd FixedLagPosteriors(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, const FilterOptions& options, int lag);

}  // namespace fapbayes
