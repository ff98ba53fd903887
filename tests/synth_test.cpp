#include <gtest/gtest.h>

#include <cmath>

#include "classify/naive_bayes.hpp"
#include "landmarks/dataset.hpp"
#include "measure/measure.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "synth/dataset_synth.hpp"
#include "synth/face_synth.hpp"
#include "synth/sampler.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;

const std::string kRepo = FAPBAYES_SOURCE_DIR;
Model Ck() { return ReadModel(kRepo + "/models/ckplus-strong.json"); }
Model Paper() { return ReadModel(kRepo + "/models/paper-table2.json"); }
Model Default() { return ReadModel(kRepo + "/models/ckplus.json"); }
NeutralFace Face() { return ReadNeutralFace(kRepo + "/data/neutral-face.csv"); }

TEST(Random, IsTheStandardEngineWithFixedTransforms) {
  // The standard fixes mt19937_64's 10000th output for the default seed.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ULL);
  Random a(42), b(42), c(43);
  double sum = 0, sq = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    sum += x;
    sq += x * x;
  }
  EXPECT_NE(Random(42).Normal(), c.Normal());
  EXPECT_NEAR(sum / 20000, 0.0, 0.03);  // 4 standard errors
  EXPECT_NEAR(sq / 20000, 1.0, 0.04);
  const double u = Random(7).Uniform();
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

TEST(Synth, SamplerUsesTheCellsAndTheVariationRanges) {
  const Model m = Paper();
  const FapDistribution d = DistributionFor(m, Emotion::kJoy, Gender::kFemale, Intensity::kMild, "paper");
  const int c12 = m.Column(12);
  EXPECT_EQ(d.mean[c12], 179);
  EXPECT_EQ(d.sd[c12], 83);
  EXPECT_EQ(d.mean[m.Column(31)], 0);  // * in Table 2: no movement
  Random rng(3);
  bool outside = false;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd x = SampleFaps(d, rng, true);
    EXPECT_GE(x[c12], 179 - 83);
    EXPECT_LE(x[c12], 179 + 83);
    const Eigen::VectorXd y = SampleFaps(d, rng, false);
    outside = outside || y[c12] < 179 - 83 || y[c12] > 179 + 83;
  }
  EXPECT_TRUE(outside);  // untruncated draws do leave the range
  ExpectInputError([&] { DistributionFor(Ck(), Emotion::kJoy, Gender::kUnknown, Intensity::kMild, "ck.json"); }, {"ck.json", "joy at intensity mild"});
}

TEST(Synth, ExtractGivesBackTheSampledFapsWithoutAndWithPose) {
  const Model m = Ck();
  for (bool pose : {false, true}) {
    SynthOptions o;
    o.per_class = 5;
    o.subjects = 3;
    o.pose = pose;
    o.seed = 11;
    double worst = 0;
    int n = 0;
    GenerateSamples(m, Face(), o, "ck", [&](const SynthSample& s) {
      const auto measured = MeasureFaps(s.neutral, s.expressive, MeasureOptions{}, s.id).values;
      worst = std::max(worst, (measured - s.faps).cwiseAbs().maxCoeff());
      ++n;
    });
    EXPECT_EQ(n, 30);
    EXPECT_LT(worst, 1e-6) << (pose ? "with pose" : "without pose");
  }
}

TEST(Synth, DatasetOnDiskRoundTripsThroughEveryFormat) {
  TempDir dir;
  const Model m = Ck();
  for (const char* format : {"ckplus", "pts", "fp"}) {
    SynthOptions o;
    o.per_class = 2;
    o.subjects = 2;
    o.seed = 5;
    o.pose = true;
    o.format = ParseSynthFormat(format);
    const std::string out = dir / format;
    EXPECT_EQ(WriteSyntheticDataset(m, Face(), o, "ck", out, false), 12u);
    std::vector<Eigen::VectorXd> drawn;
    GenerateSamples(m, Face(), o, "ck", [&](const SynthSample& s) { drawn.push_back(s.faps); });
    auto reader = DatasetReader::Open(out + "/" + kSyntheticManifest);
    std::size_t k = 0;
    SampleRef ref;
    while (reader->Next(ref)) {
      const Sample s = LoadSample(ref);
      const auto values = MeasureFaps(s.neutral, s.expressive, MeasureOptions{}, ref.id).values;
      EXPECT_LT((values - drawn[k]).cwiseAbs().maxCoeff(), 1e-6) << format << " " << ref.id;
      ++k;
    }
    EXPECT_EQ(k, 12u);
  }
  // An existing folder is not overwritten without being asked to.
  SynthOptions o;
  ExpectInputError([&] { WriteSyntheticDataset(m, Face(), o, "ck", dir / "pts", false); }, {"exists"});
}

TEST(Synth, TheSameSeedGivesTheSameDataset) {
  SynthOptions o;
  o.per_class = 3;
  o.noise = 0.5;
  o.pose = true;
  o.seed = 99;
  std::vector<Eigen::Matrix2Xd> a, b, c;
  GenerateSamples(Ck(), Face(), o, "ck", [&](const SynthSample& s) { a.push_back(s.expressive.points); });
  GenerateSamples(Ck(), Face(), o, "ck", [&](const SynthSample& s) { b.push_back(s.expressive.points); });
  o.seed = 100;
  GenerateSamples(Ck(), Face(), o, "ck", [&](const SynthSample& s) { c.push_back(s.expressive.points); });
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// The accuracy of classifying, with the model itself, landmark data made from
// that model equals (within sampling error) the Bayes rate of the model,
// estimated by Monte Carlo on FAP vectors drawn from it directly.
TEST(Synth, ClassifyingSynthesizedLandmarksReachesTheMonteCarloBayesRate) {
  for (const Model& m : {Ck(), Paper(), Default()}) {
    const auto classifier = MakeClassifier(m, {});
    const Classifier& nb = *classifier;
    Random rng(2024);
    int right = 0, total = 0;
    for (Emotion e : m.Emotions()) {
      for (Intensity i : kCellIntensities) {
        if (!m.FindCell({e, CellGender::kMixt, i})) continue;
        const FapDistribution d = DistributionFor(m, e, Gender::kUnknown, i, "m");
        for (int k = 0; k < 4000; ++k) {
          right += nb.Classify(SampleFaps(d, rng, false), Gender::kUnknown, i).emotion == e;
          ++total;
        }
      }
    }
    const double bayes = static_cast<double>(right) / total;
    SynthOptions o;
    o.per_class = 300;
    o.subjects = 30;
    o.gender = Gender::kUnknown;
    o.pose = true;
    o.seed = 8;
    int synth_right = 0, synth_total = 0;
    GenerateSamples(m, Face(), o, "m", [&](const SynthSample& s) {
      const auto x = MeasureFaps(s.neutral, s.expressive, MeasureOptions{}, s.id).values;
      synth_right += nb.Classify(x, s.gender, s.intensity).emotion == s.emotion;
      ++synth_total;
    });
    const double accuracy = static_cast<double>(synth_right) / synth_total;
    const double tolerance = 4 * std::sqrt(std::max(bayes * (1 - bayes), 1e-4) / synth_total) + 4 * std::sqrt(std::max(bayes * (1 - bayes), 1e-4) / total);
    std::cout << m.provenance.source.substr(0, 20) << ": Monte Carlo Bayes rate " << bayes << ", synthetic landmark accuracy " << accuracy
              << " (tolerance " << tolerance << ")\n";
    EXPECT_NEAR(accuracy, bayes, tolerance);
  }
}

// A model with scatter matrices draws correlated FAPs: the sample
// covariance of many draws is the shrunk shared covariance, computed here
// from the model's scatter matrices by hand (pooled, OAS as in
// ckplus-2/README.md), not by the library.
TEST(Synth, FullGaussianDrawsHaveTheSharedShrunkCovariance) {
  const Model m = Default();
  Eigen::MatrixXd pooled = Eigen::MatrixXd::Zero(33, 33);
  double dof = 0;
  for (const auto& [key, cell] : m.cells()) {
    if (key.intensity != Intensity::kStrong) continue;
    pooled += *m.FindScatter(key);
    dof += (*cell[0]).n - 1;
  }
  pooled /= dof;
  const Eigen::VectorXd sd = pooled.diagonal().cwiseSqrt();
  const Eigen::MatrixXd r = sd.cwiseInverse().asDiagonal() * pooled * sd.cwiseInverse().asDiagonal();
  const double alpha = r.array().square().mean();
  const double rho = std::min(1.0, (alpha + 1) / ((dof + 1) * (alpha - 1.0 / 33)));
  const FapDistribution d = DistributionFor(m, Emotion::kJoy, Gender::kUnknown, Intensity::kStrong, "m");
  Random rng(5);
  const int n = 40000;
  Eigen::MatrixXd x(n, 33);
  for (int k = 0; k < n; ++k) x.row(k) = SampleFaps(d, rng, false).transpose();
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::MatrixXd cov = centred.transpose() * centred / (n - 1);
  const int a = m.Column(12), b = m.Column(13);  // raise_l_cornerlip, raise_r_cornerlip
  const double expected = (1 - rho) * r(a, b);
  EXPECT_GT(expected, 0.85);
  EXPECT_NEAR(cov(a, b) / std::sqrt(cov(a, a) * cov(b, b)), expected, 0.01);
  for (int f = 0; f < 33; ++f) {
    EXPECT_NEAR(std::sqrt(cov(f, f)), sd[f], 0.02 * sd[f]) << f;
    EXPECT_NEAR(mean[f], (*(*m.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}))[static_cast<std::size_t>(f)]).mean, 0.03 * sd[f]) << f;
  }
}

// Identity variation from the neutral face's principal modes is coherent:
// the two ends of the jaw line (points 0 and 16) move apart together, as
// the modes' covariance says (x0 ~ x16 correlate at -0.46 by the shipped
// modes; independent per-point draws give about 0).
TEST(Synth, NeutralFacesFromTheModesVaryCoherently) {
  const auto correlation = [](const NeutralFace& face) {
    Random rng(3);
    FaceOptions fo;
    fo.face_size = 230;  // ES0 = 100 pixels: the face's own frame, moved to fo.centre
    const int n = 4000;
    Eigen::ArrayXd x0(n), x16(n);
    for (int k = 0; k < n; ++k) {
      const LandmarkSet s = SynthesizeNeutral(face, fo, rng);
      x0[k] = s.points(0, 0);
      x16[k] = s.points(0, 16);
    }
    const Eigen::ArrayXd a = x0 - x0.mean(), b = x16 - x16.mean();
    return (a * b).sum() / std::sqrt((a * a).sum() * (b * b).sum());
  };
  NeutralFace face = Face();
  ASSERT_EQ(face.modes.cols(), 12);
  EXPECT_NEAR(correlation(face), -0.46, 0.08);
  face.modes.resize(0, 0);
  EXPECT_NEAR(correlation(face), 0.0, 0.08);
}

// Training on many synthetic samples recovers the model's means and sds
// within their confidence intervals (4 standard errors: a false alarm in
// one of the 198 checks has probability about 1%).
TEST(Synth, TrainingOnALargeSyntheticSetRecoversTheModel) {
  const Model m = Ck();
  SynthOptions o;
  o.per_class = 2000;
  o.subjects = 50;
  o.seed = 21;
  Trainer trainer(m.faps());
  GenerateSamples(m, Face(), o, "ck", [&](const SynthSample& s) {
    trainer.Add(s.emotion, s.gender, s.intensity, MeasureFaps(s.neutral, s.expressive, MeasureOptions{}, s.id).values);
  });
  const Model learned = trainer.Finish({});
  int checks = 0;
  for (const auto& [key, cell] : m.cells()) {
    const auto& got = *learned.FindCell(key);
    for (std::size_t c = 0; c < cell.size(); ++c) {
      const double n = got[c]->n, sd = cell[c]->sd;
      EXPECT_EQ(n, 2000);
      EXPECT_NEAR(got[c]->mean, cell[c]->mean, 4 * sd / std::sqrt(n)) << ToString(key) << " " << c;
      EXPECT_NEAR(got[c]->sd, sd, 4 * sd / std::sqrt(2 * (n - 1))) << ToString(key) << " " << c;
      ++checks;
    }
  }
  EXPECT_EQ(checks, 198);
}

TEST(CliSynth, WritesADatasetThatClassifyReads) {
  TempDir dir;
  auto r = test::RunCli({"synth", "--out", dir / "d", "--per-class", "4", "--subjects", "2", "--seed", "3", "--model", kRepo + "/models/paper-table2.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 8 synthetic samples"), std::string::npos) << r.err;  // 2 emotions x 4
  const std::string manifest = test::ReadAll(dir / "d/synthetic-manifest.csv");
  EXPECT_NE(manifest.find(",female,"), std::string::npos);
  EXPECT_NE(manifest.find(",male,"), std::string::npos);
  EXPECT_NE(manifest.find(",mild,"), std::string::npos);
  r = test::RunCli({"classify", dir / "d/synthetic-manifest.csv", "--model", kRepo + "/models/paper-table2.json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("of 8 labelled samples"), std::string::npos) << r.err;
  const auto exists = test::RunCli({"synth", "--out", dir / "d"});
  EXPECT_EQ(exists.status, 2);  // a usage error: the folder exists
  EXPECT_NE(exists.err.find("--force"), std::string::npos) << exists.err;
  EXPECT_EQ(test::RunCli({"synth", "--out", dir / "e", "--format", "svg"}).status, 2);
  EXPECT_EQ(test::RunCli({"synth", "--out", dir / "e", "--intensity", "mild", "--model", kRepo + "/models/ckplus-strong.json"}).status, 1);  // no mild cells
  EXPECT_FALSE(test::fs::exists(dir / "e"));
}

}  // namespace
}  // namespace fapbayes
