// Behaviour through the evaluation and the command line, against hand
// reasoning: a cross-validation whose outcome changes if the test fold
// leaks into training, and the classify summary counting failed rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "eval/cross_validation.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

// Leave-one-subject-out where one subject holds every fear sample: a fold
// that tests that subject has no fear in training, so fear is never
// predicted for it. Training on the test fold too would predict fear (the
// samples sit far from the others).
TEST(ClassifierPolicy, CrossValidationNeverTrainsOnTheTestFold) {
  std::vector<FapRow> rows;
  for (int s = 0; s < 8; ++s) {
    for (int k = 0; k < 4; ++k) {
      const Emotion e = k % 2 ? Emotion::kJoy : Emotion::kSadness;
      rows.push_back({"s" + std::to_string(s) + "_" + std::to_string(k), "s" + std::to_string(s), e, Intensity::kStrong, Gender::kUnknown, Reference::kOwnNeutral,
                      Eigen::Vector2d(e == Emotion::kJoy ? 10.0 + k + s : -10.0 - k - s, 0.5 * k - s)});
    }
  }
  for (int k = 0; k < 3; ++k) {
    rows.push_back({"f" + std::to_string(k), "fearful", Emotion::kFear, Intensity::kStrong, Gender::kUnknown, Reference::kOwnNeutral, Eigen::Vector2d(500.0 + k, 400.0 - k)});
  }
  for (const auto covariance : {Covariance::kDiagonal, Covariance::kShared}) {
    CvOptions o;
    o.leave_one_subject_out = true;
    o.classifier.covariance = covariance;
    const EvalResult r = CrossValidate(rows, {12, 31}, o);
    int fear_rows = 0;
    for (const auto& p : r.predictions) {
      if (rows[p.row].subject != "fearful") continue;
      ++fear_rows;
      EXPECT_NE(p.prediction.emotion, Emotion::kFear) << Name(covariance);
      EXPECT_EQ(p.prediction.posterior[static_cast<int>(Emotion::kFear)], 0.0) << Name(covariance);
    }
    EXPECT_EQ(fear_rows, 3);
    // The other subjects are classified from the others' data: all right (the classes are far apart).
    EXPECT_EQ(r.confusion.correct(), 32) << Name(covariance);
  }
}

TEST(ClassifierPolicy, TheCliSummaryCountsRowsThatFailedClassification) {
  test::TempDir dir;
  std::ostringstream table;
  table << "id,subject,emotion,intensity,gender,f12_raise_l_cornerlip,f31_raise_l_i_eyebrow\n"
        << "a,s1,joy,strong,,10,0\nb,s1,joy,mild,,10,0\nc,s2,anger,strong,,-10,0\nd,s2,anger,mild,,-10,0\ne,s3,anger,strong,,-9,1\n";
  test::WriteText(dir / "t.csv", table.str());
  // A strong-only model of the two FAPs.
  test::WriteText(dir / "train.csv", "id,subject,emotion,intensity,gender,f12_raise_l_cornerlip,f31_raise_l_i_eyebrow\n"
                                     "1,x,joy,strong,,10,0\n2,x,joy,strong,,11,1\n3,y,joy,strong,,9,-1\n"
                                     "4,x,anger,strong,,-10,0\n5,y,anger,strong,,-11,1\n6,y,anger,strong,,-9,-1\n");
  ASSERT_EQ(test::RunCli({"train", dir / "train.csv", "-o", dir / "m.json"}).status, 0);
  const auto r = test::RunCli({"classify", dir / "t.csv", "--model", dir / "m.json", "--format", "csv"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("sample b: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sample d: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 of 5 samples failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 of 3 labelled samples correct"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 3) << r.out;
}

}  // namespace
}  // namespace fapbayes
