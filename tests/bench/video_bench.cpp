// Video to timeline, per stage, on one core: a 640x480 MJPG AVI made here
// from a photograph of ../shared/data/dlib-faces moving slowly (one face
// tracked between detections), then timed: decode; track (detection on the
// first frame, the shape predictor and the fit score on the others; the
// 500x375 photograph scaled to 640x480, its aspect kept);
// measure + classify + filter (RunTimeline on the tracked sequence).
// Then end to end as `fapbayes timeline` runs it (TrackVideo from the file,
// then RunTimeline): one video on one thread, and two copies of it on two
// threads at once (the CLI's --threads over inputs): the scaling on two cores.
// usage: video_bench [FRAMES]   (default 300)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "codec/video.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"
#include "measure/neutral_face.hpp"
#include "model/model_io.hpp"
#include "core/parallel.hpp"
#include "timeline/timeline.hpp"
#include "track/track.hpp"

using namespace fapbayes;
using Clock = std::chrono::steady_clock;

static double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  const std::string photo_path = std::string(FAPBAYES_SOURCE_DIR) + "/../shared/data/dlib-faces/2008_002506.jpg";
  if (!std::filesystem::exists(photo_path)) {
    std::cerr << "video_bench: " << photo_path << " is absent (../shared beside the repository)\n";
    return 2;
  }
  cv::Mat photo = ReadImage(photo_path), base;
  cv::resize(photo, base, cv::Size(640, 480));
  const std::string path = (std::filesystem::temp_directory_path() / "fapbayes_video_bench.avi").string();
  {
    VideoWriter w(path, 25.0, 640, 480);
    for (int f = 0; f < frames; ++f) {
      cv::Mat frame;
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 20 * std::sin(f / 25.0), 0, 1, 10 * std::sin(f / 40.0));
      cv::warpAffine(base, frame, shift, base.size());
      w.Write(frame);
    }
  }
  // Decode alone.
  auto t0 = Clock::now();
  std::vector<cv::Mat> decoded;
  {
    const auto v = VideoReader::OpenFile(path);
    cv::Mat m;
    while (v->Read(m)) decoded.push_back(m.clone());
  }
  const double decode = Seconds(t0, Clock::now());
  const FaceLandmarker landmarker(DetectOptions{});
  // Track: detection on frame 1, then predictor + fit score.
  FaceTracker tracker(landmarker, TrackOptions{});
  Sequence seq;
  seq.source = path;
  double detect = 0, track = 0;
  for (std::size_t k = 0; k < decoded.size(); ++k) {
    const auto a = Clock::now();
    const TrackedFace t = tracker.Next(decoded[k], "frame");
    (k == 0 ? detect : track) += Seconds(a, Clock::now());
    SequenceFrame f;
    f.frame = static_cast<long>(k) + 1;
    f.time = static_cast<double>(k) / 25.0;
    f.landmarks = t.face;
    seq.frames.push_back(f);
  }
  // The tracked frames' two parts: the shape predictor and the fit score.
  double fit_shape = 0, fit_score = 0;
  const FaceBox box = *seq.frames[1].landmarks.box;
  for (std::size_t k = 1; k < decoded.size(); ++k) {
    auto a = Clock::now();
    landmarker.FitShape(decoded[k], box, "frame");
    auto b = Clock::now();
    landmarker.FaceScore(decoded[k], box);
    fit_shape += Seconds(a, b);
    fit_score += Seconds(b, Clock::now());
  }
  const auto own = MakeClassifier(WithNeutralAtRest(ReadModel(DefaultModelPath()), "own"), {}, "own");
  const auto mean = MakeClassifier(ReadModel(DefaultMeanNeutralModelPath()), {}, "mean");
  const LandmarkSet face = MeanFaceReference().landmarks();
  TimelineOptions o;
  const auto c0 = Clock::now();
  const Timeline tl = RunTimeline(seq, own.get(), mean.get(), face, o);
  const double timeline = Seconds(c0, Clock::now());
  const double n = static_cast<double>(decoded.size()), total = decode + detect + track + timeline;
  std::printf("%zu frames 640x480, one core, tracked after %zu detection(s)\n", decoded.size(), tracker.detections());
  std::printf("decode              %8.2f ms/frame\n", 1e3 * decode / n);
  std::printf("detect (frame 1)    %8.2f ms once\n", 1e3 * detect);
  std::printf("track (frames 2..)  %8.2f ms/frame: shape predictor %.2f, fit score %.2f\n", 1e3 * track / (n - 1), 1e3 * fit_shape / (n - 1),
              1e3 * fit_score / (n - 1));
  std::printf("measure+classify+filter (neutral auto) %8.3f ms/frame\n", 1e3 * timeline / n);
  std::printf("end to end          %8.1f frames per second (%zu events)\n", n / total, tl.events.size());
  // End to end from the file, as the CLI does it: one video, then two at once.
  const std::string copy = (std::filesystem::temp_directory_path() / "fapbayes_video_bench_2.avi").string();
  std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
  const std::vector<std::string> videos = {path, copy};
  const auto whole = [&](const std::string& v) {
    const auto reader = VideoReader::OpenFile(v);
    std::size_t rows = 0;
    for (const Sequence& s : TrackVideo(*reader, landmarker, TrackOptions{}, 25.0)) rows += RunTimeline(s, own.get(), mean.get(), face, o).frames.size();
    return rows;
  };
  const auto e0 = Clock::now();
  const std::size_t one_rows = whole(path);
  const double one = Seconds(e0, Clock::now());
  std::size_t two_rows[2] = {0, 0};
  const auto e1 = Clock::now();
  ParallelFor(2, 2, [&](std::size_t k) { two_rows[k] = whole(videos[k]); });
  const double two = Seconds(e1, Clock::now());
  std::printf("from the file, one video, one thread   %8.1f frames per second (%zu rows)\n", static_cast<double>(one_rows) / one, one_rows);
  std::printf("two videos, two threads                 %8.1f frames per second (%zu rows): %.2fx one thread (2 = linear)\n",
              static_cast<double>(two_rows[0] + two_rows[1]) / two, two_rows[0] + two_rows[1], (static_cast<double>(two_rows[0] + two_rows[1]) / two) / (static_cast<double>(one_rows) / one));
  std::filesystem::remove(path);
  std::filesystem::remove(copy);
  return 0;
}
