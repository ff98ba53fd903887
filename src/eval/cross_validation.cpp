#include "eval/cross_validation.hpp"

#include <algorithm>
#include <set>

#include "core/error.hpp"
#include "eval/classify_rows.hpp"
#include "model/train.hpp"

namespace fapbayes {

namespace {
std::uint64_t RepeatSeed(std::uint64_t seed, int repeat) {
  std::uint64_t x = seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(repeat + 1);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void AddNote(std::vector<std::string>& notes, const std::string& note) {
  if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
}

// Classifies rows [indices] and records them.
void ClassifyInto(const Classifier& classifier, const std::vector<FapRow>& rows, const std::vector<std::size_t>& indices, int repeat, int fold,
                  const ColumnSelection* columns, EvalResult& result, std::size_t& correct, std::size_t& total) {
  const RowPredictions predictions = ClassifyFapRows(classifier, rows, &indices, columns);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (!predictions.ok(k)) {
      AddNote(result.notes, "some samples could not be classified (" + predictions.error(k) + "); they are left out");
      continue;
    }
    const Prediction& p = predictions.prediction(k);
    const FapRow& row = rows[indices[k]];
    result.predictions.push_back({repeat, fold, indices[k], p});
    result.confusion.Add(*row.emotion, p.emotion);
    correct += p.emotion == *row.emotion;
    ++total;
  }
}
// The one reference of rows (the first's); InputError naming a sample of another.
Reference OneReference(const std::vector<FapRow>& rows, const std::string& advice) {
  const Reference reference = rows.empty() ? Reference::kOwnNeutral : rows.front().reference;
  for (const FapRow& r : rows) {
    if (r.reference != reference) {
      throw InputError("sample " + r.id, "measured against the " + std::string(Name(r.reference)) + " reference, sample " + rows.front().id +
                                             " against the " + std::string(Name(reference)) + ": " + advice);
    }
  }
  return reference;
}
}  // namespace

EvalResult CrossDatabase(const std::vector<FapRow>& train, const std::vector<int>& train_faps, const std::vector<FapRow>& test,
                         const std::vector<int>& test_faps, const ClassifierOptions& options, const std::string& train_name) {
  for (const auto* rows : {&train, &test}) {
    for (const FapRow& r : *rows) {
      if (!r.emotion) throw std::invalid_argument("CrossDatabase: every row needs an emotion");
    }
  }
  Provenance provenance;
  provenance.reference = OneReference(train, "train on samples with a neutral frame and samples without one separately");
  if (!test.empty() && OneReference(test, "test samples with a neutral frame and samples without one separately") != provenance.reference) {
    throw InputError("sample " + test.front().id, "measured against the " + std::string(Name(test.front().reference)) + " reference, the training samples against the " +
                                                      std::string(Name(provenance.reference)) + ": a model holds statistics of one reference");
  }
  provenance.source = train_name;
  Trainer trainer(train_faps, options.covariance != Covariance::kDiagonal);
  for (const FapRow& r : train) trainer.Add(r.emotion, r.gender, r.intensity, r.values);
  if (trainer.added() == 0) throw InputError(train_name, "no labelled sample to train on (every one lacks some FAPs?)");
  const Model model = trainer.Finish(provenance);
  EvalResult result = EvaluateModel(model, train_name, test, ColumnSelection(test_faps, model.faps(), "the test data"), options);
  std::set<std::string> trained;
  for (const FapRow& r : train) trained.insert(r.subject);
  std::set<std::string> both;
  for (const FapRow& r : test) {
    if (trained.count(r.subject)) both.insert(r.subject);
  }
  if (!both.empty()) {
    AddNote(result.notes, std::to_string(both.size()) + " subject(s) of the test data are in the training data too (e.g. " + *both.begin() +
                              "): not a test on people never seen");
  }
  if (trainer.left_out() > 0) {
    AddNote(result.notes, std::to_string(trainer.left_out()) + " training sample(s) lacking some FAPs left out (the shared covariance needs complete samples)");
  }
  return result;
}

EvalResult CrossValidate(const std::vector<FapRow>& rows, const std::vector<int>& faps, const CvOptions& options,
                         const std::function<void(int, int)>& progress) {
  if (options.repeats < 1) throw UsageError("the number of repeats must be at least 1, found " + std::to_string(options.repeats));
  std::vector<std::string> subjects;
  std::vector<Emotion> labels;
  for (const FapRow& r : rows) {
    if (!r.emotion) throw std::invalid_argument("CrossValidate: every row needs an emotion");
    subjects.push_back(r.subject);
    labels.push_back(*r.emotion);
  }
  // One reference for all rows: the models trained per fold are of it.
  Provenance provenance;
  provenance.reference = OneReference(rows, "cross-validate samples with a neutral frame and samples without one separately");
  EvalResult result;
  result.repeats = options.repeats;
  result.predictions.reserve(rows.size() * static_cast<std::size_t>(options.repeats));
  for (int rep = 0; rep < options.repeats; ++rep) {
    FoldPlan plan;
    if (!options.fixed_folds.empty()) {
      plan.fold = options.fixed_folds;
      plan.folds = options.fixed_fold_count;
    } else if (options.leave_one_subject_out) {
      plan = LeaveOneSubjectOut(subjects);
    } else {
      plan = StratifiedGroupFolds(subjects, labels, options.folds, RepeatSeed(options.seed, rep));
    }
    for (const auto& n : plan.notes) AddNote(result.notes, n);
    result.folds_per_repeat = plan.folds;
    result.folds.push_back(plan.fold);
    const int k = plan.folds;
    // Scatter matrices only when the classifier may use them.
    std::vector<Trainer> trainers(static_cast<std::size_t>(k), Trainer(faps, options.classifier.covariance != Covariance::kDiagonal));
    std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(k));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto f = static_cast<std::size_t>(plan.fold[i]);
      trainers[f].Add(rows[i].emotion, rows[i].gender, rows[i].intensity, rows[i].values);
      members[f].push_back(i);
    }
    // prefix[f] = folds 0..f-1 merged, suffix[f] = folds f..k-1 merged.
    Model empty(faps);
    empty.provenance = provenance;
    std::vector<Model> parts, prefix(static_cast<std::size_t>(k) + 1, empty), suffix(static_cast<std::size_t>(k) + 1, empty);
    for (auto& t : trainers) parts.push_back(t.Finish(provenance));
    for (int f = 0; f < k; ++f) prefix[static_cast<std::size_t>(f) + 1] = MergeModels(prefix[static_cast<std::size_t>(f)], parts[static_cast<std::size_t>(f)], "folds", "fold");
    for (int f = k - 1; f >= 0; --f) suffix[static_cast<std::size_t>(f)] = MergeModels(parts[static_cast<std::size_t>(f)], suffix[static_cast<std::size_t>(f) + 1], "fold", "folds");
    std::size_t rep_correct = 0, rep_total = 0;
    for (int f = 0; f < k; ++f) {
      if (members[static_cast<std::size_t>(f)].empty()) continue;
      const Model train = MergeModels(prefix[static_cast<std::size_t>(f)], suffix[static_cast<std::size_t>(f) + 1], "folds", "folds");
      if (train.Emotions().empty()) {
        AddNote(result.notes, "a fold had no training data and was not tested");
        continue;
      }
      const auto classifier = MakeClassifier(train, options.classifier, "fold " + std::to_string(f + 1) + " model");
      result.classifier = classifier->Description();
      result.covariance = classifier->covariance();
      result.with_neutral = result.with_neutral || train.FindCell({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone}) != nullptr;
      std::size_t correct = 0, total = 0;
      ClassifyInto(*classifier, rows, members[static_cast<std::size_t>(f)], rep, f, nullptr, result, correct, total);
      if (total > 0) result.fold_accuracies.push_back(static_cast<double>(correct) / static_cast<double>(total));
      rep_correct += correct;
      rep_total += total;
      if (progress) progress(rep * k + f + 1, options.repeats * k);
    }
    result.repeat_accuracies.push_back(rep_total ? static_cast<double>(rep_correct) / static_cast<double>(rep_total) : 0.0);
  }
  return result;
}

EvalResult EvaluateModel(const Model& model, const std::string& model_name, const std::vector<FapRow>& rows, const ColumnSelection& columns,
                         const ClassifierOptions& classifier) {
  EvalResult result;
  result.predictions.reserve(rows.size());
  const auto nb = MakeClassifier(model, classifier, model_name);
  result.classifier = nb->Description();
  result.covariance = nb->covariance();
  result.with_neutral = std::find(nb->classes().begin(), nb->classes().end(), Emotion::kNeutral) != nb->classes().end();
  std::vector<std::size_t> all(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) all[i] = i;
  std::size_t correct = 0, total = 0;
  ClassifyInto(*nb, rows, all, 0, -1, &columns, result, correct, total);
  result.folds.push_back(std::vector<int>(rows.size(), -1));
  result.repeat_accuracies.push_back(total ? static_cast<double>(correct) / static_cast<double>(total) : 0.0);
  return result;
}

}  // namespace fapbayes
