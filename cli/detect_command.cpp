// fapbayes detect: photographs -> faces and their 68 landmarks (dlib).
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>


#include "codec/codec.hpp"
#include "common.hpp"
#include "core/output.hpp"
#include "core/parallel.hpp"
#include "detect/detect.hpp"
#include "render/render.hpp"
#include "detect/image_io.hpp"
#include "landmarks/landmark_io.hpp"

namespace fapbayes::cli {

namespace fs = std::filesystem;

namespace {
// The files of the previous run in `dir`, as its detections.csv lists them (landmark files and drawings), and the list.
void RemovePreviousDetections(const fs::path& dir) {
  std::error_code ec;
  const fs::path previous = dir / "detections.csv";
  if (!fs::exists(previous, ec)) return;
  const std::string text = ReadTextFile(previous.string());
  bool header = true;
  for (std::string_view line : SplitLines(text)) {
    if (header || Trim(line).empty()) {
      header = false;
      continue;
    }
    const auto f = SplitCsvLine(line, {previous.string(), 0});
    std::string file = f.empty() ? std::string() : f.back();
    file = file.substr(0, file.find('#'));
    if (!file.empty() && file.find('/') == std::string::npos && file != "..") fs::remove(dir / file, ec);
    if (!f.empty()) fs::remove(dir / (fs::path(f.front()).stem().string() + "_faces.png"), ec);
  }
  fs::remove(previous, ec);
}

po::options_description Options() {
  po::options_description options("detect options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("images", po::value<std::vector<std::string>>()->multitoken(), "images (JPEG, PNG, BMP) or folders of them; - reads a list of paths from stdin")
      ("output,o", po::value<std::string>(), "the folder for the landmark files and detections.csv")
      ("format", po::value<std::string>()->default_value("pts"), "pts, ckplus or openface-csv")
      ("largest", "keep only the largest face of each image")
      ("upsample", po::value<int>()->default_value(1), "upsample the image this many times (x2 each) to find small faces")
      ("threshold", po::value<double>()->default_value(0.0), "detector score threshold")
      ("predictor", po::value<std::string>()->default_value(kDefaultPredictorPath), "the 68-point shape predictor model")
      ("draw", "also write <image>_faces.png with the boxes, the 68 points and the MPEG-4 FPs")
      ("threads", po::value<int>()->default_value(0), "worker threads (0 = all cores)")
      ("force", "write into a folder that is not empty: the files of the previous run listed in its detections.csv are removed first");
  return options;
}

struct Faces {
  std::string rows;  // of detections.csv
  std::size_t count = 0;
};

// One image's faces found, each written as a landmark file into `staged` (the files named in `written`), and drawn with --draw.
Faces WriteImageFaces(const FaceLandmarker& landmarker, const std::string& image, const std::string& stem, const std::string& format, bool largest, bool draw,
                      const fs::path& staged, const fs::path& dir, int upsample, std::vector<std::string>& written) {
  const std::string ext = format == "pts" ? ".pts" : format == "ckplus" ? ".txt" : ".csv";
  const cv::Mat bgr = ReadImage(image);
  ImageFaces faces = landmarker.DetectImage(bgr, image);
  if (faces.faces.empty()) throw InputError(image, std::string("no face found") + (upsample < 2 ? " (try --upsample 2 for small faces)" : ""));
  if (largest) faces.faces.resize(1);
  std::string rows;
  const auto write = [&](const std::string& file, const std::string& text) {
    written.push_back(file);
    WriteFileAtomically((staged / file).string(), text);
  };
  for (std::size_t k = 0; k < faces.faces.size(); ++k) {
    const LandmarkSet& f = faces.faces[k];
    const std::string file = format == "openface-csv" ? stem + ext : stem + "_face" + std::to_string(k + 1) + ext;
    if (format == "pts") write(file, FormatPts(f));
    if (format == "ckplus") write(file, FormatCkplus(f));
    rows += CsvField(image) + "," + std::to_string(k + 1) + "," + FormatNumber(f.box->left) + "," + FormatNumber(f.box->top) + "," +
            FormatNumber(f.box->width) + "," + FormatNumber(f.box->height) + "," + FormatNumber(f.box->score.value_or(0.0)) + "," +
            CsvField(format == "openface-csv" ? file + "#" + std::to_string(k + 1) : file) + "\n";
  }
  if (format == "openface-csv") write(stem + ext, FormatOpenFaceCsv(faces.faces));
  if (draw) {
    const std::string name = stem + "_faces.png";
    const std::vector<unsigned char> png = EncodePng(DrawFaces(bgr, faces), (dir / name).string());
    write(name, std::string(png.begin(), png.end()));
  }
  return {rows, faces.faces.size()};
}

// The staged files moved into the output folder: a new folder as a whole, or into a folder of a previous run (whose files go first).
void MoveIntoPlace(const fs::path& staged, const fs::path& target, const fs::path& dir, bool merge) {
  std::error_code ec;
  if (merge) {
    RemovePreviousDetections(target);
    for (const auto& e : fs::directory_iterator(staged)) {
      fs::rename(e.path(), target / e.path().filename(), ec);
      if (ec) throw InputError(dir.string(), "cannot move " + e.path().filename().string() + " into place: " + ec.message());
    }
  } else {
    MoveFolderIntoPlace(staged.string(), dir.string(), /*replace=*/false);
  }
}
}  // namespace

int RunDetect(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::positional_options_description positional;
  positional.add("images", -1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes detect IMAGES... -o DIR [--format pts|ckplus|openface-csv] [--largest] [--upsample N] [--draw] [--force]\n"
                "       find photos -name '*.jpg' | fapbayes detect - -o DIR\n\n"
                "Finds faces with dlib's HOG detector and places the 68 landmarks with dlib's shape predictor; writes one\n"
                "landmark file per face (<image>_face<k>, largest first; one CSV per image for openface-csv) and\n"
                "detections.csv (image, face, box, detector score, file). Unreadable images and images without a face are\n"
                "reported and counted; exit status 1 at the end if there were any.", /*output_is_folder=*/true)) {
    return 0;
  }
  if (!vm.count("output")) throw UsageError("detect needs -o DIR");
  if (!vm.count("images")) throw UsageError("expected images (or - for a list on stdin)");
  const std::string format = vm["format"].as<std::string>();
  if (format != "pts" && format != "ckplus" && format != "openface-csv") throw UsageError("unknown --format \"" + format + "\": expected pts, ckplus or openface-csv");
  const fs::path dir(vm["output"].as<std::string>());
  std::error_code ec;
  // The folder is checked before the predictor is loaded. Another run's files would mix with this one's: a
  // non-empty folder needs --force, which replaces what the previous run wrote (listed in its detections.csv).
  const std::string problem = OutputFolderProblem(dir.string());
  if (!problem.empty()) throw UsageError("-o: cannot write " + dir.string() + ": " + problem);
  const bool merge = fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
  if (merge && !vm.count("force")) throw UsageError(dir.string() + " is not empty: choose another -o folder, or --force to replace the previous run's files");
  const std::vector<std::string> images = ImageList(vm["images"].as<std::vector<std::string>>(), std::cin);
  DetectOptions o = DetectOptionsFrom(vm);
  o.threshold = vm["threshold"].as<double>();
  const FaceLandmarker landmarker(o);
  // Everything is written into a folder beside the output first, and moved into place at the end: an interrupted
  // or failed run leaves the output folder as it was, and the files of an image that failed are not left behind.
  const fs::path target(FollowLinks(dir.string()));
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const TemporaryPath stage(TemporaryPathBeside(target.string()));
  if (!fs::create_directory(stage.path(), ec)) throw InputError(dir.string(), "cannot create the output folder: " + ec.message());
  const fs::path staged(stage.path());

  const bool largest = vm.count("largest") > 0, draw = vm.count("draw") > 0;
  std::vector<std::string> summary(images.size()), errors(images.size());
  std::vector<std::size_t> face_counts(images.size(), 0);
  std::vector<std::vector<std::string>> written(images.size());  // the files of each image
  const std::vector<std::string> stems = UniqueStems(images);
  Progress progress(err, "detect", "image", images.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  ParallelFor(images.size(), vm["threads"].as<int>(), [&](std::size_t i) {
    try {
      const Faces f = WriteImageFaces(landmarker, images[i], stems[i], format, largest, draw, staged, dir, o.upsample, written[i]);
      summary[i] = f.rows;
      face_counts[i] = f.count;
    } catch (const InputError& e) {
      errors[i] = e.what();
      std::error_code ignored;
      for (const std::string& file : written[i]) fs::remove(staged / file, ignored);  // nothing of a failed image is left
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Update(++done);
  });
  progress.Clear();
  std::string table = "image,face,left,top,width,height,score,landmarks\n";
  std::size_t failed = 0, faces = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    table += summary[i];
    faces += face_counts[i];
    if (!errors[i].empty()) {
      ++failed;
      err << "fapbayes detect: " << errors[i] << "\n";
    }
  }
  WriteFileAtomically((staged / "detections.csv").string(), table);
  MoveIntoPlace(staged, target, dir, merge);
  err << "fapbayes detect: " << Counted(faces, "face") << " in " << images.size() - failed << " of " << Counted(images.size(), "image") << "\n";
  return failed > 0 ? 1 : 0;
}

}  // namespace fapbayes::cli
