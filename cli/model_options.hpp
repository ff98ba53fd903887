// The models of a command and the classifier options (--model,
// --priors, --covariance, ...), with the notes on labels a model cannot serve.
#pragma once

#include <boost/program_options.hpp>

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "classify/classifier.hpp"
#include "core/labels.hpp"
#include "model/model.hpp"

namespace fapbayes::cli {

namespace po = boost::program_options;

// --priors, --variance, --var-smoothing, --covariance and the classifier options they give.
void AddClassifierOptions(po::options_description& options);
ClassifierOptions ClassifierOptionsFrom(const po::variables_map& vm);
// The --covariance list (empty when not given).
std::vector<Covariance> CovariancesFrom(const po::variables_map& vm);
// The one gender rule of every command: a given gender uses that gender's
// cells where the model has them, else the mixt cells; when the model has
// no cells of that gender at all, a note on err says so.
void NoteGenderFallback(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err);
// The gender note, and an --intensity that the model has no cells for is an error naming the model.
void CheckRequestedLabels(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err);

// The warning for labelled samples whose emotion the model has no cell of
// (they count as wrong): "" when there are none, else one line.
std::string UnpredictableLabelsWarning(const std::string& command, const std::map<Emotion, std::size_t>& unknown);

// The models of a batch, one per reference, and the measurement to use.
struct ModelsByReference {
  std::map<Reference, Model> models;
  std::map<Reference, std::string> names;  // the file each came from
  std::string measurement;                  // the models' measurement, or the explicit --measurement
};
// --model (up to one per reference; default: the shipped model of each
// reference in `defaults`). With `six_classes`, neutral is left out. Errors
// before any work: a reference in `needed` without a model (naming the
// model and both references), two models of one reference, models measured
// differently, an explicit --measurement other than the models'.
ModelsByReference LoadModels(const po::variables_map& vm, const std::vector<Reference>& defaults, const std::vector<Reference>& needed, bool six_classes);
// The same for the model files `paths` (default when empty: as above).
ModelsByReference LoadModels(std::vector<std::string> paths, const po::variables_map& vm, const std::vector<Reference>& defaults,
                             const std::vector<Reference>& needed, bool six_classes);

}  // namespace fapbayes::cli
