// Folds for cross-validation by subject.
//
// StratifiedGroupFolds: k folds grouped by subject (all samples of a subject
// fall in one fold, so no subject is ever in both the training and the test
// part) and stratified by emotion: subjects, in an order shuffled by the
// seed and then largest first, each go to the fold where their samples
// overshoot the fold's share of each emotion least (ties: the fold with
// fewest samples, then the lowest index). With one sample per emotion per
// subject this keeps every class within one sample of its share per fold.
// The generator is fapbayes' own (synth/random.hpp), so the same seed gives
// the same folds on any machine.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/labels.hpp"

namespace fapbayes {

struct FoldPlan {
  std::vector<int> fold;           // per sample, 0-based
  int folds = 0;                   // number of folds used
  std::vector<std::string> notes;  // fallbacks and warnings, for the report
};

// Requires labels.size() == subjects.size(). When there are fewer subjects
// than k, falls back to one fold per subject and says so in `notes`; a class
// found in fewer subjects than folds is noted too.
FoldPlan StratifiedGroupFolds(const std::vector<std::string>& subjects, const std::vector<Emotion>& labels, int k, std::uint64_t seed);
// Leave one subject out: a fold per subject, in order of first appearance.
FoldPlan LeaveOneSubjectOut(const std::vector<std::string>& subjects);

// Fold files: CSV with header id,subject,fold (and a repeat column when
// written for several repeats); folds numbered from 1 in the file.
std::string FormatFoldFile(const std::vector<std::string>& ids, const std::vector<std::string>& subjects,
                           const std::vector<std::vector<int>>& folds_per_repeat);
// Reads the folds of a fold file for the given ids (repeat 1 when the file
// has several). Throws InputError naming the file and line, or the ids
// missing from it.
FoldPlan ReadFoldFile(const std::string& path, const std::vector<std::string>& ids, const std::vector<std::string>& subjects);

}  // namespace fapbayes
