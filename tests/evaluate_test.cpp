#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/cross_validation.hpp"
#include "eval/folds.hpp"
#include "eval/calibration.hpp"
#include "eval/report.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::RunCli;
using test::TempDir;

const std::string kRepo = FAPBAYES_SOURCE_DIR;

TEST(Folds, NeverShareASubjectAndKeepClassProportionsWithinOneSample) {
  // 23 subjects, each showing every emotion once: 23 samples per class.
  std::vector<std::string> subjects;
  std::vector<Emotion> labels;
  for (int s = 0; s < 23; ++s) {
    for (int e = 0; e < 6; ++e) {
      subjects.push_back("s" + std::to_string(s));
      labels.push_back(static_cast<Emotion>(e));
    }
  }
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const FoldPlan plan = StratifiedGroupFolds(subjects, labels, 10, seed);
    ASSERT_EQ(plan.folds, 10);
    std::map<std::string, int> fold_of;
    std::vector<std::array<int, 6>> per_fold(10);
    for (std::size_t i = 0; i < subjects.size(); ++i) {
      const auto [it, added] = fold_of.emplace(subjects[i], plan.fold[i]);
      EXPECT_EQ(it->second, plan.fold[i]) << "subject " << subjects[i] << " in two folds";
      ++per_fold[static_cast<std::size_t>(plan.fold[i])][static_cast<std::size_t>(labels[i])];
    }
    for (const auto& f : per_fold) {
      for (int c : f) EXPECT_LE(std::abs(c - 23.0 / 10), 1.0);
    }
  }
  // Uneven subjects (1 to 3 samples of random classes): still grouped, and every fold used.
  std::mt19937_64 rng(4);
  subjects.clear();
  labels.clear();
  for (int s = 0; s < 60; ++s) {
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < n; ++k) {
      subjects.push_back("u" + std::to_string(s));
      labels.push_back(static_cast<Emotion>(rng() % 6));
    }
  }
  const FoldPlan plan = StratifiedGroupFolds(subjects, labels, 5, 9);
  std::map<std::string, std::set<int>> folds_of;
  for (std::size_t i = 0; i < subjects.size(); ++i) folds_of[subjects[i]].insert(plan.fold[i]);
  for (const auto& [s, f] : folds_of) EXPECT_EQ(f.size(), 1u) << s;
  EXPECT_EQ(std::set<int>(plan.fold.begin(), plan.fold.end()).size(), 5u);
}

TEST(Folds, SameSeedSameFoldsAndFallbacksAreNoted) {
  std::vector<std::string> subjects;
  std::vector<Emotion> labels;
  for (int s = 0; s < 30; ++s) {
    subjects.push_back("s" + std::to_string(s));
    labels.push_back(static_cast<Emotion>(s % 6));
  }
  EXPECT_EQ(StratifiedGroupFolds(subjects, labels, 5, 7).fold, StratifiedGroupFolds(subjects, labels, 5, 7).fold);
  EXPECT_NE(StratifiedGroupFolds(subjects, labels, 5, 7).fold, StratifiedGroupFolds(subjects, labels, 5, 8).fold);
  const FoldPlan few = StratifiedGroupFolds({"a", "a", "b", "c"}, {Emotion::kJoy, Emotion::kFear, Emotion::kJoy, Emotion::kFear}, 10, 1);
  EXPECT_EQ(few.folds, 3);
  ASSERT_FALSE(few.notes.empty());
  EXPECT_NE(few.notes[0].find("only 3 subjects for 10 folds"), std::string::npos);
  const FoldPlan thin = StratifiedGroupFolds(subjects, labels, 10, 1);  // 5 subjects per class, 10 folds
  ASSERT_FALSE(thin.notes.empty());
  EXPECT_NE(thin.notes[0].find("shown by only 5 subjects"), std::string::npos) << thin.notes[0];
}

TEST(Metrics, AHandMadeTwoClassConfusionMatrix) {
  // joy: 8 right, 2 taken for fear; fear: 5 right, 5 taken for joy.
  ConfusionMatrix cm;
  for (int k = 0; k < 8; ++k) cm.Add(Emotion::kJoy, Emotion::kJoy);
  for (int k = 0; k < 2; ++k) cm.Add(Emotion::kJoy, Emotion::kFear);
  for (int k = 0; k < 5; ++k) cm.Add(Emotion::kFear, Emotion::kFear);
  for (int k = 0; k < 5; ++k) cm.Add(Emotion::kFear, Emotion::kJoy);
  EXPECT_DOUBLE_EQ(cm.Accuracy(), 13.0 / 20);
  EXPECT_DOUBLE_EQ(cm.Precision(Emotion::kJoy), 8.0 / 13);
  EXPECT_DOUBLE_EQ(cm.Recall(Emotion::kJoy), 8.0 / 10);
  EXPECT_DOUBLE_EQ(cm.Precision(Emotion::kFear), 5.0 / 7);
  EXPECT_DOUBLE_EQ(cm.Recall(Emotion::kFear), 5.0 / 10);
  const double f_joy = 2 * (8.0 / 13) * 0.8 / (8.0 / 13 + 0.8), f_fear = 2 * (5.0 / 7) * 0.5 / (5.0 / 7 + 0.5);
  EXPECT_DOUBLE_EQ(cm.F1(Emotion::kJoy), f_joy);
  EXPECT_NEAR(cm.MacroF1(), (f_joy + f_fear) / 2, 1e-15);
  EXPECT_DOUBLE_EQ(cm.RowNormalised()(static_cast<int>(Emotion::kJoy), static_cast<int>(Emotion::kFear)), 0.2);
  // Wilson for 13 of 20: centre (p + z^2/2n) / (1 + z^2/n).
  const double z = 1.959963984540054, n = 20, p = 0.65;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n), half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  const Interval w = WilsonInterval(13, 20);
  EXPECT_NEAR(w.low, centre - half, 1e-15);
  EXPECT_NEAR(w.high, centre + half, 1e-15);
  EXPECT_NEAR(w.low, 0.4329, 1e-4);  // the textbook value
}

// Rows where class A (joy) sits at 0 and B (fear) at 10, and a few that sit
// on the other side, so the confusion matrix is known in advance.
std::vector<FapRow> TwoClassRows() {
  std::vector<FapRow> rows;
  const auto add = [&](Emotion e, double v, int subject) {
    rows.push_back({"r" + std::to_string(rows.size()), "s" + std::to_string(subject), e, Intensity::kStrong, Gender::kUnknown, Reference::kOwnNeutral, Eigen::VectorXd::Constant(1, v)});
  };
  for (int s = 0; s < 10; ++s) {
    add(Emotion::kJoy, -0.5 + 0.1 * s, s);
    add(Emotion::kFear, 9.5 + 0.1 * s, s);
  }
  add(Emotion::kJoy, 10.0, 11);  // a joy that looks like fear
  add(Emotion::kFear, 0.0, 12);  // and the other way round
  add(Emotion::kFear, 0.2, 13);
  return rows;
}

TEST(Evaluate, FixedModelConfusionMatrixIsKnown) {
  Model m(std::vector<int>{31});
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 0, 2));
  m.SetStats({Emotion::kFear, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 10, 2));
  const auto rows = TwoClassRows();
  const EvalResult r = EvaluateModel(m, "m", rows, ColumnSelection({31}, {31}, "x"), {});
  EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kJoy), static_cast<int>(Emotion::kJoy)), 10);
  EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kJoy), static_cast<int>(Emotion::kFear)), 1);
  EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kFear), static_cast<int>(Emotion::kJoy)), 2);
  EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kFear), static_cast<int>(Emotion::kFear)), 10);
  const EvalReport report = Summarize(r, rows, "fixed", {}, 0, 0, 1);
  EXPECT_DOUBLE_EQ(report.accuracy, 20.0 / 23);
  EXPECT_EQ(report.subjects, 13u);
  EXPECT_EQ(report.classes, (std::vector<Emotion>{Emotion::kFear, Emotion::kJoy}));
}

TEST(Evaluate, CrossValidationTrainsOnTheOtherFoldsOnly) {
  const auto rows = TwoClassRows();
  CvOptions o;
  o.leave_one_subject_out = true;
  const EvalResult r = CrossValidate(rows, {31}, o);
  EXPECT_EQ(r.folds_per_repeat, 13);
  EXPECT_EQ(r.predictions.size(), rows.size());
  // The three odd rows are misclassified; the others are right.
  EXPECT_EQ(r.confusion.correct(), 20);
  for (const auto& p : r.predictions) EXPECT_EQ(p.fold, r.folds[0][p.row]);
}

// Cross-database by hand: trained on joy {0.8, 1, 1.2} and sadness {-0.8,
// -1, -1.2} of one FAP (equal spreads, uniform priors: the boundary is 0),
// tested on four rows of other people, two on the wrong side of 0.
std::vector<FapRow> HandRows(const std::vector<std::tuple<const char*, Emotion, double>>& rows) {
  std::vector<FapRow> out;
  for (const auto& [subject, e, v] : rows) {
    FapRow r;
    r.id = std::string(subject) + "-" + std::to_string(out.size());
    r.subject = subject;
    r.emotion = e;
    r.intensity = Intensity::kStrong;
    r.values = Eigen::VectorXd::Constant(1, v);
    out.push_back(r);
  }
  return out;
}

TEST(CrossDatabase, TrainsOnOneSetAndTestsOnTheOtherByHand) {
  const auto train = HandRows({{"a", Emotion::kJoy, 0.8}, {"b", Emotion::kJoy, 1.0}, {"c", Emotion::kJoy, 1.2},
                               {"a", Emotion::kSadness, -0.8}, {"b", Emotion::kSadness, -1.0}, {"c", Emotion::kSadness, -1.2}});
  const auto test = HandRows({{"x", Emotion::kJoy, 0.5}, {"y", Emotion::kSadness, -0.3}, {"x", Emotion::kJoy, -0.2}, {"y", Emotion::kSadness, 0.1}});
  for (Covariance c : {Covariance::kDiagonal, Covariance::kShared}) {
    ClassifierOptions o;
    o.covariance = c;
    const EvalResult r = CrossDatabase(train, {31}, test, {31}, o, "train.csv");
    EXPECT_EQ(r.predictions.size(), 4u) << Name(c);
    EXPECT_EQ(r.confusion.correct(), 2) << Name(c);
    EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kJoy), static_cast<int>(Emotion::kSadness)), 1) << Name(c);
    EXPECT_EQ(r.confusion.counts()(static_cast<int>(Emotion::kSadness), static_cast<int>(Emotion::kJoy)), 1) << Name(c);
    EXPECT_TRUE(r.notes.empty()) << r.notes.front();
  }
  // A subject in both sets is said.
  const auto overlap = HandRows({{"a", Emotion::kJoy, 0.9}});
  const EvalResult r = CrossDatabase(train, {31}, overlap, {31}, {}, "train.csv");
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("1 subject(s) of the test data are in the training data too (e.g. a)"), std::string::npos) << r.notes[0];
  // Another reference than the training data's is refused, naming the sample.
  auto free = test;
  free[1].reference = Reference::kMeanNeutral;
  ExpectInputError([&] { CrossDatabase(train, {31}, free, {31}, {}, "train.csv"); }, {"sample y-1", "mean-neutral"});
}

TEST(CliEvaluate, TrainOnOneTableTestOnEachOtherWithTheProtocolNamed) {
  TempDir dir;
  const std::string header = "id,subject,emotion,intensity,gender,f31_raise_l_i_eyebrow\n";
  test::WriteText(dir / "a.csv", header + "1,a,joy,strong,,0.8\n2,b,joy,strong,,1\n3,c,joy,strong,,1.2\n4,a,sadness,strong,,-0.8\n5,b,sadness,strong,,-1\n6,c,sadness,strong,,-1.2\n");
  test::WriteText(dir / "b.csv", header + "1,x,joy,strong,,0.5\n2,y,sadness,strong,,-0.3\n3,x,joy,strong,,-0.2\n4,y,sadness,strong,,0.1\n");
  test::WriteText(dir / "c.csv", header + "1,z,joy,strong,,2\n2,w,sadness,strong,,-2\n");
  const auto r = RunCli({"evaluate", "--train", dir / "a.csv", "--test", dir / "b.csv", "--test", dir / "c.csv", "--json", dir / "r.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cross-database: trained on " + (dir / "a.csv") + " (6 labelled samples), tested on " + (dir / "b.csv") + " (4 labelled samples)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accuracy 0.5000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tested on " + (dir / "c.csv") + " (2 labelled samples)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accuracy 1.0000"), std::string::npos) << r.out;
  // One JSON per test set, named after it.
  const auto b = nlohmann::json::parse(test::ReadAll(dir / "r-b.json"));
  const auto c = nlohmann::json::parse(test::ReadAll(dir / "r-c.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
  EXPECT_NE(b.dump().find("tested on"), std::string::npos);
  EXPECT_NE(c.dump().find("c.csv"), std::string::npos);
  // Flags of cross-validation do not go with it; --test needs --train.
  EXPECT_EQ(RunCli({"evaluate", "--train", dir / "a.csv", "--test", dir / "b.csv", "--loso"}).status, 2);
  EXPECT_EQ(RunCli({"evaluate", "--train", dir / "a.csv"}).status, 2);
  EXPECT_EQ(RunCli({"evaluate", dir / "a.csv", "--test", dir / "b.csv"}).status, 2);
}

// --covariance rda beside shared on the same folds; its blend only with it, in (0, 1].
TEST(CliEvaluate, RdaIsComparedWithSharedAndItsBlendNeedsIt) {
  const std::string data = kRepo + "/data/synthetic-ckplus/synthetic-manifest.csv";
  const auto r = RunCli({"evaluate", data, "--folds", "4", "--covariance", "shared,rda", "--rda-alpha", "0.75"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("a covariance per class shrunk toward the shared one (RDA, alpha 0.75)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("comparison: shared accuracy"), std::string::npos) << r.out;
  const auto alone = RunCli({"evaluate", data, "--folds", "4", "--rda-alpha", "0.75"});
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("--rda-alpha is the blend of --covariance rda"), std::string::npos) << alone.err;
  EXPECT_EQ(RunCli({"classify", data, "--covariance", "rda", "--rda-alpha", "0"}).status, 2);
  EXPECT_EQ(RunCli({"classify", data, "--covariance", "rda", "--format", "csv"}).status, 0);
}

TEST(CliEvaluate, ReportsParseAgreeAndRepeatWithTheSameSeed) {
  TempDir dir;
  const std::vector<std::string> base = {"evaluate", "--synthetic", kRepo + "/models/ckplus-strong.json", "--per-class", "30", "--subjects", "15",
                                         "--noise", "3", "--repeats", "2", "--seed", "5", "--folds", "5"};
  auto args = base;
  for (const std::string& extra : std::vector<std::string>{"--json", dir / "r.json", "--csv", dir / "r.csv", "--plot", dir / "cm.png", "--folds-out", dir / "folds.csv"}) args.push_back(extra);
  const auto r = RunCli(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5-fold cross-validation grouped by subject, stratified by emotion, repeated 2 times"), std::string::npos) << r.out;
  const auto again = RunCli(base);
  EXPECT_EQ(again.out, r.out);  // the same seed gives the same report
  auto other = base;
  other[other.size() - 3] = "6";
  EXPECT_NE(RunCli(other).out, r.out);

  const auto json = nlohmann::json::parse(test::ReadAll(dir / "r.json"));
  const double accuracy = json["metrics"]["accuracy"].get<double>();
  char text[32];
  std::snprintf(text, sizeof text, "accuracy %.4f", accuracy);
  EXPECT_NE(r.out.find(text), std::string::npos) << text << "\n" << r.out;
  EXPECT_EQ(json["predictions"].size(), 2u * 180u);
  int correct = 0;
  for (const auto& p : json["predictions"]) correct += p["true"] == p["predicted"];
  EXPECT_NEAR(correct / 360.0, accuracy, 1e-12);
  // The CSV holds the same numbers.
  const std::string csv = test::ReadAll(dir / "r.csv");
  const auto at = csv.find("metric,accuracy,,");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(csv.substr(at + 17)), accuracy, 1e-12);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1 + static_cast<long>(json["metrics"].size() - 1) + 6 * (3 + 6) + 360);  // header, the software line, metrics, predictions
  const double macro = json["metrics"]["macro_f1"].get<double>();
  std::snprintf(text, sizeof text, "macro-F1 %.4f", macro);
  EXPECT_NE(r.out.find(text), std::string::npos);
  // The heat map.
  const cv::Mat png = cv::imread(dir / "cm.png");
  ASSERT_FALSE(png.empty());
  EXPECT_GE(png.cols, 170 + 6 * 90 + 140);
  EXPECT_EQ(png.rows, 130 + 6 * 90 + 40);
  cv::Scalar mean, sd;
  cv::meanStdDev(png, mean, sd);
  EXPECT_GT(sd[1], 20.0);
  // The folds file: every sample, grouped by subject.
  const std::string folds = test::ReadAll(dir / "folds.csv");
  EXPECT_EQ(folds.rfind("repeat,id,subject,fold\n", 0), 0u);
  EXPECT_EQ(std::count(folds.begin(), folds.end(), '\n'), 1 + 360);
}

TEST(CliEvaluate, FoldsInReproducesFoldsOut) {
  TempDir dir;
  const std::vector<std::string> base = {"evaluate", "--synthetic", kRepo + "/models/ckplus-strong.json", "--per-class", "12", "--subjects", "12", "--noise", "4"};
  auto out_args = base;
  out_args.insert(out_args.end(), {"--folds-out", dir / "f.csv", "--json", dir / "a.json"});
  ASSERT_EQ(RunCli(out_args).status, 0);
  auto in_args = base;
  in_args.insert(in_args.end(), {"--folds-in", dir / "f.csv", "--json", dir / "b.json"});
  const auto r = RunCli(in_args);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = nlohmann::json::parse(test::ReadAll(dir / "a.json")), b = nlohmann::json::parse(test::ReadAll(dir / "b.json"));
  EXPECT_EQ(a["predictions"], b["predictions"]);
  // A fold file that lacks samples is an error naming it.
  std::string f = test::ReadAll(dir / "f.csv");
  test::WriteText(dir / "g.csv", f.substr(0, f.find('\n', f.find('\n') + 1) + 1));
  auto bad = base;
  bad.insert(bad.end(), {"--folds-in", dir / "g.csv"});
  const auto e = RunCli(bad);
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.err.find(dir / "g.csv: expected a fold for every sample; missing for 71 ids"), std::string::npos) << e.err;
}

TEST(CliEvaluate, BadRequestsAreClear) {
  TempDir dir;
  EXPECT_EQ(RunCli({"evaluate", "--no-train"}).status, 2);
  EXPECT_EQ(RunCli({"evaluate", "--synthetic", kRepo + "/models/ckplus-strong.json", "--folds", "1"}).status, 2);
  const auto few = RunCli({"evaluate", "--synthetic", kRepo + "/models/ckplus-strong.json", "--per-class", "3", "--subjects", "3"});
  EXPECT_EQ(few.status, 0) << few.err;
  EXPECT_NE(few.out.find("note: only 3 subjects for 10 folds: fell back to leave-one-subject-out"), std::string::npos) << few.out;
  const auto fixed = RunCli({"evaluate", kRepo + "/data/synthetic-ckplus/synthetic-manifest.csv", "--model", kRepo + "/models/ckplus-strong.json", "--no-train"});
  EXPECT_EQ(fixed.status, 0) << fixed.err;
  EXPECT_NE(fixed.out.find("samples 48, subjects 8"), std::string::npos) << fixed.out;
}

TEST(Calibration, LogLossBrierAndEceOfHandComputedPredictions) {
  const auto prediction = [](Emotion top, std::initializer_list<std::pair<Emotion, double>> p) {
    Prediction out;
    out.emotion = top;
    for (const auto& [e, v] : p) out.posterior[static_cast<std::size_t>(e)] = v;
    return out;
  };
  const Prediction a = prediction(Emotion::kJoy, {{Emotion::kJoy, 0.8}, {Emotion::kAnger, 0.2}});    // right, top 0.8
  const Prediction b = prediction(Emotion::kJoy, {{Emotion::kJoy, 0.6}, {Emotion::kAnger, 0.4}});    // truth anger: wrong, top 0.6
  const Prediction c = prediction(Emotion::kFear, {{Emotion::kFear, 1.0}});                          // right, top 1 (last bin)
  const Calibration cal = Calibrate({Emotion::kJoy, Emotion::kAnger, Emotion::kFear}, {&a, &b, &c});
  EXPECT_NEAR(cal.log_loss, (-std::log(0.8) - std::log(0.4)) / 3, 1e-12);
  EXPECT_NEAR(cal.brier, (0.04 + 0.04 + 0.36 + 0.36) / 3, 1e-12);
  EXPECT_NEAR(cal.ece, (0.2 + 0.6) / 3, 1e-12);
  EXPECT_EQ(cal.bin_count[8], 1u);
  EXPECT_EQ(cal.bin_count[6], 1u);
  EXPECT_EQ(cal.bin_count[9], 1u);
  EXPECT_EQ(cal.bin_accuracy[6], 0.0);
  // A posterior of 0 for the truth is clipped at 1e-15, as scikit-learn's log_loss.
  const Prediction d = prediction(Emotion::kJoy, {{Emotion::kJoy, 1.0}});
  EXPECT_NEAR(Calibrate({Emotion::kSadness}, {&d}).log_loss, -std::log(1e-15), 1e-9);
}

TEST(Calibration, McNemarExactTestByHand) {
  // b = 1 right only for the first, c = 5 only for the second: 2 (C(6,0) + C(6,1)) / 2^6.
  const std::vector<bool> first = {true, false, false, false, false, false, true, false};
  const std::vector<bool> second = {false, true, true, true, true, true, true, false};
  const McNemar m = McNemarExact(first, second);
  EXPECT_EQ(m.only_first, 1u);
  EXPECT_EQ(m.only_second, 5u);
  EXPECT_NEAR(m.p_value, 2.0 * 7 / 64, 1e-14);
  EXPECT_EQ(McNemarExact({true, false}, {true, false}).p_value, 1.0);  // no discordant pair
  EXPECT_NEAR(McNemarExact(std::vector<bool>(10, true), std::vector<bool>(10, false)).p_value, 2.0 / 1024, 1e-15);
}

TEST(CliEvaluate, SeveralCovariancesOnTheSameFoldsWithMcNemarAndCalibration) {
  TempDir dir;
  const auto r = RunCli({"evaluate", "--synthetic", kRepo + "/models/ckplus.json", "--per-class", "40", "--subjects", "16", "--covariance", "diagonal,shared",
                         "--json", dir / "r.json", "--plot", dir / "cm.png", "--plot-calibration", dir / "cal.png", "--csv", dir / "r.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("classifier: Gaussian naive Bayes (diagonal covariance)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("classifier: Gaussian Bayes, one covariance per intensity"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("McNemar's exact test p = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  mild: log-loss "), std::string::npos) << r.out;  // the data has mild and strong samples
  const auto json = nlohmann::json::parse(test::ReadAll(dir / "r.json"));
  ASSERT_EQ(json["evaluations"].size(), 2u);
  const auto& diag = json["evaluations"][0];
  const auto& shared = json["evaluations"][1];
  EXPECT_EQ(diag["covariance"], "diagonal");
  EXPECT_EQ(shared["covariance"], "shared");
  // The same folds: the same samples in the same folds.
  ASSERT_EQ(diag["predictions"].size(), shared["predictions"].size());
  std::size_t b = 0, c = 0;
  for (std::size_t k = 0; k < diag["predictions"].size(); ++k) {
    const auto& p = diag["predictions"][k];
    const auto& q = shared["predictions"][k];
    ASSERT_EQ(p["id"], q["id"]);
    ASSERT_EQ(p["fold"], q["fold"]);
    b += p["predicted"] == p["true"] && q["predicted"] != q["true"];
    c += p["predicted"] != p["true"] && q["predicted"] == q["true"];
  }
  // The exact binomial tail, summed here term by term.
  double tail = 0, term = std::pow(0.5, static_cast<double>(b + c));
  for (std::size_t k = 0; k <= std::min(b, c); ++k) {
    tail += term;
    term *= static_cast<double>(b + c - k) / static_cast<double>(k + 1);
  }
  const auto& cmp = json["comparisons"][0];
  EXPECT_EQ(cmp["right_only_first"].get<std::size_t>(), b);
  EXPECT_EQ(cmp["right_only_second"].get<std::size_t>(), c);
  EXPECT_NEAR(cmp["mcnemar_exact_p"].get<double>(), std::min(1.0, 2 * tail), 1e-12);
  // Correlated FAPs (drawn from the full Gaussian): the shared covariance is better and better calibrated.
  EXPECT_GT(shared["metrics"]["accuracy"].get<double>(), diag["metrics"]["accuracy"].get<double>() + 0.05);
  EXPECT_LT(shared["metrics"]["log_loss"].get<double>(), diag["metrics"]["log_loss"].get<double>());
  for (const std::string f : {"cm-diagonal.png", "cm-shared.png", "cal.png"}) EXPECT_FALSE(cv::imread(dir / f).empty()) << f;
  EXPECT_FALSE(test::fs::exists(dir / "cm.png"));
  const std::string csv = test::ReadAll(dir / "r.csv");
  EXPECT_NE(csv.find("\ncomparison,mcnemar_exact_p,,"), std::string::npos);
  EXPECT_NE(csv.find(",diagonal\n"), std::string::npos);
  // One covariance per classify run; a list is for evaluate.
  EXPECT_EQ(RunCli({"classify", kRepo + "/data/synthetic-ckplus/synthetic-manifest.csv", "--covariance", "diagonal,shared"}).status, 2);
  EXPECT_EQ(RunCli({"evaluate", "--synthetic", kRepo + "/models/ckplus.json", "--covariance", "full"}).status, 2);
  // A model without scatter matrices cannot give the shared covariance.
  const auto paper = RunCli({"evaluate", "--synthetic", kRepo + "/models/paper-table2.json", "--no-train", "--model", kRepo + "/models/paper-table2.json",
                             "--covariance", "shared", "--per-class", "5", "--subjects", "5"});
  EXPECT_EQ(paper.status, 1);
  EXPECT_NE(paper.err.find("paper-table2.json: the model has no scatter matrices"), std::string::npos) << paper.err;
}

}  // namespace
}  // namespace fapbayes
