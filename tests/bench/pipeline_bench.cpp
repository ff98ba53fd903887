// Google Benchmark programs for the pipeline, on data from `synth` (made
// in memory here, so anyone can rerun them): FAP measurement per pair,
// classification per sample (one by one and in batches), training per 1,000
// samples, 10-fold cross-validation of 10,000 samples, parsing per landmark
// file (in memory and from disk), and how classification scales with the
// number of samples (10^3..10^6) and of FAPs (33..500).
//   build/tests/bench/pipeline_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

#include "classify/naive_bayes.hpp"
#include "classify/shared_covariance.hpp"
#include "eval/cross_validation.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/measure.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "synth/dataset_synth.hpp"
#include "synth/sampler.hpp"

namespace fapbayes {
namespace {

const Model& CkModel() {
  static const Model m = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus-strong.json");
  return m;
}

std::vector<SynthSample> Samples(int per_class, double noise) {
  SynthOptions o;
  o.per_class = per_class;
  o.subjects = std::max(10, per_class / 5);
  o.noise = noise;
  o.pose = true;
  std::vector<SynthSample> out;
  GenerateSamples(CkModel(), ReadNeutralFace(std::string(FAPBAYES_SOURCE_DIR) + "/data/neutral-face.csv"), o, "ck",
                  [&](const SynthSample& s) { out.push_back(s); });
  return out;
}

// FAP rows drawn from the model (labelled, one gender and intensity).
std::vector<FapRow> Rows(std::size_t n, unsigned seed = 1) {
  Random rng(seed);
  std::vector<FapDistribution> d;
  for (Emotion e : CkModel().Emotions()) d.push_back(DistributionFor(CkModel(), e, Gender::kUnknown, Intensity::kStrong, "ck"));
  std::vector<FapRow> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto e = static_cast<std::size_t>(k % d.size());
    rows[k] = {"r" + std::to_string(k), "s" + std::to_string(k % 97), static_cast<Emotion>(e), Intensity::kStrong, Gender::kUnknown, Reference::kOwnNeutral,
               SampleFaps(d[e], rng, false)};
  }
  return rows;
}

void BM_MeasurePair(benchmark::State& state) {
  const auto samples = Samples(20, 1.0);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& s = samples[k++ % samples.size()];
    benchmark::DoNotOptimize(MeasureFaps(s.neutral, s.expressive, MeasureOptions{}, s.id).values.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MeasurePair);

void BM_ClassifyOne(benchmark::State& state) {
  const GaussianNaiveBayes nb(CkModel(), {});
  const auto rows = Rows(1000);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nb.Classify(rows[k++ % rows.size()].values, Gender::kUnknown, Intensity::kStrong).emotion);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClassifyOne);

Eigen::MatrixXd Matrix(const std::vector<FapRow>& rows) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), rows.front().values.size());
  for (std::size_t k = 0; k < rows.size(); ++k) X.row(static_cast<Eigen::Index>(k)) = rows[k].values.transpose();
  return X;
}

void BM_ClassifyBatch(benchmark::State& state) {
  const GaussianNaiveBayes nb(CkModel(), {});
  const Eigen::MatrixXd X = Matrix(Rows(static_cast<std::size_t>(state.range(0))));
  std::vector<Prediction> out;
  nb.ClassifyBatch(X, Gender::kUnknown, Intensity::kStrong, out);  // the output's pages are touched before timing
  for (auto _ : state) {
    nb.ClassifyBatch(X, Gender::kUnknown, Intensity::kStrong, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * X.rows());
  state.SetComplexityN(X.rows());
}
BENCHMARK(BM_ClassifyBatch)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

// Labels only (scikit-learn's predict).
void BM_PredictBatch(benchmark::State& state) {
  const GaussianNaiveBayes nb(CkModel(), {});
  const Eigen::MatrixXd X = Matrix(Rows(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(nb.PredictBatch(X, Gender::kUnknown, Intensity::kStrong).data());
  state.SetItemsProcessed(state.iterations() * X.rows());
  state.SetComplexityN(X.rows());
}
BENCHMARK(BM_PredictBatch)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

// The shared covariance (the default model, models/ckplus.json): posteriors, and labels alone.
const Model& DefaultModel() {
  static const Model m = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus.json");
  return m;
}
void BM_SharedClassifyBatch(benchmark::State& state) {
  const SharedCovarianceBayes c(DefaultModel(), {});
  const Eigen::MatrixXd X = Matrix(Rows(static_cast<std::size_t>(state.range(0))));
  std::vector<Prediction> out;
  c.ClassifyBatch(X, Gender::kUnknown, Intensity::kStrong, out);
  for (auto _ : state) {
    c.ClassifyBatch(X, Gender::kUnknown, Intensity::kStrong, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * X.rows());
  state.SetComplexityN(X.rows());
}
BENCHMARK(BM_SharedClassifyBatch)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

void BM_SharedPredictBatch(benchmark::State& state) {
  const SharedCovarianceBayes c(DefaultModel(), {});
  const Eigen::MatrixXd X = Matrix(Rows(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(c.PredictBatch(X, Gender::kUnknown, Intensity::kStrong).data());
  state.SetItemsProcessed(state.iterations() * X.rows());
  state.SetComplexityN(X.rows());
}
BENCHMARK(BM_SharedPredictBatch)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

// Scaling with the number of FAPs: a model of F features, 100,000 samples.
struct WideProblem {
  Model model;
  Eigen::MatrixXd X;
};
const WideProblem& Wide(int F) {
  static std::map<int, WideProblem> cache;
  auto it = cache.find(F);
  if (it != cache.end()) return it->second;
  std::vector<int> ids(static_cast<std::size_t>(F));
  std::iota(ids.begin(), ids.end(), 1000);
  WideProblem p{Model(ids), Eigen::MatrixXd(100000, F)};
  Random rng(2);
  for (Emotion e : CkModel().Emotions()) {
    for (int f = 0; f < F; ++f) p.model.SetStats({e, CellGender::kMixt, Intensity::kStrong}, f, FapStats::FromMeanSd(0, rng.Normal(0, 100), 50 + rng.Uniform(0, 50)));
  }
  for (Eigen::Index r = 0; r < p.X.rows(); ++r) {
    for (int f = 0; f < F; ++f) p.X(r, f) = rng.Normal(0, 120);
  }
  return cache.emplace(F, std::move(p)).first->second;
}

void BM_ClassifyBatchFaps(benchmark::State& state) {
  const WideProblem& p = Wide(static_cast<int>(state.range(0)));
  const GaussianNaiveBayes nb(p.model, {});
  std::vector<Prediction> out;
  nb.ClassifyBatch(p.X, Gender::kUnknown, Intensity::kStrong, out);  // the output's pages are touched before timing
  for (auto _ : state) {
    nb.ClassifyBatch(p.X, Gender::kUnknown, Intensity::kStrong, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * p.X.rows());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ClassifyBatchFaps)->Arg(33)->Arg(66)->Arg(132)->Arg(264)->Arg(500)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

void BM_PredictBatchFaps(benchmark::State& state) {
  const WideProblem& p = Wide(static_cast<int>(state.range(0)));
  const GaussianNaiveBayes nb(p.model, {});
  for (auto _ : state) benchmark::DoNotOptimize(nb.PredictBatch(p.X, Gender::kUnknown, Intensity::kStrong).data());
  state.SetItemsProcessed(state.iterations() * p.X.rows());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_PredictBatchFaps)->Arg(33)->Arg(66)->Arg(132)->Arg(264)->Arg(500)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

void BM_Train1000(benchmark::State& state) {
  const auto rows = Rows(1000);
  for (auto _ : state) {
    Trainer t(CkModel().faps());
    for (const auto& r : rows) t.Add(r.emotion, r.gender, r.intensity, r.values);
    benchmark::DoNotOptimize(t.Finish({}).cells().size());
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_Train1000)->Unit(benchmark::kMicrosecond);

void BM_CrossValidate10k(benchmark::State& state) {
  const auto rows = Rows(10000);
  CvOptions o;
  o.folds = 10;
  for (auto _ : state) benchmark::DoNotOptimize(CrossValidate(rows, CkModel().faps(), o).confusion.correct());
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_CrossValidate10k)->Unit(benchmark::kMillisecond);

void BM_ParseCkplusInMemory(benchmark::State& state) {
  const std::string text = FormatCkplus(Samples(1, 1.0).front().neutral);
  for (auto _ : state) benchmark::DoNotOptimize(ParseLandmarks(text, "x").sets.front().points.data());
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseCkplusInMemory);

void BM_ReadCkplusFile(benchmark::State& state) {
  const auto samples = Samples(20, 1.0);
  const auto dir = std::filesystem::temp_directory_path() / "fapbayes_bench_files";
  std::filesystem::create_directories(dir);
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    paths.push_back((dir / ("f" + std::to_string(k) + ".txt")).string());
    std::ofstream(paths.back()) << FormatCkplus(samples[k].neutral);
  }
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ReadOneLandmarkSet(paths[k++ % paths.size()]).points.data());
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReadCkplusFile);

}  // namespace
}  // namespace fapbayes

BENCHMARK_MAIN();
