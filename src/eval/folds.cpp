#include "eval/folds.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/text.hpp"
#include "core/random.hpp"

namespace fapbayes {

FoldPlan LeaveOneSubjectOut(const std::vector<std::string>& subjects) {
  FoldPlan plan;
  std::unordered_map<std::string, int> index;
  for (const auto& s : subjects) {
    const auto [it, added] = index.emplace(s, static_cast<int>(index.size()));
    plan.fold.push_back(it->second);
  }
  plan.folds = static_cast<int>(index.size());
  return plan;
}

FoldPlan StratifiedGroupFolds(const std::vector<std::string>& subjects, const std::vector<Emotion>& labels, int k, std::uint64_t seed) {
  if (subjects.size() != labels.size()) throw std::invalid_argument("StratifiedGroupFolds: subjects and labels differ in size");
  if (k < 2) throw UsageError("the number of folds must be at least 2, found " + std::to_string(k));
  // Subjects in order of first appearance, with their class counts.
  std::vector<std::string> names;
  std::unordered_map<std::string, int> index;
  std::vector<std::array<int, kNumEmotions>> counts;
  std::array<int, kNumEmotions> total{};
  std::array<std::vector<int>, kNumEmotions> subjects_of_class;
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    const auto [it, added] = index.emplace(subjects[i], static_cast<int>(names.size()));
    if (added) {
      names.push_back(subjects[i]);
      counts.push_back({});
    }
    const int c = static_cast<int>(labels[i]);
    if (counts[static_cast<std::size_t>(it->second)][static_cast<std::size_t>(c)]++ == 0) subjects_of_class[static_cast<std::size_t>(c)].push_back(it->second);
    ++total[static_cast<std::size_t>(c)];
  }
  FoldPlan plan;
  const int n_subjects = static_cast<int>(names.size());
  if (n_subjects < k) {
    plan.notes.push_back("only " + Counted(static_cast<std::size_t>(n_subjects), "subject") + " for " + std::to_string(k) +
                         " folds: fell back to leave-one-subject-out (" + Counted(static_cast<std::size_t>(n_subjects), "fold") + ")");
    FoldPlan loso = LeaveOneSubjectOut(subjects);
    loso.notes = plan.notes;
    return loso;
  }
  plan.folds = k;
  for (const auto& info : Emotions()) {
    const auto n = subjects_of_class[static_cast<std::size_t>(info.emotion)].size();
    if (n > 0 && static_cast<int>(n) < k) {
      plan.notes.push_back(std::string(info.name) + " is shown by only " + Counted(static_cast<std::size_t>(n), "subject") + ": " + std::to_string(k - static_cast<int>(n)) +
                           " of the " + std::to_string(k) + " folds test no " + std::string(info.name));
    }
  }
  std::vector<int> order(static_cast<std::size_t>(n_subjects));
  std::iota(order.begin(), order.end(), 0);
  Random rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);  // Fisher-Yates
  std::vector<int> sizes(static_cast<std::size_t>(n_subjects));
  for (int s = 0; s < n_subjects; ++s) sizes[static_cast<std::size_t>(s)] = std::accumulate(counts[static_cast<std::size_t>(s)].begin(), counts[static_cast<std::size_t>(s)].end(), 0);
  const auto size = [&](int s) { return sizes[static_cast<std::size_t>(s)]; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size(a) > size(b); });
  std::vector<std::array<int, kNumEmotions>> in_fold(static_cast<std::size_t>(k));
  std::vector<int> fold_size(static_cast<std::size_t>(k), 0), fold_of_subject(static_cast<std::size_t>(n_subjects), 0);
  for (int s : order) {
    int best = 0;
    double best_over = 0;
    for (int f = 0; f < k; ++f) {
      double over = 0;
      for (int c = 0; c < kNumEmotions; ++c) {
        const int add = counts[static_cast<std::size_t>(s)][static_cast<std::size_t>(c)];
        if (add == 0) continue;
        over = std::max(over, in_fold[static_cast<std::size_t>(f)][static_cast<std::size_t>(c)] + add - static_cast<double>(total[static_cast<std::size_t>(c)]) / k);
      }
      if (f == 0 || over < best_over - 1e-12 || (std::abs(over - best_over) <= 1e-12 && fold_size[static_cast<std::size_t>(f)] < fold_size[static_cast<std::size_t>(best)])) {
        best = f;
        best_over = over;
      }
    }
    fold_of_subject[static_cast<std::size_t>(s)] = best;
    fold_size[static_cast<std::size_t>(best)] += size(s);
    for (int c = 0; c < kNumEmotions; ++c) in_fold[static_cast<std::size_t>(best)][static_cast<std::size_t>(c)] += counts[static_cast<std::size_t>(s)][static_cast<std::size_t>(c)];
  }
  for (const auto& s : subjects) plan.fold.push_back(fold_of_subject[static_cast<std::size_t>(index[s])]);
  return plan;
}

std::string FormatFoldFile(const std::vector<std::string>& ids, const std::vector<std::string>& subjects,
                           const std::vector<std::vector<int>>& folds_per_repeat) {
  const bool repeats = folds_per_repeat.size() > 1;
  std::string out = repeats ? "repeat,id,subject,fold\n" : "id,subject,fold\n";
  for (std::size_t r = 0; r < folds_per_repeat.size(); ++r) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (repeats) out += std::to_string(r + 1) + ",";
      out += CsvField(ids[i]) + "," + CsvField(subjects[i]) + "," + std::to_string(folds_per_repeat[r][i] + 1) + "\n";
    }
  }
  return out;
}

FoldPlan ReadFoldFile(const std::string& path, const std::vector<std::string>& ids, const std::vector<std::string>& subjects) {
  const std::string text = ReadTextFile(path, std::size_t{256} << 20);
  const auto lines = SplitLines(text);
  const auto header = SplitCsvLine(lines.front(), {path, 1});
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int id_col = column("id"), fold_col = column("fold"), repeat_col = column("repeat"), subject_col = column("subject");
  if (id_col < 0 || fold_col < 0) Fail({path, 1}, "expected a fold file header with id and fold columns (id,subject,fold), found " + Quote(lines.front(), 60));
  std::unordered_map<std::string, int> fold_of;
  std::unordered_map<std::string, std::string> subject_of;
  std::map<int, int> renumber;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    const Location at{path, r + 1};
    const auto f = SplitCsvLine(lines[r], at);
    if (f.size() != header.size()) Fail(at, "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()));
    if (repeat_col >= 0 && ParseInteger(f[static_cast<std::size_t>(repeat_col)], at, "a repeat number") != 1) continue;
    const long long fold = ParseInteger(f[static_cast<std::size_t>(fold_col)], at, "a fold number");
    if (fold < 1 || fold > 1000000) Fail(at, "expected a fold number >= 1, found " + Quote(f[static_cast<std::size_t>(fold_col)]));
    const std::string& id = f[static_cast<std::size_t>(id_col)];
    if (fold_of.count(id)) Fail(at, "id " + Quote(id) + " given twice");
    fold_of[id] = static_cast<int>(fold);
    if (subject_col >= 0) subject_of[id] = f[static_cast<std::size_t>(subject_col)];
    renumber.emplace(static_cast<int>(fold), 0);
  }
  int next = 0;
  for (auto& [fold, index] : renumber) index = next++;
  FoldPlan plan;
  plan.folds = next;
  std::string missing;
  std::size_t n_missing = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto it = fold_of.find(ids[i]);
    if (it == fold_of.end()) {
      if (++n_missing <= 5) missing += (missing.empty() ? "" : ", ") + Quote(ids[i]);
      continue;
    }
    if (subject_col >= 0 && subject_of[ids[i]] != subjects[i]) {
      throw InputError(path, "id " + Quote(ids[i]) + " belongs to subject " + Quote(subjects[i]) + " in the data, " + Quote(subject_of[ids[i]]) + " in the fold file");
    }
    plan.fold.push_back(renumber[it->second]);
  }
  if (n_missing > 0) throw InputError(path, "expected a fold for every sample; missing for " + std::to_string(n_missing) + " ids: " + missing);
  if (plan.folds < 2) throw InputError(path, "expected at least 2 folds, found " + std::to_string(plan.folds));
  // Grouped by subject: a subject in two folds would be tested on a model that has seen them.
  std::unordered_map<std::string, std::size_t> first_of_subject;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto [it, fresh] = first_of_subject.emplace(subjects[i], i);
    if (!fresh && plan.fold[i] != plan.fold[it->second]) {
      throw InputError(path, "subject " + Quote(subjects[i]) + " is in two folds (id " + Quote(ids[it->second]) + " in fold " +
                                 std::to_string(fold_of[ids[it->second]]) + ", id " + Quote(ids[i]) + " in fold " + std::to_string(fold_of[ids[i]]) +
                                 "); expected every sample of a subject in one fold, so that no subject is both trained and tested on");
    }
  }
  return plan;
}

}  // namespace fapbayes
