// fapbayes classify: FAPs (or landmark pairs, single frames, photographs) -> emotions with posteriors.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>

#include "classify/prediction_io.hpp"
#include "codec/codec.hpp"
#include "common.hpp"
#include "core/text.hpp"
#include "core/output.hpp"
#include "core/parallel.hpp"
#include "detect/detect.hpp"
#include "render/render.hpp"
#include "detect/image_io.hpp"
#include "eval/classify_rows.hpp"
#include "eval/confusion.hpp"
#include "model/model_io.hpp"

namespace fapbayes::cli {

namespace fs = std::filesystem;

std::string AccuracyLine(const ConfusionMatrix& cm) {
  const Interval ci = WilsonInterval(cm.correct(), cm.total());
  char buf[200];
  std::snprintf(buf, sizeof buf, "accuracy: %.4f (%.0f of %.0f labelled samples correct; 95%% Wilson interval [%.4f, %.4f])", cm.Accuracy(),
                cm.correct(), cm.total(), ci.low, ci.high);
  std::string line = buf;
  line += "; per class correct/total:";
  for (const auto& info : Emotions()) {
    const double n = cm.counts().row(static_cast<int>(info.emotion)).sum();
    if (n == 0) continue;
    std::snprintf(buf, sizeof buf, " %s %.0f/%.0f", std::string(info.name).c_str(), cm.counts()(static_cast<int>(info.emotion), static_cast<int>(info.emotion)), n);
    line += buf;
  }
  return line;
}

namespace {
bool HasNeutralClass(const std::map<Reference, std::unique_ptr<Classifier>>& classifiers) {
  for (const auto& [r, c] : classifiers) {
    if (std::find(c->classes().begin(), c->classes().end(), Emotion::kNeutral) != c->classes().end()) return true;
  }
  return false;
}

// The photograph with each face's box and label ("2 joy 0.97"; "2 ?" where it failed), written as a PNG (whole or not at all).
void DrawEmotions(const cv::Mat& bgr, const std::vector<LandmarkSet>& faces, const RowPredictions& predictions, const std::string& path) {
  std::vector<cv::Rect> boxes;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const FaceBox& b = *faces[k].box;
    boxes.emplace_back(static_cast<int>(b.left), static_cast<int>(b.top), static_cast<int>(b.width), static_cast<int>(b.height));
    char label[64];
    if (predictions.ok(k)) {
      const Prediction& pk = predictions.prediction(k);
      std::snprintf(label, sizeof label, "%zu %s %.2f", k + 1, std::string(Name(pk.emotion)).c_str(), pk.posterior[static_cast<std::size_t>(pk.emotion)]);
    } else {
      std::snprintf(label, sizeof label, "%zu ?", k + 1);
    }
    labels.emplace_back(label);
  }
  const std::vector<unsigned char> png = EncodePng(DrawLabelledFaces(bgr, boxes, labels), path);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

// Every face of every photograph, against the mean neutral face.
int ClassifyImages(const po::variables_map& vm, const Classifier& classifier, const MeasureOptions& measure, PredictionWriter& writer,
                   AtomicOutput& output, std::ostream& err) {
  const std::vector<std::string> images = ImageList(vm["images"].as<std::vector<std::string>>(), std::cin);
  if (images.empty()) throw UsageError("--images: no photographs given");
  const std::string draw = vm.count("draw") ? vm["draw"].as<std::string>() : "";
  if (!draw.empty()) {
    PrepareOutputFolder("--draw", draw, vm.count("force") > 0, [](const std::string& name) { return EndsWith(name, "_emotions.png"); });
  }
  DetectOptions o = DetectOptionsFrom(vm);
  const FaceLandmarker landmarker(o);  // the shape predictor, loaded once
  const LandmarkSet mean_face = MeanFaceReference().landmarks();
  struct Result {
    std::vector<LandmarkSet> faces;
    RowPredictions predictions;
    std::string error;
  };
  std::vector<Result> results(images.size());
  Progress progress(err, "classify", "photograph", images.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  const std::vector<std::string> stems = UniqueStems(images);
  const ColumnSelection columns(measure.faps, classifier.model().faps(), "the measurement");
  ParallelFor(images.size(), vm["threads"].as<int>(), [&](std::size_t i) {
    Result& r = results[i];
    try {
      const cv::Mat bgr = ReadImage(images[i]);
      r.faces = landmarker.DetectImage(bgr, images[i]).faces;
      r.predictions = ClassifyFaces(classifier, r.faces, mean_face, measure, columns, images[i]);
      if (!draw.empty() && !r.faces.empty()) DrawEmotions(bgr, r.faces, r.predictions, (fs::path(draw) / (stems[i] + "_emotions.png")).string());
    } catch (const InputError& e) {
      r.error = e.what();
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Update(++done);
  });
  progress.Clear();
  std::size_t faces = 0, without = 0, failed_images = 0, failed_faces = 0, photos = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Result& r = results[i];
    if (!r.error.empty()) {
      ++failed_images;
      err << "fapbayes classify: " << r.error << "\n";
      continue;
    }
    ++photos;
    if (r.faces.empty()) {
      ++without;
      err << "fapbayes classify: " << images[i] << ": no face found" << (vm["upsample"].as<int>() < 2 ? " (try --upsample 2 for small faces)" : "") << "\n";
      continue;
    }
    for (std::size_t k = 0; k < r.faces.size(); ++k) {
      if (!r.predictions.ok(k)) {
        ++failed_faces;
        err << "fapbayes classify: " << images[i] << " face " << k + 1 << ": " << r.predictions.error(k) << "\n";
        continue;
      }
      const FaceBox& b = *r.faces[k].box;
      writer.WriteFace({images[i], static_cast<int>(k + 1), b.left, b.top, b.width, b.height, b.score.value_or(0.0)}, Reference::kMeanNeutral,
                       r.predictions.prediction(k));
      ++faces;
    }
  }
  writer.Close();
  output.Commit();
  err << "fapbayes classify: " << Counted(faces, "face") << " classified in " << photos - without << " of " << Counted(images.size(), "photograph") << " ("
      << without << " without a face)";
  if (failed_images + failed_faces > 0) err << "; " << Counted(failed_images, "photograph") << " and " << Counted(failed_faces, "face") << " failed";
  err << "\n";
  // A photograph without a face is reported and counted, as detect does: the exit status says so too.
  return failed_images + failed_faces + without > 0 ? 1 : 0;
}
po::options_description Options() {
  po::options_description options("classify options", 110, 50);
  options.add_options()("help,h", "show this help");
  AddDatasetOptions(options);
  options.add_options()
      ("images", po::value<std::vector<std::string>>()->multitoken(), "photographs (files, folders, - for paths on stdin): every face, against the mean neutral face")
      ("draw", po::value<std::string>(), "with --images: write <image>_emotions.png with each face's box and label into this folder")
      ("force", "with --draw: write into a folder that is not empty, removing the drawings (*_emotions.png) of a previous run first")
      ("model", po::value<std::vector<std::string>>(), "the model; give one per reference for data with and without neutral frames (default: models/ckplus.json for samples with a neutral frame, models/ckplus-mean-neutral.json for those without)")
      ("classes", po::value<std::string>()->default_value("all"), "all, or six: leave the neutral class out (to compare with six-class results)")
      ("format", po::value<std::string>(), "table (default on a terminal), csv (default otherwise) or jsonl")
      ("output,o", po::value<std::string>()->default_value("-"), "output file (written whole or not at all); - = stdout")
      ("precision", po::value<int>()->default_value(6), "significant digits of the posteriors in csv and jsonl (1-17; 0 = enough to read back the same double)");
  AddClassifierOptions(options);
  return options;
}

// The models the input needs (one per reference; which, when the input says before it is read) and a classifier of each.
ModelsByReference LoadClassifiers(const po::variables_map& vm, bool six_classes, std::map<Reference, std::unique_ptr<Classifier>>& classifiers,
                                  std::ostream& err) {
  const bool images = vm.count("images") > 0;
  // Which references the input has, when that is known before reading it.
  std::vector<Reference> defaults = {Reference::kOwnNeutral, Reference::kMeanNeutral}, needed;
  if (images || ((vm.count("expressive") || vm.count("image")) && !vm.count("neutral") && !vm.count("neutral-image"))) {
    defaults = needed = {Reference::kMeanNeutral};
  } else if (vm.count("neutral") || vm.count("neutral-image")) {
    defaults = needed = {Reference::kOwnNeutral};
  } else if (vm.count("dataset") && IsDirectory(vm["dataset"].as<std::string>())) {
    defaults = {Reference::kOwnNeutral};  // a CK+ tree: every sample has its neutral frame
  }
  const ModelsByReference models = LoadModels(vm, defaults, needed, six_classes);
  const ClassifierOptions classifier_options = ClassifierOptionsFrom(vm);
  // --intensity none is the neutral class, which only a model without neutral frames has: the default own-neutral
  // model, loaded in case the data has neutral frames, is not refused for it (a sample that needs it fails alone).
  const bool none = vm["intensity"].as<std::string>() == "none";
  for (const auto& [r, model] : models.models) {
    const bool unused_default = none && r == Reference::kOwnNeutral && !vm.count("model") &&
                                std::find(needed.begin(), needed.end(), Reference::kOwnNeutral) == needed.end();
    if (unused_default) {
      NoteGenderFallback("classify", vm, model, models.names.at(r), err);
    } else {
      CheckRequestedLabels("classify", vm, model, models.names.at(r), err);
    }
    classifiers.emplace(r, MakeClassifier(model, classifier_options, models.names.at(r)));
  }
  return models;
}

// The rows of a dataset, a FAP table or a pair, classified in blocks and written in order; the accuracy where labels are known.
int ClassifyRows(const po::variables_map& vm, const ModelsByReference& models, const std::map<Reference, std::unique_ptr<Classifier>>& classifiers,
                 const MeasureOptions& measure, const std::string& classes, bool table, PredictionWriter& writer, AtomicOutput& output, std::ostream& err) {
  const std::string output_path = vm["output"].as<std::string>();
  auto source = OpenFapSource(vm, measure, /*keep_unlabelled=*/true);  // classifying needs no label
  const std::string input = vm.count("dataset") ? vm["dataset"].as<std::string>() : "input";
  CheckTableMeasurement(*source, models.measurement, input);
  std::map<Reference, ColumnSelection> columns;
  for (const auto& [r, model] : models.models) columns.emplace(r, ColumnSelection(source->faps(), model.faps(), input));
  ConfusionMatrix cm;
  // Labels a model cannot predict (an emotion it has no cell of) count as wrong, and are said to; with
  // --classes six, samples labelled neutral are left out of the accuracy.
  std::map<Reference, std::set<Emotion>> known;
  for (const auto& [r, model] : models.models) {
    for (Emotion e : model.Emotions()) known[r].insert(e);
  }
  std::map<Emotion, std::size_t> unknown_labels;
  std::size_t neutral_left_out = 0;
  Progress progress(err, "classify");
  // Rows are classified in blocks of 4,096 (the batch kernel), written in
  // their order; the block's rows are assigned over, not made anew (no allocation per row).
  std::vector<FapRow> block;
  std::size_t used = 0;
  std::size_t block_failed = 0;
  const std::string output_name = output_path == "-" ? "standard output" : output_path;
  const int threads = vm["threads"].as<int>();
  std::vector<PredictionWriter::Row> rows;
  const auto flush = [&] {
    block.resize(used);  // smaller only for the last block
    const RowPredictions predictions = ClassifyByReference(classifiers, models.names, columns, block);
    rows.clear();
    for (std::size_t k = 0; k < block.size(); ++k) {
      if (!predictions.ok(k) && vm.count("strict")) throw InputError("sample " + block[k].id, predictions.error(k));
      if (!predictions.ok(k)) {
        err << "fapbayes classify: sample " << block[k].id << ": " << predictions.error(k) << "\n";
        ++block_failed;
        continue;
      }
      rows.push_back({block[k].id, block[k].emotion, block[k].reference, &predictions.prediction(k)});
      if (!block[k].emotion) continue;
      if (classes == "six" && *block[k].emotion == Emotion::kNeutral) {
        ++neutral_left_out;
        continue;
      }
      if (!known[block[k].reference].count(*block[k].emotion)) ++unknown_labels[*block[k].emotion];
      cm.Add(*block[k].emotion, predictions.prediction(k).emotion);
    }
    writer.WriteRows(rows, threads);  // formatted on every core, written in order
    CheckWritten(output.stream(), output_name);
    used = 0;
  };
  BatchSummary summary = source->ForEach(ReportingBatchOptions("classify", vm, err, progress), [&](const FapRow& row) {
    if (used == block.size()) block.emplace_back();
    block[used++] = row;
    if (used == 4096) flush();
  });
  flush();
  summary.failed += block_failed;
  summary.processed -= block_failed;
  writer.Close();
  progress.Clear();
  if (neutral_left_out > 0) err << "fapbayes classify: " << Counted(neutral_left_out, "sample") << " labelled neutral left out of the accuracy (--classes six)\n";
  err << UnpredictableLabelsWarning("classify", unknown_labels);
  if (cm.total() > 0) (table ? output.stream() : err) << AccuracyLine(cm) << "\n";
  // Nothing classified and something failed: no output at all rather than a header alone.
  if (summary.processed > 0 || summary.failed == 0) output.Commit();
  return FinishBatch("classify", summary, err);
}

}  // namespace

int RunClassify(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::variables_map vm;
  if (ParseDatasetArgs(args, options, vm, out,
                "usage: fapbayes classify DATASET|FAPS.csv [--model M] [--gender g] [--intensity i] [--format f]\n"
                "       fapbayes classify --neutral A --expressive B [--model M]\n"
                "       fapbayes classify --expressive B | --image P          (no neutral frame: against the mean neutral face)\n"
                "       fapbayes classify --images A.jpg B.jpg DIR ... [--draw DIR]   (every face of every photo)\n\n"
                "Classifies each sample as one of the six emotions, or neutral with a mean-neutral model, with the Gaussian\n"
                "Bayes classifier (--covariance) and writes id, true emotion (if known), predicted emotion and intensity, the\n"
                "reference the FAPs were measured against (own-neutral: the person's neutral frame; mean-neutral: the mean\n"
                "neutral face, for samples without one) and the posteriors. When labels are known, a last line gives the\n"
                "accuracy (on stdout for the table, on stderr for csv/jsonl). Exit status: 0 all good, 1 some samples failed\n"
                "(each reported on stderr), 2 usage error.")) {
    return 0;
  }
  const std::string output_path = vm["output"].as<std::string>();
  const bool terminal = output_path == "-" && &out == &std::cout && ::isatty(1) == 1;
  const PredictionFormat format = ForFlag("--format", [&] { return ParsePredictionFormat(vm.count("format") ? vm["format"].as<std::string>() : terminal ? "table" : "csv"); });
  const std::string classes = vm["classes"].as<std::string>();
  if (classes != "all" && classes != "six") throw UsageError("--classes must be all or six, found \"" + classes + "\"");
  if (format == PredictionFormat::kTable && !vm["precision"].defaulted()) throw UsageError("--precision is for csv and jsonl; the table shows posteriors to 3 decimals");
  const int precision = vm["precision"].as<int>();
  if (precision < 0 || precision > 17) throw UsageError("--precision must be 0 to 17, found " + std::to_string(precision));
  const bool images = vm.count("images") > 0;
  if (vm.count("draw") && !images) throw UsageError("--draw goes with --images");
  if (images && (vm.count("dataset") || vm.count("expressive") || vm.count("image") || vm.count("neutral") || vm.count("neutral-image"))) {
    throw UsageError("--images classifies photographs on its own: give no dataset or pair with it");
  }
  std::map<Reference, std::unique_ptr<Classifier>> classifiers;
  const ModelsByReference models = LoadClassifiers(vm, classes == "six", classifiers, err);
  const MeasureOptions measure = ForFlag("--measurement", [&] { return MeasureOptionsByName(models.measurement); });

  AtomicOutput output(output_path, &out);
  PredictionWriter writer(output.stream(), format, HasNeutralClass(classifiers), precision);
  if (images) {
    writer.StartFaces();
    return ClassifyImages(vm, *classifiers.at(Reference::kMeanNeutral), measure, writer, output, err);
  }
  return ClassifyRows(vm, models, classifiers, measure, classes, format == PredictionFormat::kTable, writer, output, err);
}

}  // namespace fapbayes::cli
