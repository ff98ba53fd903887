// Detection speed on dlib's example photographs (../shared/data/dlib-faces):
// ms per image for face detection (upsample 1), ms per face for the 68
// landmarks, and a batch on 1 thread against all cores. Not a test: run it
// by hand, `build/tests/bench/detect_bench [photo folder]`.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include <dlib/image_processing.h>
#include <dlib/opencv.h>

#include "core/parallel.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << "usage: detect_bench [FOLDER]   (default: ../shared/data/dlib-faces): detection and landmarks per photograph, timed\n";
    return 0;
  }
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::path(FAPBAYES_SOURCE_DIR) / ".." / "shared" / "data" / "dlib-faces";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::cerr << "detect_bench: " << dir << " is no folder (../shared beside the repository, or give a folder of .jpg photographs)\n";
    return 1;
  }
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".jpg") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    std::cerr << "detect_bench: no .jpg photographs in " << dir << "\n";
    return 1;
  }
  std::vector<cv::Mat> images;
  for (const auto& p : paths) images.push_back(fapbayes::ReadImage(p));
  const fapbayes::FaceLandmarker landmarker(fapbayes::DetectOptions{});
  dlib::shape_predictor predictor;
  dlib::deserialize(fapbayes::kDefaultPredictorPath) >> predictor;

  // Detection + landmarks per image, one thread, best of 3 passes.
  double best_total = 1e300;
  std::size_t faces = 0;
  std::vector<fapbayes::ImageFaces> found(images.size());
  for (int pass = 0; pass < 3; ++pass) {
    const auto t0 = Clock::now();
    faces = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
      found[i] = landmarker.DetectImage(images[i], paths[i]);
      faces += found[i].faces.size();
    }
    best_total = std::min(best_total, Ms(Clock::now() - t0));
  }
  // Landmarks alone: the shape predictor on every found box, many times.
  const int rounds = 50;
  const auto t1 = Clock::now();
  double sink = 0;
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t i = 0; i < images.size(); ++i) {
      const dlib::cv_image<dlib::bgr_pixel> img(images[i]);
      for (const auto& f : found[i].faces) {
        const dlib::rectangle box(static_cast<long>(f.box->left), static_cast<long>(f.box->top), static_cast<long>(f.box->left + f.box->width - 1),
                                  static_cast<long>(f.box->top + f.box->height - 1));
        sink += static_cast<double>(predictor(img, box).part(30).x());
      }
    }
  }
  const double per_face = Ms(Clock::now() - t1) / (rounds * static_cast<double>(faces));
  const double per_image = (best_total - per_face * static_cast<double>(faces)) / static_cast<double>(images.size());

  // A batch of 8 copies of every photograph: 1 thread against all cores.
  const std::size_t batch = images.size() * 8;
  const auto run = [&](int threads) {
    const auto t = Clock::now();
    fapbayes::ParallelFor(batch, threads, [&](std::size_t i) { landmarker.DetectImage(images[i % images.size()], paths[i % images.size()]); });
    return Ms(Clock::now() - t);
  };
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double one = run(1), all = run(cores);
  std::cout << images.size() << " photographs, " << faces << " faces (upsample 1)\n"
            << "detection:  " << per_image << " ms per image (one thread)\n"
            << "landmarks:  " << per_face << " ms per face (one thread)\n"
            << "batch of " << batch << " images: 1 thread " << one << " ms, " << cores << " threads " << all << " ms, speed-up " << one / all << "x\n"
            << "(checksum " << sink << ")\n";
  return 0;
}
