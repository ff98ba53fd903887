#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "codec/codec.hpp"
#include "codec/video.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"
#include "landmarks/landmark_io.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::WriteText;

double IoU(const FaceBox& a, const FaceBox& b) {
  const double x0 = std::max(a.left, b.left), y0 = std::max(a.top, b.top);
  const double x1 = std::min(a.left + a.width, b.left + b.width), y1 = std::min(a.top + a.height, b.top + b.height);
  const double inter = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
  return inter / (a.width * a.height + b.width * b.height - inter);
}

bool HavePredictor() { return std::filesystem::exists(kDefaultPredictorPath); }

// On dlib's example photographs: every annotated face is found, and the
// landmarks agree with the annotations made with the same model.
TEST(Detect, FindsEveryAnnotatedFaceWithLandmarksAsAnnotated) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const FaceLandmarker landmarker(DetectOptions{});
  const std::string dir = shared + "/data/dlib-faces/";
  std::vector<LandmarkSet> annotated;
  for (const char* xml : {"training_with_face_landmarks.xml", "testing_with_face_landmarks.xml"}) {
    for (auto& s : ReadLandmarkFile(dir + xml).sets) annotated.push_back(std::move(s));
  }
  ASSERT_EQ(annotated.size(), 43u);
  std::map<std::string, ImageFaces> detected;
  std::vector<double> nme;
  for (const LandmarkSet& a : annotated) {
    if (!detected.count(a.image)) detected[a.image] = landmarker.Detect(dir + a.image);
    const auto& faces = detected[a.image].faces;
    const LandmarkSet* best = nullptr;
    double best_iou = 0;
    for (const auto& f : faces) {
      const double iou = IoU(*a.box, *f.box);
      if (iou > best_iou) {
        best_iou = iou;
        best = &f;
      }
    }
    ASSERT_NE(best, nullptr) << "no face found for the annotation in " << a.image << " at " << a.box->left << "," << a.box->top;
    EXPECT_GT(best_iou, 0.5) << a.image;
    const double iod = (a.points.col(36) - a.points.col(45)).norm();
    nme.push_back((best->points - a.points).colwise().norm().mean() / iod);
    if (nme.back() > 0.04) {
      std::cout << a.image << " box " << a.box->left << "," << a.box->top << " " << a.box->width << "x" << a.box->height << " vs detected " << best->box->left << ","
                << best->box->top << " " << best->box->width << "x" << best->box->height << " IoU " << best_iou << " NME " << nme.back() << "\n";
    }
  }
  std::sort(nme.begin(), nme.end());
  const double median = nme[nme.size() / 2], worst = nme.back();
  std::cout << "43 of 43 annotated faces found; NME median " << median << ", worst " << worst << "\n";
  EXPECT_LE(median, 0.03);
  EXPECT_LE(worst, 0.08);
}

// The fixture copy in tests/data (one photograph, two annotated faces): no ../shared needed.
TEST(Detect, FindsTheAnnotatedFacesOfTheShippedFixture) {
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const std::string dir = std::string(FAPBAYES_SOURCE_DIR) + "/tests/data/dlib-faces/";
  const LandmarkFile annotated = ReadLandmarkFile(dir + "2008_001009_with_face_landmarks.xml");
  ASSERT_EQ(annotated.sets.size(), 2u);
  const ImageFaces detected = FaceLandmarker(DetectOptions{}).Detect(dir + "2008_001009.jpg");
  ASSERT_EQ(detected.faces.size(), 2u);
  for (const LandmarkSet& a : annotated.sets) {
    const LandmarkSet* best = nullptr;
    for (const auto& f : detected.faces) {
      if (!best || IoU(*a.box, *f.box) > IoU(*a.box, *best->box)) best = &f;
    }
    EXPECT_GT(IoU(*a.box, *best->box), 0.5);
    const double iod = (a.points.col(36) - a.points.col(45)).norm();
    EXPECT_LT((best->points - a.points).colwise().norm().mean() / iod, 0.05);
  }
}

TEST(Detect, MissingPredictorNamesThePathAndThePackage) {
  DetectOptions o;
  o.predictor = "/nonexistent/sp.dat";
  ExpectInputError([&] { FaceLandmarker l(o); }, {"/nonexistent/sp.dat", "libdlib-data"});
  TempDir dir;
  WriteText(dir / "bad.dat", "not a model");
  o.predictor = dir / "bad.dat";
  ExpectInputError([&] { FaceLandmarker l(o); }, {dir / "bad.dat", "cannot read the shape predictor"});
}

std::string Encode(const cv::Mat& m, const std::string& ext) {
  std::vector<unsigned char> buf;
  cv::imencode(ext, m, buf);
  return std::string(buf.begin(), buf.end());
}

TEST(ImageIo, BadImagesAreClearErrors) {
  TempDir dir;
  const cv::Mat img(40, 60, CV_8UC3, cv::Scalar(10, 200, 30));
  const std::string jpeg = Encode(img, ".jpg"), png = Encode(img, ".png"), bmp = Encode(img, ".bmp");
  EXPECT_EQ(InspectImage(jpeg, "a.jpg").width, 60);
  EXPECT_EQ(InspectImage(png, "a.png").height, 40);
  EXPECT_EQ(InspectImage(bmp, "a.bmp").format, "bmp");
  EXPECT_EQ(DecodeImage(bmp, "a.bmp").cols, 60);
  ExpectInputError([&] { DecodeImage("", "e.jpg"); }, {"e.jpg", "empty file"});
  ExpectInputError([&] { DecodeImage("hello, I am text", "t.jpg"); }, {"t.jpg", "not an image", "\"hello, I\""});
  ExpectInputError([&] { DecodeImage(jpeg.substr(0, jpeg.size() / 2), "cut.jpg"); }, {"cut.jpg", "truncated JPEG"});
  ExpectInputError([&] { DecodeImage(png.substr(0, png.size() - 20), "cut.png"); }, {"cut.png", "truncated PNG"});
  // A PNG header that claims 100000 x 100000 pixels is refused before any allocation.
  std::string huge = png;
  for (int k : {16, 20}) {
    const unsigned v = 100000;
    huge[static_cast<std::size_t>(k)] = static_cast<char>(v >> 24);
    huge[static_cast<std::size_t>(k) + 1] = static_cast<char>(v >> 16);
    huge[static_cast<std::size_t>(k) + 2] = static_cast<char>(v >> 8);
    huge[static_cast<std::size_t>(k) + 3] = static_cast<char>(v);
  }
  ExpectInputError([&] { DecodeImage(huge, "huge.png"); }, {"huge.png", "100000 x 100000"});
  // Grey images are read too (as BGR).
  const cv::Mat grey(30, 20, CV_8UC1, cv::Scalar(128));
  EXPECT_EQ(DecodeImage(Encode(grey, ".png"), "g.png").channels(), 3);
  ExpectInputError([&] { ReadImage(dir / "none.jpg"); }, {dir / "none.jpg", "cannot open"});
}

// A JPEG with an EXIF orientation of 6 (rotate 90 degrees clockwise) comes
// out rotated: OpenCV's decoder respects the orientation.
TEST(ImageIo, CodecsModuleRoundTripsAndTheCliStartsWithoutImgcodecs) {
  // Encoding and decoding through libfapbayes_codecs.so give the pixels back.
  cv::Mat image(17, 23, CV_8UC3);
  cv::randu(image, 0, 255);
  const std::vector<unsigned char> png = EncodePng(image, "x.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin() + 1, png.begin() + 4), "PNG");
  const cv::Mat back = DecodeColourImage(png, "png", "x.png");
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
  ExpectInputError([&] { DecodeColourImage({0x89, 'P', 'N', 'G', 1, 2, 3}, "png", "bad.png"); }, {"bad.png", "cannot decode the png image"});
  // The executable itself does not link OpenCV's imgcodecs (and the hundred
  // libraries behind it): commands without images start fast.
  const test::CliResult ldd = test::RunShell("ldd " + std::string(FAPBAYES_BINARY));
  ASSERT_EQ(ldd.status, 0) << ldd.err;
  EXPECT_NE(ldd.out.find("libopencv_core"), std::string::npos) << ldd.out;
  EXPECT_EQ(ldd.out.find("imgcodecs"), std::string::npos) << ldd.out;
}

TEST(ImageIo, AMissingCodecsModuleIsAnErrorNamingWhereItWasLookedFor) {
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  TempDir dir;
  cv::Mat image(40, 30, CV_8UC3, cv::Scalar(90, 120, 200));
  const std::vector<unsigned char> png = EncodePng(image, "x.png");
  for (const char* name : {"a.png", "b.png", "c.png"}) WriteText(dir / name, std::string(png.begin(), png.end()));
  const std::string images = (dir / "a.png") + " " + (dir / "b.png") + " " + (dir / "c.png");
  // Every image on two threads fails to load the module: an error, not a hang
  // (timeout would exit with 124).
  const test::CliResult r = test::RunShell("FAPBAYES_CODECS=" + (dir / "nowhere.so") + " timeout 120 " + std::string(FAPBAYES_BINARY) +
                                           " detect " + images + " -o " + (dir / "out") + " --threads 2");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot load the image codecs module libfapbayes_codecs.so: tried " + (dir / "nowhere.so") + " (no such file)"),
            std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/detections.csv"));
  // Not a shared object at all.
  WriteText(dir / "junk.so", "not an ELF file");
  const test::CliResult junk = test::RunShell("FAPBAYES_CODECS=" + (dir / "junk.so") + " " + std::string(FAPBAYES_BINARY) + " detect " + (dir / "a.png") +
                                              " -o " + (dir / "out2"));
  EXPECT_EQ(junk.status, 1) << junk.err;
  EXPECT_NE(junk.err.find(dir / "junk.so"), std::string::npos) << junk.err;
}

TEST(ImageIo, ExifOrientationIsRespected) {
  const cv::Mat img(40, 60, CV_8UC3, cv::Scalar(10, 200, 30));
  std::string jpeg = Encode(img, ".jpg");
  // APP1 "Exif\0\0" + little-endian TIFF with one IFD entry: 0x0112 SHORT 1 = 6.
  const std::string tiff = std::string("II*\0\x08\0\0\0", 8) + std::string("\x01\0", 2) + std::string("\x12\x01\x03\0\x01\0\0\0\x06\0\0\0", 12) +
                           std::string("\0\0\0\0", 4);
  const std::string payload = std::string("Exif\0\0", 6) + tiff;
  const std::size_t length = payload.size() + 2;
  const std::string app1 = std::string("\xFF\xE1", 2) + static_cast<char>(length >> 8) + static_cast<char>(length & 0xFF) + payload;
  jpeg.insert(2, app1);
  const cv::Mat rotated = DecodeImage(jpeg, "exif.jpg");
  EXPECT_EQ(rotated.cols, 40);
  EXPECT_EQ(rotated.rows, 60);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

TEST(CliDetect, WritesLandmarkFilesAndASummaryAndGoesOnPastBadImages) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  TempDir dir;
  const std::string photos = shared + "/data/dlib-faces/";
  WriteText(dir / "text.jpg", "not an image at all");
  WriteText(dir / "empty.png", "");
  const std::string tom = test::ReadAll(photos + "Tom_Cruise_avp_2014_4.jpg");
  WriteText(dir / "cut.jpg", tom.substr(0, tom.size() / 2));
  const auto r = test::RunCli({"detect", photos + "Tom_Cruise_avp_2014_4.jpg", photos + "2008_001322.jpg", dir / "text.jpg", dir / "empty.png",
                               dir / "cut.jpg", photos + "dogs.jpg", "-o", dir / "out", "--draw", "--threads", "2"});
  EXPECT_EQ(r.status, 1);
  for (const std::string& bad : std::vector<std::string>{dir / "text.jpg: not an image", dir / "empty.png: empty file", dir / "cut.jpg: truncated JPEG", "dogs.jpg: no face found"}) {
    EXPECT_NE(r.err.find(bad), std::string::npos) << bad << "\n" << r.err;
  }
  EXPECT_NE(r.err.find("in 2 of 6 images"), std::string::npos) << r.err;
  const LandmarkSet face = ReadOneLandmarkSet(dir / "out/Tom_Cruise_avp_2014_4_face1.pts");
  EXPECT_EQ(face.size(), 68);
  const std::string csv = test::ReadAll(dir / "out/detections.csv");
  EXPECT_EQ(csv.rfind("image,face,left,top,width,height,score,landmarks\n", 0), 0u);
  EXPECT_NE(csv.find("Tom_Cruise_avp_2014_4.jpg,1,"), std::string::npos);
  EXPECT_FALSE(cv::imread(dir / "out/Tom_Cruise_avp_2014_4_faces.png").empty());
  // --largest keeps one face per image; openface-csv reads back.
  const auto one = test::RunCli({"detect", photos + "2008_001322.jpg", "-o", dir / "one", "--largest", "--format", "openface-csv"});
  EXPECT_EQ(one.status, 0) << one.err;
  const LandmarkFile of = ReadLandmarkFile(dir / "one/2008_001322.csv");
  ASSERT_EQ(of.sets.size(), 1u);
  const std::string one_csv = test::ReadAll(dir / "one/detections.csv");
  EXPECT_EQ(std::count(one_csv.begin(), one_csv.end(), '\n'), 2);
  // Two images of the same name in different folders: neither overwrites the other.
  WriteText(dir / "a/face.jpg", tom);
  WriteText(dir / "b/face.jpg", test::ReadAll(photos + "2008_001322.jpg"));
  const auto same = test::RunCli({"detect", dir / "a/face.jpg", dir / "b/face.jpg", "-o", dir / "same", "--largest"});
  EXPECT_EQ(same.status, 0) << same.err;
  const LandmarkSet a = ReadOneLandmarkSet(dir / "same/face_face1.pts"), b = ReadOneLandmarkSet(dir / "same/face-2_face1.pts");
  EXPECT_GT((a.points - b.points).cwiseAbs().maxCoeff(), 10.0);  // two different faces
  const std::string same_csv = test::ReadAll(dir / "same/detections.csv");
  EXPECT_NE(same_csv.find(dir / "b/face.jpg,1,"), std::string::npos) << same_csv;
  EXPECT_NE(same_csv.find("face-2_face1.pts"), std::string::npos) << same_csv;
}

TEST(CliClassify, FromTwoPhotographs) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const std::string tom = shared + "/data/dlib-faces/Tom_Cruise_avp_2014_4.jpg";
  const auto same = test::RunCli({"extract", "--neutral-image", tom, "--image", tom});
  ASSERT_EQ(same.status, 0) << same.err;
  // The same photograph twice: no movement at all.
  const std::string row = same.out.substr(same.out.find('\n') + 1);
  EXPECT_EQ(row.rfind("pair,unknown,,unknown,unknown,own-neutral,0,0,0,", 0), 0u) << row;
  const auto r = test::RunCli({"classify", "--neutral-image", tom, "--image", tom, "--format", "csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2);
  const auto dogs = test::RunCli({"classify", "--neutral-image", shared + "/data/dlib-faces/dogs.jpg", "--image", tom});
  EXPECT_EQ(dogs.status, 1);
  EXPECT_NE(dogs.err.find("dogs.jpg: no face found in the photograph"), std::string::npos) << dogs.err;
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// A sequence made from a photograph moved by known offsets, one frame
// blanked: the tracked landmarks follow the annotation moved the same way
// (NME at most 0.05), detection runs on the first frame and after the loss
// only, the blank frame is lost and the track recovers on the next.
TEST(Track, FollowsAMovedPhotographAndRecoversAfterALostFrame) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const std::string dir = shared + "/data/dlib-faces/";
  const cv::Mat photo = ReadImage(dir + "2008_002506.jpg");
  const LandmarkFile annotations = ReadLandmarkFile(dir + "testing_with_face_landmarks.xml");
  const FaceLandmarker landmarker(DetectOptions{});
  FaceTracker tracker(landmarker, TrackOptions{});
  const std::vector<std::pair<double, double>> offsets = {{0, 0}, {3, 2}, {6, 4}, {9, 1}, {12, -2}, {0, 0}, {15, 0}, {18, 3}, {16, 5}};
  const LandmarkSet* truth = nullptr;
  double iod = 0;
  for (std::size_t f = 0; f < offsets.size(); ++f) {
    cv::Mat frame;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, offsets[f].first, 0, 1, offsets[f].second);
    cv::warpAffine(photo, frame, shift, photo.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    if (f == 5) frame.setTo(cv::Scalar(128, 128, 128));  // the face gone
    const TrackedFace t = tracker.Next(frame, "frame " + std::to_string(f));
    if (f == 5) {
      EXPECT_EQ(t.status, TrackStatus::kLost);
      EXPECT_EQ(t.face.size(), 0);
      continue;
    }
    EXPECT_EQ(t.status, f == 0 || f == 6 ? TrackStatus::kDetected : TrackStatus::kTracked) << "frame " << f;
    ASSERT_EQ(t.face.size(), 68) << "frame " << f;
    if (!truth) {  // the tracked face (the largest the detector finds) is the annotated face its box overlaps most
      for (const LandmarkSet& a : annotations.sets) {
        if (a.image == "2008_002506.jpg" && (!truth || IoU(*a.box, *t.face.box) > IoU(*truth->box, *t.face.box))) truth = &a;
      }
      ASSERT_NE(truth, nullptr);
      ASSERT_GT(IoU(*truth->box, *t.face.box), 0.5);
      iod = (truth->points.col(36) - truth->points.col(45)).norm();
    }
    const Eigen::Matrix2Xd expected = truth->points.colwise() + Eigen::Vector2d(offsets[f].first, offsets[f].second);
    const double nme = (t.face.points - expected).colwise().norm().mean() / iod;
    EXPECT_LE(nme, 0.05) << "frame " << f;
    EXPECT_TRUE(std::isfinite(t.fit)) << "frame " << f;
    if (f == 4) {
      EXPECT_EQ(tracker.detections(), 1u);
    }
  }
  EXPECT_EQ(tracker.detections(), 2u);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// The timeline of a folder of image frames: tracked, the blank frame lost, each row saying so.
TEST(Track, TheTimelineOfAFolderOfImageFramesReportsTheTrack) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const cv::Mat photo = ReadImage(shared + "/data/dlib-faces/2008_002506.jpg");
  TempDir dir;
  std::filesystem::create_directories(dir / "frames");
  for (int f = 0; f < 6; ++f) {
    cv::Mat frame;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 2.0 * f, 0, 1, 1.0 * f);
    cv::warpAffine(photo, frame, shift, photo.size());
    if (f == 3) frame.setTo(cv::Scalar(128, 128, 128));
    char name[32];
    std::snprintf(name, sizeof name, "frame%03d.png", f);
    ASSERT_TRUE(cv::imwrite(dir / ("frames/" + std::string(name)), frame));
  }
  const auto r = test::RunCli({"timeline", dir / "frames", "--neutral", "first", "-o", dir / "t.csv", "--fps", "10"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(test::ReadAll(dir / "t.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> status;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 6u);
    status.push_back(f[4]);
    if (status.size() == 3) {
      EXPECT_EQ(f[3], "0.2");  // frame 3 at 10 frames per second
    }
  }
  EXPECT_EQ(status, (std::vector<std::string>{"detected", "tracked", "tracked", "lost", "detected", "tracked"}));
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// A video (MJPG AVI, written through the video module) of a photograph
// moving by known offsets, one frame blanked: the timeline reads it, tracks
// the face (detected on the first frame only until the loss), and its
// frame times come from the video's frame rate.
TEST(Track, TheTimelineOfAVideo) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const cv::Mat photo = ReadImage(shared + "/data/dlib-faces/2008_002506.jpg");
  TempDir dir;
  {
    VideoWriter video(dir / "moving.avi", 20.0, photo.cols, photo.rows);
    for (int f = 0; f < 8; ++f) {
      cv::Mat frame;
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 2.0 * f, 0, 1, -1.0 * f);
      cv::warpAffine(photo, frame, shift, photo.size());
      if (f == 4) frame.setTo(cv::Scalar(128, 128, 128));
      video.Write(frame);
    }
  }
  const auto r = test::RunCli({"timeline", dir / "moving.avi", "--neutral", "first", "-o", dir / "t.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(test::ReadAll(dir / "t.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> status, time;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 6u);
    time.push_back(f[3]);
    status.push_back(f[4]);
  }
  EXPECT_EQ(status, (std::vector<std::string>{"detected", "tracked", "tracked", "tracked", "lost", "detected", "tracked", "tracked"}));
  ASSERT_EQ(time.size(), 8u);
  EXPECT_EQ(time[2], "0.1");  // 20 frames per second
  EXPECT_EQ(test::RunCli({"timeline", dir / "missing.avi"}).status, 1);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// Every face of a photograph with three annotated faces, moved by known
// offsets: each track keeps its id and follows one annotated face (NME at
// most 0.05), detection runs once until a blank frame loses them all, and
// after it every face is found again under its own id (matched by overlap).
TEST(Track, AllFacesKeepTheirIdsThroughALoss) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const std::string dir = shared + "/data/dlib-faces/";
  const cv::Mat photo = ReadImage(dir + "2008_002506.jpg");
  const LandmarkFile annotations = ReadLandmarkFile(dir + "testing_with_face_landmarks.xml");
  std::vector<const LandmarkSet*> annotated;
  for (const LandmarkSet& a : annotations.sets) {
    if (a.image == "2008_002506.jpg") annotated.push_back(&a);
  }
  ASSERT_EQ(annotated.size(), 3u);
  const FaceLandmarker landmarker(DetectOptions{});
  TrackOptions options;
  options.all_faces = true;
  FaceTracker tracker(landmarker, options);
  const std::vector<std::pair<double, double>> offsets = {{0, 0}, {3, 2}, {6, 4}, {9, 1}, {0, 0}, {12, -2}, {14, 0}};
  std::map<int, const LandmarkSet*> truth;  // id -> its annotated face
  for (std::size_t f = 0; f < offsets.size(); ++f) {
    cv::Mat frame;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, offsets[f].first, 0, 1, offsets[f].second);
    cv::warpAffine(photo, frame, shift, photo.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    if (f == 4) frame.setTo(cv::Scalar(128, 128, 128));
    const std::vector<TrackedFace> faces = tracker.NextFaces(frame, "frame " + std::to_string(f));
    if (f == 0) {
      ASSERT_GE(faces.size(), 2u) << "the detector finds at least two of the three faces";
      for (std::size_t k = 0; k < faces.size(); ++k) {
        EXPECT_EQ(faces[k].id, static_cast<int>(k));  // ids 0, 1, ... in order of appearance
        const LandmarkSet* best = nullptr;
        for (const LandmarkSet* a : annotated) {
          if (!best || IoU(*a->box, *faces[k].face.box) > IoU(*best->box, *faces[k].face.box)) best = a;
        }
        ASSERT_GT(IoU(*best->box, *faces[k].face.box), 0.5);
        for (const auto& [id, other] : truth) EXPECT_NE(other, best) << "two tracks on one face";
        truth[faces[k].id] = best;
      }
    }
    ASSERT_EQ(faces.size(), truth.size()) << "frame " << f << ": every track reported, no new one";
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const TrackedFace& t = faces[k];
      EXPECT_EQ(t.id, static_cast<int>(k));
      if (f == 4) {
        EXPECT_EQ(t.status, TrackStatus::kLost);
        EXPECT_EQ(t.face.size(), 0);
        continue;
      }
      EXPECT_EQ(t.status, f == 0 || f == 5 ? TrackStatus::kDetected : TrackStatus::kTracked) << "frame " << f;
      ASSERT_EQ(t.face.size(), 68) << "frame " << f;
      const LandmarkSet& a = *truth.at(t.id);
      const Eigen::Matrix2Xd expected = a.points.colwise() + Eigen::Vector2d(offsets[f].first, offsets[f].second);
      const double iod = (a.points.col(36) - a.points.col(45)).norm();
      EXPECT_LE((t.face.points - expected).colwise().norm().mean() / iod, 0.05) << "frame " << f << ", face " << t.id;
    }
    if (f == 3) {
      EXPECT_EQ(tracker.detections(), 1u);
    }
  }
  EXPECT_EQ(tracker.detections(), 2u);  // the first frame and the one after the loss
}

// One row per frame and face with --faces all; --draw writes the video
// with the landmarks drawn: at the landmarks the drawn frames differ from
// the source (the points' colour), far from every face they do not (only
// the MJPG's noise); a CSV input or a name that is no .avi is refused
// before any work.
TEST(Track, TheTimelineOfEveryFaceAndItsDrawnVideo) {
  FAPBAYES_REQUIRE_SHARED(shared);
  if (!HavePredictor()) GTEST_SKIP() << kDefaultPredictorPath << " is missing (apt-get install libdlib-data)";
  const cv::Mat photo = ReadImage(shared + "/data/dlib-faces/2008_002506.jpg");
  TempDir dir;
  std::vector<cv::Mat> frames;
  {
    VideoWriter video(dir / "moving.avi", 10.0, photo.cols, photo.rows);
    for (int f = 0; f < 5; ++f) {
      cv::Mat frame;
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 2.0 * f, 0, 1, 1.0 * f);
      cv::warpAffine(photo, frame, shift, photo.size());
      video.Write(frame);
    }
  }
  const auto r = test::RunCli({"timeline", dir / "moving.avi", "--faces", "all", "--neutral", "first", "-o", dir / "t.csv", "--draw", dir / "drawn.avi"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(test::ReadAll(dir / "t.csv"));
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> rows_per_face;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 6u);
    ++rows_per_face[f[1]];
    EXPECT_NE(f[4], "lost");
  }
  ASSERT_GE(rows_per_face.size(), 2u);
  for (const auto& [id, n] : rows_per_face) EXPECT_EQ(n, 5) << "face " << id;
  EXPECT_EQ(rows_per_face.count("0"), 1u);
  EXPECT_EQ(rows_per_face.count("1"), 1u);

  // The drawn video against the source, frame by frame.
  const auto source = VideoReader::OpenFile(dir / "moving.avi");
  const auto drawn = VideoReader::OpenFile(dir / "drawn.avi");
  const FaceLandmarker landmarker(DetectOptions{});
  int n = 0;
  for (cv::Mat a, b; source->Read(a);) {
    ASSERT_TRUE(drawn->Read(b)) << "the drawn video has fewer frames";
    ASSERT_EQ(a.size(), b.size());
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    cv::Mat grey;
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    const ImageFaces faces = landmarker.DetectImage(a, "frame");
    ASSERT_FALSE(faces.faces.empty());
    cv::Mat far = cv::Mat::ones(a.size(), CV_8U);  // away from every face and its label
    for (const LandmarkSet& f : faces.faces) {
      const FaceBox& box = *f.box;
      // the box with a margin, and room for a label of up to 220 pixels above or below it
      const int x0 = static_cast<int>(box.left) - 20, y0 = static_cast<int>(box.top) - 60;
      cv::rectangle(far, cv::Rect(x0, y0, std::max(static_cast<int>(box.width), 220) + 40, static_cast<int>(box.height) + 120), cv::Scalar(0), cv::FILLED);
    }
    ASSERT_GT(cv::countNonZero(far), a.rows * a.cols / 5);
    EXPECT_LT(cv::mean(grey, far)[0], 4.0) << "frame " << n << ": drawn where no face is";
    double at_points = 0;
    const LandmarkSet& f = faces.faces.front();
    for (int p = 0; p < 68; ++p) at_points += grey.at<unsigned char>(static_cast<int>(std::lround(f.points(1, p))), static_cast<int>(std::lround(f.points(0, p))));
    EXPECT_GT(at_points / 68, 25.0) << "frame " << n << ": the landmarks are not drawn";
    ++n;
  }
  EXPECT_EQ(n, 5);
  cv::Mat extra;
  EXPECT_FALSE(drawn->Read(extra)) << "the drawn video has more frames";

  // Refused before any work, nothing written.
  EXPECT_EQ(test::RunCli({"timeline", dir / "moving.avi", "-o", dir / "u.csv", "--draw", dir / "drawn.mp4"}).status, 2);
  EXPECT_EQ(test::RunCli({"timeline", dir / "t.csv", "-o", dir / "u.csv", "--draw", dir / "d.avi"}).status, 2);
  EXPECT_EQ(test::RunCli({"timeline", dir / "moving.avi", "-o", dir / "u.csv", "--faces", "two"}).status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "u.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "d.avi"));
}

}  // namespace
}  // namespace fapbayes
