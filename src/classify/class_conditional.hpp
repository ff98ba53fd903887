// The observation models' side of the classifier: what an observation
// model p(x | class, gender, intensity) over FAP values (FAPU) must give
// (ClassConditional), and the statistics policy every one of them follows
// (ClassMoments). The Bayes classifier on top, which owns the priors, the
// intensity mixture, normalisation, batching and the fallback for rows with
// unavailable values, is classify/classifier.hpp.
//
// The statistics policy:
//  - class e at gender g and intensity i uses the (e, g, i) cell's mean of
//    a FAP when the model has it, else the (e, mixt, i) cell's (unknown
//    gender: mixt directly). Every command follows this rule;
//  - statistics from fewer than 2 samples are left out (as if absent);
//  - a class without intensity (neutral: cells of intensity none) uses its
//    cells at every intensity;
//  - when no cell of class e has FAP f but another class's does (the "*"
//    of the paper's Table 2), class e uses a background for f shared by
//    every class that lacks it: the mean and variance of the equal-weight
//    mixture of the classes that have f. A FAP no class has is ignored.
//
// Variance floor (documented, as scikit-learn's GaussianNB): every variance
// gets epsilon = var_smoothing * (the largest per-FAP variance of the
// pooled data of the cells in use), and at least 1e-12 FAPU^2, so log(0)
// and division by zero never happen.
//
// Adding an observation model: one class deriving from ClassConditional
// (its tables built in the constructor from ClassMoments or the model's
// scatter matrices), a Covariance value naming it, and a line in
// MakeClassifier. Everything else (priors, mixture, batches, NaN rows) is
// the classifier's.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "classify/sample_matrix.hpp"
#include "core/labels.hpp"
#include "model/covariance.hpp"
#include "model/model.hpp"

namespace fapbayes {

enum class Covariance { kDiagonal, kShared, kRda };
std::string_view Name(Covariance c);                        // diagonal, shared, rda
std::optional<Covariance> ParseCovariance(std::string_view text);  // diagonal, shared, rda

struct ClassifierOptions {
  // kSample: the cells' sample variances (n - 1); kMaximumLikelihood: m2 / n as scikit-learn.
  VarianceEstimate variance = VarianceEstimate::kSample;
  double var_smoothing = 1e-9;
  bool trained_priors = false;
  // nullopt: shared when the model has scatter matrices, else diagonal.
  std::optional<Covariance> covariance;
  // kRda: the blend of each class's covariance with the shared one, in (0, 1] (classify/regularized.hpp).
  double rda_alpha = 0.5;
};

// The classifier's settings as the command line and Python take them, read
// once for both: covariance "shared", "diagonal" or "" (the model's
// default), priors "uniform" or "trained", var_smoothing finite and >= 0,
// variance "sample" or "ml". A bad value throws SettingError naming the
// setting (`setting`: covariance, priors, var_smoothing, variance, rda_alpha) and
// saying what was expected and found; each front end names its own option.
struct SettingError : std::invalid_argument {
  SettingError(std::string setting, const std::string& message) : std::invalid_argument(message), setting(std::move(setting)) {}
  std::string setting;
};
ClassifierOptions ParseClassifierOptions(std::string_view covariance, std::string_view priors, double var_smoothing, std::string_view variance,
                                         double rda_alpha = 0.5);

// The least variance floor, FAPU^2 (see the header).
inline constexpr double kMinVarianceFloor = 1e-12;

// True when statistics count under the policy: 2 or more samples, or imported ones (no counts).
bool UsableStats(const std::optional<FapStats>& s);
// True when the model has a cell of intensity i with usable statistics.
bool UsableIntensity(const Model& model, Intensity i);
// The cell of class e at gender g that serves intensity i: (e, g, i), or
// (e, g, none) for the neutral class; nullptr when the model has neither.
const Model::Cell* ClassCell(const Model& model, Emotion e, CellGender g, Intensity i);

// Per class (rows in `classes` order) and FAP (columns), for one gender and
// intensity: the means after fallbacks and background, the diagonal
// variances with the floor, and which classes have cells there.
struct Moments {
  Eigen::MatrixXd mean, variance;
  Eigen::MatrixXd used;        // 1 where the FAP counts for the class, 0 where ignored
  std::vector<bool> has_class;
  double epsilon = 0;          // the variance floor added
};
Moments ClassMoments(const Model& model, const std::vector<Emotion>& classes, const ClassifierOptions& options, CellGender g, Intensity i);

// An observation model: log p(x | class, g, i) for every class of a model
// (model.Emotions() order), at gender g and intensity i (mild or strong:
// the classifier mixes the two for an unknown intensity). A class without
// cells there scores -inf. Built once, immutable: const members may be
// called from several threads at once.
class ClassConditional {
 public:
  virtual ~ClassConditional() = default;

  virtual Covariance covariance() const = 0;
  // "Gaussian naive Bayes (diagonal covariance)", for reports.
  virtual std::string Description() const = 0;

  // One sample (one value per model FAP column; NaN = unavailable, which is
  // marginalised out exactly; finite otherwise). Throws
  // std::invalid_argument for an intensity it has no tables of (the
  // classifier asks only for the intensities UsableIntensity allows).
  virtual Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const = 0;

  // The scores of rows [r0, r0 + rows) of X, class-major: out[c * ld + n]
  // for class c and row r0 + n (ld >= rows), each plus offset[c] (the
  // classifier's priors or mixture weights, added where the kernel starts
  // its sums: no pass of its own). With `common_dropped` false,
  // the log-likelihoods of LogLikelihoods; with it true they may differ
  // from them by a term of each row common to every class (enough for the
  // posteriors at one intensity, not for a mixture of two). A row with a
  // NaN or infinite value must score NaN for a class or have no finite
  // best score: the classifier then scores it with LogLikelihoods.
  virtual void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool common_dropped,
                          const double* offset, double* out, Eigen::Index ld) const = 0;
};

}  // namespace fapbayes
