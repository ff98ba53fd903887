#include "timeline/hmm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fapbayes {

namespace {

// Emission of frame t as probabilities scaled to a maximum of 1 (flat when unusable).
Eigen::VectorXd Emission(const Eigen::MatrixXd& log_emission, Eigen::Index t) {
  const Eigen::Index K = log_emission.cols();
  Eigen::VectorXd e(K);
  double top = -INFINITY;
  for (Eigen::Index c = 0; c < K; ++c) {
    if (!std::isnan(log_emission(t, c))) top = std::max(top, log_emission(t, c));
  }
  if (!std::isfinite(top)) return Eigen::VectorXd::Ones(K);
  for (Eigen::Index c = 0; c < K; ++c) e[c] = std::isnan(log_emission(t, c)) ? 0.0 : std::exp(log_emission(t, c) - top);
  return e;
}

// The probability of staying over the step from frame t - 1 to t.
double StayOver(const std::vector<double>& times, std::size_t t, double stay) {
  const double dt = times[t] - times[t - 1];
  return dt <= 0 ? 1.0 : std::pow(stay, dt);
}

// v <- A^T v for the sticky A (symmetric, so A v as well): s v + (1 - s) / (K - 1) (sum v - v).
Eigen::VectorXd Propagate(const Eigen::VectorXd& v, double s) {
  const Eigen::Index K = v.size();
  if (K == 1) return v;
  const double other = (1.0 - s) / static_cast<double>(K - 1);
  return (s * v.array() + other * (v.sum() - v.array())).matrix();
}

void Check(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, const FilterOptions& options) {
  if (static_cast<std::size_t>(log_emission.rows()) != times.size()) throw std::invalid_argument("the filter needs one time per frame");
  if (!(options.stay > 0 && options.stay < 1)) throw std::invalid_argument("the probability of staying per second must be in (0, 1)");
  for (std::size_t t = 1; t < times.size(); ++t) {
    if (!(times[t] >= times[t - 1])) throw std::invalid_argument("frame times must not decrease");
  }
}

// Normalised forward messages alpha_t (P(state_t | frames 0..t)).
Eigen::MatrixXd Forward(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, double stay) {
  const Eigen::Index T = log_emission.rows(), K = log_emission.cols();
  Eigen::MatrixXd alpha(T, K);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(K, 1.0 / static_cast<double>(K));
  for (Eigen::Index t = 0; t < T; ++t) {
    if (t > 0) a = Propagate(a, StayOver(times, static_cast<std::size_t>(t), stay));
    a = a.cwiseProduct(Emission(log_emission, t));
    const double z = a.sum();
    a = z > 0 ? Eigen::VectorXd(a / z) : Eigen::VectorXd::Constant(K, 1.0 / static_cast<double>(K));
    alpha.row(t) = a.transpose();
  }
  return alpha;
}

}  // namespace

Eigen::MatrixXd SmoothPosteriors(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, const FilterOptions& options) {
  Check(log_emission, times, options);
  const Eigen::Index T = log_emission.rows(), K = log_emission.cols();
  Eigen::MatrixXd post = Forward(log_emission, times, options.stay);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(K);  // scaled backward message
  for (Eigen::Index t = T - 2; t >= 0; --t) {
    b = Propagate(b.cwiseProduct(Emission(log_emission, t + 1)), StayOver(times, static_cast<std::size_t>(t + 1), options.stay));
    b /= b.maxCoeff() > 0 ? b.maxCoeff() : 1.0;
    Eigen::VectorXd p = post.row(t).transpose().cwiseProduct(b);
    const double z = p.sum();
    post.row(t) = (z > 0 ? Eigen::VectorXd(p / z) : post.row(t).transpose()).transpose();
  }
  return post;
}

Eigen::MatrixXd FixedLagPosteriors(const Eigen::MatrixXd& log_emission, const std::vector<double>& times, const FilterOptions& options, int lag) {
  Check(log_emission, times, options);
  if (lag < 0) throw std::invalid_argument("the delay must be >= 0 frames");
  const Eigen::Index T = log_emission.rows(), K = log_emission.cols();
  const Eigen::MatrixXd alpha = Forward(log_emission, times, options.stay);
  Eigen::MatrixXd post(T, K);
  for (Eigen::Index t = 0; t < T; ++t) {
    // What a stream knows at frame t + lag: the backward message over the lag frames only.
    const Eigen::Index end = std::min(T - 1, t + lag);
    Eigen::VectorXd b = Eigen::VectorXd::Ones(K);
    for (Eigen::Index s = end - 1; s >= t; --s) {
      b = Propagate(b.cwiseProduct(Emission(log_emission, s + 1)), StayOver(times, static_cast<std::size_t>(s + 1), options.stay));
      b /= b.maxCoeff() > 0 ? b.maxCoeff() : 1.0;
    }
    Eigen::VectorXd p = alpha.row(t).transpose().cwiseProduct(b);
    post.row(t) = (p / p.sum()).transpose();
  }
  return post;
}

}  // namespace fapbayes
