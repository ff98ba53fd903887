// Recognition without a neutral picture (issue 13): the mean-neutral
// measurement, the neutral class, the mean-neutral import, synthesis
// against the mean face, and classify on single frames and photographs.
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

#include "classify/classifier.hpp"
#include "detect/detect.hpp"
#include "render/render.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/measure.hpp"
#include "measure/neutral_face.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "synth/dataset_synth.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;

const std::string kRepo = FAPBAYES_SOURCE_DIR;

LandmarkSet MeanFace() { return MeanFaceLandmarks(ReadNeutralFace(kRepo + "/data/neutral-face.csv"), "mean face"); }

Eigen::Vector2d Mean(const Eigen::Matrix2Xd& p, int first, int last) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (int i = first; i <= last; ++i) m += p.col(i);
  return m / (last - first + 1);
}

// fap-measurement.md, typed in: FAP 3 open_jaw moves point 8 (FP 2.1) down
// by MNS; FAP 6 stretch_l_cornerlip point 64 (FP 2.4) to the subject's left
// (+x) by MW; FAP 12 raise_l_cornerlip the same point up (-y) by MNS;
// FAP 31 raise_l_i_eyebrow point 22 (FP 4.1) up by ENS. Units from the
// mean face: MNS0 = y(62) - y(33), MW0 = x(54) - x(48), ENS0 = y(33) - the
// mean y of the eye centres (points 36..41 and 42..47); unit = X0 / 1024.
TEST(MeanNeutral, AFaceBuiltFromTheMeanFaceMeasuresBackItsFapsUnderAnySimilarity) {
  const LandmarkSet mean = MeanFace();
  const Eigen::Matrix2Xd& p = mean.points;
  const double mns = (p(1, 62) - p(1, 33)) / 1024, mw = (p(0, 54) - p(0, 48)) / 1024;
  const double ens = (p(1, 33) - (Mean(p, 36, 41).y() + Mean(p, 42, 47).y()) / 2) / 1024;
  const std::map<int, double> faps = {{3, 180.0}, {6, -95.0}, {12, 240.0}, {31, 130.0}};
  Eigen::Matrix2Xd e = p;
  e(1, 8) += faps.at(3) * mns;
  e(0, 64) += faps.at(6) * mw;
  e(1, 64) -= faps.at(12) * mns;
  e(1, 22) -= faps.at(31) * ens;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  const MeasureOptions options;
  for (int trial = 0; trial < 20; ++trial) {
    const double angle = 0.4 * u(rng), scale = std::exp(1.5 * u(rng));
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    LandmarkSet expressive = mean;
    expressive.points = ((scale * r) * e).colwise() + Eigen::Vector2d(300 * u(rng), 200 * u(rng));
    const Eigen::VectorXd v = MeasureFaps(mean, expressive, options, "trial").values;
    for (std::size_t k = 0; k < options.faps.size(); ++k) {
      const int fap = options.faps[k];
      const double want = faps.count(fap) ? faps.at(fap) : 0.0;
      EXPECT_NEAR(v[static_cast<Eigen::Index>(k)], want, 1e-6) << "FAP " << fap << " trial " << trial;
    }
  }
}

TEST(MeanNeutral, TheMeanFaceAgainstItselfIsAllZerosAndNeutral) {
  const LandmarkSet mean = MeanFace();
  const Eigen::VectorXd v = MeasureFaps(mean, mean, MeasureOptions(), "mean").values;
  EXPECT_LT(v.cwiseAbs().maxCoeff(), 1e-9);
  const Model model = ReadModel(kRepo + "/models/ckplus-mean-neutral.json");
  EXPECT_EQ(model.provenance.reference, Reference::kMeanNeutral);
  for (const auto& c : {Covariance::kShared, Covariance::kDiagonal}) {
    ClassifierOptions o;
    o.covariance = c;
    const Prediction p = MakeClassifier(model, o)->Classify(v, Gender::kUnknown, Intensity::kUnknown);
    EXPECT_EQ(p.emotion, Emotion::kNeutral) << Name(c);
    EXPECT_EQ(p.intensity, Intensity::kNone);
    double sum = 0;
    for (double x : p.posterior) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // The own-neutral model has no neutral class: six posteriors, none for neutral.
  const Prediction six = MakeClassifier(ReadModel(kRepo + "/models/ckplus.json"), {})->Classify(v, Gender::kUnknown, Intensity::kUnknown);
  EXPECT_NE(six.emotion, Emotion::kNeutral);
  EXPECT_EQ(six.posterior[static_cast<std::size_t>(Emotion::kNeutral)], 0.0);
}

// Figures computed from ckplus-2/cells.csv and scatter.csv by hand (grep and
// a calculator): mean-neutral neutral/none FAP 12 n 106, mean 26.6734,
// scatter 4447824.209 (sd = sqrt(4447824.209 / 105) = 205.8160); joy/strong
// FAP 12 mean 406.5235, sd 205.9526; anger/mild FAP 31 mean -63.8981, sd 116.6068.
TEST(MeanNeutral, TheImporterReproducesTheCkplus2Figures) {
  FAPBAYES_REQUIRE_SHARED(shared);
  const Model m = ImportCkplus2(shared + "/reference/ckplus-2", "mean-neutral", {});
  EXPECT_EQ(m.provenance.reference, Reference::kMeanNeutral);
  EXPECT_EQ(m.cells().size(), 13u);  // six emotions x mild, strong + neutral
  const auto stat = [&](Emotion e, Intensity i, int fap) { return *(*m.FindCell({e, CellGender::kMixt, i}))[static_cast<std::size_t>(m.Column(fap))]; };
  EXPECT_EQ(stat(Emotion::kNeutral, Intensity::kNone, 12).n, 106);
  EXPECT_NEAR(stat(Emotion::kNeutral, Intensity::kNone, 12).mean, 26.6734, 1e-4);
  EXPECT_NEAR(stat(Emotion::kNeutral, Intensity::kNone, 12).m2, 4447824.209, 1e-3);
  EXPECT_NEAR(stat(Emotion::kNeutral, Intensity::kNone, 12).sd, 205.8160, 1e-3);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kStrong, 12).mean, 406.5235, 1e-4);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kStrong, 12).sd, 205.9526, 1e-3);
  EXPECT_NEAR(stat(Emotion::kAnger, Intensity::kMild, 31).mean, -63.8981, 1e-4);
  EXPECT_NEAR(stat(Emotion::kAnger, Intensity::kMild, 31).sd, 116.6068, 1e-3);
  EXPECT_EQ(m.counts().at({Emotion::kNeutral, Intensity::kNone}), 106);
  // The shipped model is this import, and round-trips through its file.
  const Model shipped = ReadModel(kRepo + "/models/ckplus-mean-neutral.json");
  EXPECT_NEAR((*shipped.FindScatter({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone}) -
               *m.FindScatter({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone})).cwiseAbs().maxCoeff(), 0.0, 1e-6);
  // The shared covariance pools the neutral cell with each intensity's six
  // (7 cells: 283 samples, 276 degrees of freedom).
  const PooledCovariance pooled = PoolCovariance(m, Intensity::kStrong, VarianceEstimate::kSample, "m");
  EXPECT_EQ(pooled.dof, 276);
  EXPECT_EQ(pooled.cells.size(), 7u);
}

// The Bayes rate of the model's own generative story, computed here with
// hand-written Gaussian densities: x ~ N(m_{e,i}, S_i), S_i the pooled
// within-cell covariance of intensity i (the 7 mixt cells' scatter / dof)
// OAS-shrunk as the README of ckplus-2 says, mild and strong in turn, and
// neutral N(m_n, S_strong).
TEST(MeanNeutral, SevenClassSyntheticDataIsRecognisedNearTheBayesRate) {
  const Model model = ReadModel(kRepo + "/models/ckplus-mean-neutral.json");
  const NeutralFace face = ReadNeutralFace(kRepo + "/data/neutral-face.csv");
  SynthOptions o;
  o.reference = Reference::kMeanNeutral;
  o.per_class = 300;
  o.subjects = 30;
  o.pose = true;
  o.seed = 5;
  const Eigen::Index F = model.num_faps();
  std::map<Intensity, Eigen::MatrixXd> sigma;
  for (Intensity i : {Intensity::kMild, Intensity::kStrong}) {
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(F, F);
    double dof = 0;
    for (const auto& [key, cell] : model.cells()) {
      if (key.intensity != i && key.intensity != Intensity::kNone) continue;
      s += *model.FindScatter(key);
      dof += (*cell[0]).n - 1;
    }
    s /= dof;
    const Eigen::VectorXd d = s.diagonal().cwiseSqrt();
    Eigen::MatrixXd r = d.cwiseInverse().asDiagonal() * s * d.cwiseInverse().asDiagonal();
    const double alpha = r.array().square().mean(), p = static_cast<double>(F);
    const double rho = std::min(1.0, (alpha + 1) / ((dof + 1) * (alpha - 1 / p)));
    r = (1 - rho) * r + rho * Eigen::MatrixXd::Identity(F, F);
    sigma[i] = d.asDiagonal() * r * d.asDiagonal();
  }
  const auto log_density = [&](const Eigen::VectorXd& x, Emotion e, Intensity cell, Intensity cov) {
    Eigen::VectorXd m(F);
    for (Eigen::Index f = 0; f < F; ++f) m[f] = (*(*model.FindCell({e, CellGender::kMixt, cell}))[static_cast<std::size_t>(f)]).mean;
    const Eigen::LLT<Eigen::MatrixXd> llt(sigma[cov]);
    const Eigen::MatrixXd l = llt.matrixL();
    return -0.5 * l.triangularView<Eigen::Lower>().solve(x - m).squaredNorm() - l.diagonal().array().log().sum();
  };
  std::size_t bayes = 0, fapbayes = 0, n = 0;
  const auto classifier = MakeClassifier(model, {});
  const LandmarkSet mean = MeanFaceLandmarks(face, "mean face");
  double worst_round_trip = 0;
  GenerateSamples(model, face, o, "model", [&](const SynthSample& s) {
    ++n;
    // The round trip: the single frame measured against the mean face gives the drawn FAPs.
    const Eigen::VectorXd measured = MeasureFaps(mean, s.expressive, MeasureOptions(), s.id).values;
    worst_round_trip = std::max(worst_round_trip, (measured - s.faps).cwiseAbs().maxCoeff());
    fapbayes += classifier->Classify(measured, Gender::kUnknown, Intensity::kUnknown).emotion == s.emotion;
    Emotion best = Emotion::kAnger;
    double top = -INFINITY;
    for (const auto& info : Emotions()) {
      double ll;
      if (info.emotion == Emotion::kNeutral) {
        ll = log_density(s.faps, info.emotion, Intensity::kNone, Intensity::kStrong);
      } else {
        const double a = log_density(s.faps, info.emotion, Intensity::kMild, Intensity::kMild);
        const double b = log_density(s.faps, info.emotion, Intensity::kStrong, Intensity::kStrong);
        ll = std::max(a, b) + std::log(0.5 * std::exp(a - std::max(a, b)) + 0.5 * std::exp(b - std::max(a, b)));
      }
      if (ll > top) top = ll, best = info.emotion;
    }
    bayes += best == s.emotion;
  });
  ASSERT_EQ(n, 7u * 300u);
  EXPECT_LT(worst_round_trip, 1e-6);
  const double acc = static_cast<double>(fapbayes) / static_cast<double>(n), rate = static_cast<double>(bayes) / static_cast<double>(n);
  EXPECT_GT(rate, 0.6);
  EXPECT_NEAR(acc, rate, 0.02) << "fapbayes " << acc << ", Bayes rate " << rate;
}

TEST(MeanNeutral, LabelsOfNearbyFacesNeverOverlap) {
  // Five faces side by side and one inside another: every label inside the image, none overlapping.
  const std::vector<cv::Rect> boxes = {{10, 30, 40, 40}, {45, 32, 40, 40}, {80, 28, 40, 40}, {115, 35, 40, 40}, {150, 30, 40, 40}, {20, 40, 20, 20}};
  const std::vector<cv::Size> sizes(boxes.size(), cv::Size(70, 14));
  const std::vector<cv::Rect> at = PlaceLabels(boxes, sizes, cv::Size(220, 200));
  ASSERT_EQ(at.size(), boxes.size());
  for (std::size_t a = 0; a < at.size(); ++a) {
    EXPECT_EQ((at[a] & cv::Rect(0, 0, 220, 200)), at[a]) << a;
    for (std::size_t b = a + 1; b < at.size(); ++b) EXPECT_EQ((at[a] & at[b]).area(), 0) << a << " " << b;
  }
  // A face right above another: the lower face's label goes where it covers no face (not just above its box).
  const std::vector<cv::Rect> stacked = {{50, 60, 40, 40}, {50, 5, 40, 50}};
  const auto placed = PlaceLabels(stacked, {cv::Size(30, 10), cv::Size(30, 10)}, cv::Size(200, 200));
  EXPECT_EQ((placed[0] & stacked[1]).area(), 0) << placed[0];
  EXPECT_EQ((placed[1] & stacked[0]).area(), 0) << placed[1];
  // A lone face gets its label just above its box.
  const auto one = PlaceLabels({{50, 60, 40, 40}}, {cv::Size(30, 10)}, cv::Size(200, 200));
  EXPECT_EQ(one[0], cv::Rect(50, 48, 30, 10));
}

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    rows.push_back(f);
  }
  return rows;
}

TEST(MeanNeutral, ClassifyImagesFindsEveryAnnotatedFaceAndDrawsEachPhoto) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!std::filesystem::exists(kDefaultPredictorPath)) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  TempDir dir;
  const std::string faces = shared + "/data/dlib-faces";
  const auto r = RunCli({"classify", "--images", faces, "--draw", dir / "draw", "-o", dir / "faces.csv"});
  EXPECT_EQ(r.status, 1) << r.err;  // a photograph without a face is reported, and so is the exit status (as detect's)
  EXPECT_NE(r.err.find("dogs.jpg: no face found"), std::string::npos) << r.err;
  const auto rows = CsvRows(test::ReadAll(dir / "faces.csv"));
  ASSERT_GT(rows.size(), 1u);
  const std::vector<std::string> header = {"image", "face", "left", "top", "width", "height", "score", "predicted", "intensity", "reference",
                                           "p_anger", "p_disgust", "p_fear", "p_joy", "p_sadness", "p_surprise", "p_neutral"};
  EXPECT_EQ(rows[0], header);
  std::map<std::string, std::vector<cv::Rect2d>> found;
  std::set<std::string> images;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), header.size());
    EXPECT_EQ(rows[k][9], "mean-neutral");
    double sum = 0;
    for (std::size_t c = 10; c < header.size(); ++c) sum += std::stod(rows[k][c]);
    EXPECT_NEAR(sum, 1.0, 1e-5) << k;  // 6 significant digits per posterior
    const std::string name = std::filesystem::path(rows[k][0]).filename().string();
    found[name].emplace_back(std::stod(rows[k][2]), std::stod(rows[k][3]), std::stod(rows[k][4]), std::stod(rows[k][5]));
    images.insert(std::filesystem::path(rows[k][0]).stem().string());
  }
  // Every face annotated in the imglab files is found: a detected box holds the centre of each.
  int annotated = 0, matched = 0;
  for (const char* xml : {"training_with_face_landmarks.xml", "testing_with_face_landmarks.xml"}) {
    for (const LandmarkSet& s : ReadLandmarkFile(faces + "/" + xml).sets) {
      ++annotated;
      const cv::Point2d centre(s.box->left + s.box->width / 2, s.box->top + s.box->height / 2);
      bool hit = false;
      for (const auto& b : found[std::filesystem::path(s.image).filename().string()]) hit = hit || b.contains(centre);
      matched += hit;
      EXPECT_TRUE(hit) << s.image << " box at " << centre;
    }
  }
  EXPECT_EQ(annotated, 43);
  EXPECT_EQ(matched, 43);
  for (const auto& stem : images) EXPECT_TRUE(std::filesystem::exists(dir / ("draw/" + stem + "_emotions.png"))) << stem;
  // A model of the other reference is refused before any work, and nothing is written.
  const auto wrong = RunCli({"classify", "--images", faces + "/2008_002506.jpg", "--model", kRepo + "/models/ckplus.json", "-o", dir / "wrong.csv"});
  EXPECT_EQ(wrong.status, 1);
  EXPECT_NE(wrong.err.find("own-neutral"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("mean-neutral"), std::string::npos) << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "wrong.csv"));
}

TEST(MeanNeutral, AManifestMixesSamplesWithAndWithoutANeutralFrame) {
  TempDir dir;
  const auto synth = RunCli({"synth", "--reference", "mean-neutral", "--out", dir / "single", "--per-class", "4", "--subjects", "2"});
  ASSERT_EQ(synth.status, 0) << synth.err;
  const auto pairs = RunCli({"synth", "--out", dir / "pairs", "--per-class", "3", "--subjects", "2"});
  ASSERT_EQ(pairs.status, 0) << pairs.err;
  // One manifest: the single frames (neutral column empty) and the pairs, paths made absolute.
  std::string manifest = "subject,emotion,intensity,gender,neutral,expressive,id\n";
  int singles = 0, with_neutral = 0;
  for (const auto& [folder, count] : {std::pair{dir / "single", &singles}, {dir / "pairs", &with_neutral}}) {
    const auto rows = CsvRows(test::ReadAll(folder + "/synthetic-manifest.csv"));
    for (std::size_t k = 1; k < rows.size(); ++k) {
      std::vector<std::string> f = rows[k];
      f.resize(7);
      if (!f[4].empty()) f[4] = folder + "/" + f[4];
      f[5] = folder + "/" + f[5];
      f[6] = (count == &singles ? "single_" : "pair_") + f[6];  // ids unique across the two datasets
      for (std::size_t c = 0; c < 7; ++c) manifest += f[c] + (c + 1 < 7 ? "," : "\n");
      ++*count;
    }
  }
  EXPECT_EQ(singles, 28);  // six emotions and neutral
  EXPECT_EQ(with_neutral, 18);
  test::WriteText(dir / "mixed.csv", manifest);
  const auto r = RunCli({"classify", dir / "mixed.csv", "--format", "csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = CsvRows(r.out);
  ASSERT_EQ(rows.size(), 1u + 28u + 18u);
  EXPECT_EQ(rows[0][4], "reference");
  EXPECT_EQ(rows[0].back(), "p_neutral");
  int mean = 0, own = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const bool single = k <= 28;  // the single frames come first
    mean += rows[k][4] == "mean-neutral";
    own += rows[k][4] == "own-neutral";
    // Rows with a neutral frame are classified by the six-class own-neutral model.
    if (!single) {
      EXPECT_EQ(rows[k].back(), "0") << rows[k][0];
    }
  }
  EXPECT_EQ(mean, 28);
  EXPECT_EQ(own, 18);
  // --classes six leaves neutral out: six posterior columns.
  const auto six = RunCli({"classify", dir / "mixed.csv", "--format", "csv", "--classes", "six"});
  ASSERT_EQ(six.status, 0) << six.err;
  EXPECT_EQ(CsvRows(six.out)[0].back(), "p_surprise");
  // Extract writes the reference of each row, and a single frame alone is a sample too.
  const auto extract = RunCli({"extract", dir / "mixed.csv"});
  ASSERT_EQ(extract.status, 0) << extract.err;
  EXPECT_EQ(CsvRows(extract.out)[0][5], "reference");
  const std::string frame = dir / "single/landmarks/synth001/synth001_joy_0001_expressive.pts";
  const auto one = RunCli({"classify", "--expressive", frame, "--format", "csv"});
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(CsvRows(one.out)[1][4], "mean-neutral");
  // A model measured with another measurement is refused, naming both: the explicit option is the usage error.
  const auto raw = RunCli({"classify", "--expressive", frame, "--measurement", "raw"});
  EXPECT_EQ(raw.status, 2);
  EXPECT_NE(raw.err.find("\"raw\""), std::string::npos) << raw.err;
  EXPECT_NE(raw.err.find("ckplus-reference"), std::string::npos) << raw.err;
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

TEST(MeanNeutral, EvaluateRefusesAMetricOfNothing) {
  TempDir dir;
  ASSERT_EQ(RunCli({"synth", "--reference", "mean-neutral", "--out", dir / "single", "--per-class", "3", "--subjects", "2"}).status, 0);
  // The fixed model of the other reference classifies nothing: an error, no accuracy.
  const auto wrong = RunCli({"evaluate", dir / "single/synthetic-manifest.csv", "--model", kRepo + "/models/ckplus.json", "--no-train"});
  EXPECT_EQ(wrong.status, 1);
  EXPECT_NE(wrong.err.find("no sample could be tested"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("own-neutral"), std::string::npos) << wrong.err;
  EXPECT_EQ(wrong.out.find("accuracy"), std::string::npos) << wrong.out;
  // One subject: no fold has training data.
  ASSERT_EQ(RunCli({"synth", "--out", dir / "one", "--per-class", "2", "--subjects", "1"}).status, 0);
  const auto one = RunCli({"evaluate", dir / "one/synthetic-manifest.csv"});
  EXPECT_EQ(one.status, 1);
  EXPECT_EQ(one.out.find("accuracy"), std::string::npos) << one.out;
  // The right model: a 7-class report with a neutral row.
  const auto right = RunCli({"evaluate", dir / "single/synthetic-manifest.csv", "--model", kRepo + "/models/ckplus-mean-neutral.json", "--no-train"});
  EXPECT_EQ(right.status, 0) << right.err;
  EXPECT_NE(right.out.find("\nneutral "), std::string::npos) << right.out;
  // --classes six: the neutral samples and the model's neutral class left out; a six-class report.
  const auto six = RunCli({"evaluate", dir / "single/synthetic-manifest.csv", "--model", kRepo + "/models/ckplus-mean-neutral.json", "--no-train",
                           "--classes", "six", "--json", dir / "six.json"});
  EXPECT_EQ(six.status, 0) << six.err;
  EXPECT_EQ(six.out.find("\nneutral "), std::string::npos) << six.out;
  EXPECT_NE(six.err.find("3 samples labelled neutral left out"), std::string::npos) << six.err;
  EXPECT_NE(six.out.find("samples 18,"), std::string::npos) << six.out;
  const std::string json = test::ReadAll(dir / "six.json");
  EXPECT_NE(json.find("\"reference\":\"mean-neutral\""), std::string::npos);  // predictions: one compact object a line
  EXPECT_EQ(json.find("\"neutral\":"), std::string::npos);  // no neutral posterior
}

TEST(MeanNeutral, ClassifyImagesReadsPathsFromStandardInput) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!std::filesystem::exists(kDefaultPredictorPath)) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const std::string photo = shared + "/data/dlib-faces/2008_002506.jpg";
  const auto r = test::RunShell("printf '%s\\n' '" + photo + "' | '" + std::string(FAPBAYES_BINARY) + "' classify --images - --format csv");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4) << r.out;  // header + the three faces of the photo
  EXPECT_NE(r.err.find("3 faces classified in 1 of 1 photograph"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fapbayes
