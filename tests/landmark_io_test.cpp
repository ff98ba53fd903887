#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::WriteText;

LandmarkSet Face() { return test::MeanNeutralFace(1.7, 300.25, 211.5); }

TEST(LandmarkIo, CkplusReadsScientificNumbers) {
  std::string text;
  for (int k = 0; k < 68; ++k) text += "   2.1779900e+02   " + std::to_string(100 + k) + ".5000000e+00\n";
  const LandmarkSet set = ParseCkplus(text, "a.txt");
  EXPECT_EQ(set.size(), 68);
  EXPECT_DOUBLE_EQ(set.points(0, 0), 217.799);
  EXPECT_DOUBLE_EQ(set.points(1, 67), 167.5);
  EXPECT_EQ(DetectLandmarkFormat(text, "a.txt"), LandmarkFormat::kCkplus);
}

TEST(LandmarkIo, CkplusRejectsWrongCountsNamingFileAndLine) {
  std::string text;
  for (int k = 0; k < 67; ++k) text += "1 2\n";
  ExpectInputError([&] { ParseCkplus(text, "s01.txt"); }, {"s01.txt:67:", "expected 68 points, found 67"});
  ExpectInputError([&] { ParseCkplus(text + "1 2\n3 4\n", "s01.txt"); }, {"s01.txt:69:", "found more"});
  ExpectInputError([&] { ParseCkplus("1 2\n12.5 abc\n", "s01.txt"); }, {"s01.txt:2:", "expected a y coordinate", "\"abc\""});
  ExpectInputError([&] { ParseCkplus("1 2 3\n", "s01.txt"); }, {"s01.txt:1:", "expected 2 numbers"});
}

TEST(LandmarkIo, RejectsNanInfAndOverflow) {
  ExpectInputError([] { ParseCkplus("nan 2\n", "f.txt"); }, {"f.txt:1:", "finite", "\"nan\""});
  ExpectInputError([] { ParseCkplus("1 -inf\n", "f.txt"); }, {"f.txt:1:", "\"-inf\""});
  ExpectInputError([] { ParseCkplus("1 1e999\n", "f.txt"); }, {"f.txt:1:", "finite"});
  ExpectInputError([] { ParseCkplus("0x10 1\n", "f.txt"); }, {"f.txt:1:", "\"0x10\""});
}

TEST(LandmarkIo, PtsRoundTripsExactly) {
  const LandmarkSet face = Face();
  const std::string text = FormatPts(face);
  EXPECT_EQ(DetectLandmarkFormat(text, "x"), LandmarkFormat::kPts);
  const LandmarkSet back = ParsePts(text, "x.pts");
  EXPECT_EQ(back.points, face.points);
}

TEST(LandmarkIo, CkplusRoundTripsExactly) {
  const LandmarkSet face = Face();
  EXPECT_EQ(ParseCkplus(FormatCkplus(face), "x").points, face.points);
}

TEST(LandmarkIo, FpFileRoundTripsAndComputesFeaturePoints) {
  const LandmarkSet face = Face();
  const std::string text = FormatFpFile(face);
  EXPECT_EQ(DetectLandmarkFormat(text, "x"), LandmarkFormat::kFpFile);
  const LandmarkSet fps = ParseFpFile(text, "x.fp");
  EXPECT_EQ(fps.scheme, LandmarkScheme::kMpeg4Fp);
  EXPECT_EQ(fps.size(), static_cast<int>(IbugFpSources().size()));
  const FeaturePoints a = ToFeaturePoints(face), b = ToFeaturePoints(fps);
  for (const auto& source : IbugFpSources()) {
    ASSERT_TRUE(b.Has(source.fp)) << ToString(source.fp);
    EXPECT_EQ(a.At(source.fp), b.At(source.fp)) << ToString(source.fp);
  }
  // 3.5 is the mean of the six left-eye points 42..47.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 42; i <= 47; ++i) mean += face.points.col(i) / 6.0;
  EXPECT_NEAR((a.At({3, 5}) - mean).norm(), 0.0, 1e-12);
  // And an FP set written again reads back the same.
  EXPECT_EQ(ParseFpFile(FormatFpFile(fps), "y").points.rowwise().sum(), fps.points.rowwise().sum());
}

TEST(LandmarkIo, FpFileRejectsBadLines) {
  ExpectInputError([] { ParseFpFile("3.5 1 2\n3.5 3 4\n", "a.fp"); }, {"a.fp:2:", "3.5 given twice", "line 1"});
  ExpectInputError([] { ParseFpFile("# c\n12.1 1 2\n", "a.fp"); }, {"a.fp:2:", "groups 2-11"});
  ExpectInputError([] { ParseFpFile("3.5 1\n", "a.fp"); }, {"a.fp:1:", "expected \"<group>.<index> x y [z]\""});
  ExpectInputError([] { ParseFpFile("3.5 1 2 zz\n", "a.fp"); }, {"a.fp:1:", "z coordinate"});
  EXPECT_EQ(ParseFpFile("3.5 1 2 7\n", "a.fp").points(1, 0), 2.0);
}

TEST(LandmarkIo, PtsRejectsMalformedHeadersAndTruncation) {
  const std::string good = FormatPts(Face());
  ExpectInputError([&] { ParsePts("version: 1\nn_points: 67\n{\n", "b.pts"); }, {"b.pts:2:", "n_points: 68, found 67"});
  ExpectInputError([&] { ParsePts(good.substr(0, good.size() / 2), "b.pts"); }, {"b.pts:", "truncated"});
  ExpectInputError([&] { ParsePts("version: 1\nn_points: 68\n[\n", "b.pts"); }, {"b.pts:3:", "expected \"{\""});
  std::string extra = good + "1 2\n";
  ExpectInputError([&] { ParsePts(extra, "b.pts"); }, {"b.pts:73:", "end of the file"});
  // Without its version line: a .pts all the same, and the message says what is missing (not "expected an x coordinate").
  const std::string versionless = good.substr(good.find('\n') + 1);
  EXPECT_EQ(DetectLandmarkFormat(versionless, "c.pts"), LandmarkFormat::kPts);
  ExpectInputError([&] { ParsePts(versionless, "c.pts"); }, {"c.pts:1:", "expected \"version: 1\" (a .pts file starts with it", "found \"n_points: 68\""});
}

std::string OpenFaceCsv(const LandmarkSet& face, const std::vector<int>& success) {
  std::string text = "frame, face_id, timestamp, confidence, success";
  for (int k = 0; k < 68; ++k) text += ", x_" + std::to_string(k);
  for (int k = 0; k < 68; ++k) text += ", y_" + std::to_string(k);
  for (int k = 0; k < 68; ++k) text += ", X_" + std::to_string(k);
  text += "\n";
  for (std::size_t r = 0; r < success.size(); ++r) {
    text += std::to_string(r + 1) + ", 0, 0.0, 0.98, " + std::to_string(success[r]);
    for (int k = 0; k < 68; ++k) text += ", " + FormatNumber(face.points(0, k) + static_cast<double>(r));
    for (int k = 0; k < 68; ++k) text += ", " + FormatNumber(face.points(1, k));
    for (int k = 0; k < 68; ++k) text += ", 99";
    text += "\n";
  }
  return text;
}

TEST(LandmarkIo, OpenFaceCsvReadsRowsAndSkipsFailures) {
  const LandmarkSet face = Face();
  const std::string text = OpenFaceCsv(face, {1, 0, 1});
  EXPECT_EQ(DetectLandmarkFormat(text, "of.csv"), LandmarkFormat::kOpenFaceCsv);
  const LandmarkFile file = ParseOpenFaceCsv(text, "of.csv");
  ASSERT_EQ(file.sets.size(), 2u);
  EXPECT_EQ(file.skipped, 1);
  EXPECT_EQ(file.sets[0].points, face.points);
  EXPECT_DOUBLE_EQ(file.sets[1].points(0, 5), face.points(0, 5) + 2.0);  // the third row
  EXPECT_EQ(file.sets[1].source, "of.csv:4");
}

// A file read line by line gives what its text parsed whole gives; one
// over 64 MiB (ten minutes of OpenFace) is read, never held whole, and
// anything else that large is refused with what it would have to be.
TEST(LandmarkIo, OpenFaceCsvIsReadLineByLineAndLargeFilesAreRead) {
  test::TempDir dir;
  const LandmarkSet face = Face();
  std::string text = OpenFaceCsv(face, {1, 0, 1, 1});
  text.insert(text.find('\n') + 1, "\n");  // a blank line after the header: line numbers count it
  test::WriteText(dir / "s.csv", text);
  const LandmarkFile whole = ParseOpenFaceCsv(text, dir / "s.csv");
  const LandmarkFile lines = ReadOpenFaceCsvFile(dir / "s.csv");
  ASSERT_EQ(lines.sets.size(), whole.sets.size());
  EXPECT_EQ(lines.skipped, whole.skipped);
  ASSERT_EQ(lines.rows.size(), whole.rows.size());
  for (std::size_t k = 0; k < whole.sets.size(); ++k) {
    EXPECT_EQ(lines.sets[k].points, whole.sets[k].points) << k;
    EXPECT_EQ(lines.sets[k].source, whole.sets[k].source) << k;
  }
  EXPECT_EQ(lines.sets.back().source, (dir / "s.csv") + ":6");
  // Over kWholeFileBytes: ReadLandmarkFile streams it.
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string row = OpenFaceCsv(face, {1}).substr(header.size());
  std::string big = header;
  big.reserve(kWholeFileBytes + 2 * row.size());
  while (big.size() <= kWholeFileBytes) big += row;
  test::WriteText(dir / "big.csv", big);
  const std::size_t rows = (big.size() - header.size()) / row.size();
  const LandmarkFile read = ReadLandmarkFile(dir / "big.csv");
  EXPECT_EQ(read.sets.size(), rows);
  EXPECT_EQ(read.sets.back().points, face.points);
  big.clear();
  big.shrink_to_fit();
  // A large file of another kind: refused, saying why.
  std::string other = "version: 1\n";
  while (other.size() <= kWholeFileBytes) other += "1.5 2.5\n";
  test::WriteText(dir / "big.pts", other);
  other = std::string();
  ExpectInputError([&] { ReadLandmarkFile(dir / "big.pts"); }, {"big.pts: file is larger than 64 MiB", "only an OpenFace CSV may be larger"});
}

TEST(LandmarkIo, OpenFaceCsvRejectsMissingColumnsAndShortRows) {
  ExpectInputError([] { ParseOpenFaceCsv("frame, x_0, y_0\n1, 2, 3\n", "of.csv"); }, {"of.csv:1:", "missing: x_1"});
  std::string text = OpenFaceCsv(Face(), {1});
  text += "2, 0, 0.0\n";
  ExpectInputError([&] { ParseOpenFaceCsv(text, "of.csv"); }, {"of.csv:3:", "fields as in the header"});
}

// Rows read in one pass where they are plain, split the general way when
// they are not (a quoted field, "+1.5", an empty confidence): the same numbers.
TEST(LandmarkIo, OpenFaceRowsOfEveryShapeGiveTheSameNumbers) {
  const LandmarkSet face = Face();
  const std::string plain = OpenFaceCsv(face, {1, 1, 1});
  std::string odd = plain;
  const auto row = [&](int r) { std::size_t at = 0; for (int k = 0; k <= r; ++k) at = odd.find('\n', at) + 1; return at; };
  odd.replace(row(0), 3, "\"1\",");               // row 1: frame quoted
  const std::size_t r2 = row(1);
  odd.replace(odd.find(", 0.98,", r2), 7, ", ,");      // row 2: no confidence
  const std::size_t r3 = row(2);
  const std::size_t x0 = odd.find(", ", odd.find(", 1", odd.find(", 0.98", r3) + 6) + 1);  // row 3: after success, x_0 with a plus sign
  odd.insert(x0 + 2, "+");
  const LandmarkFile a = ParseOpenFaceCsv(plain, "a.csv"), b = ParseOpenFaceCsv(odd, "b.csv");
  ASSERT_EQ(b.sets.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(a.sets[k].points, b.sets[k].points) << k;
  EXPECT_EQ(b.rows[0].frame, 1.0);
  EXPECT_TRUE(std::isnan(b.rows[1].confidence));
  EXPECT_EQ(a.rows[1].confidence, 0.98);
  // A bad number is named with its line and column, as before.
  std::string bad = plain;
  bad.replace(bad.find(", ", bad.find("0.98", row(1)) + 6), 2, ", x");
  ExpectInputError([&] { ParseOpenFaceCsv(bad, "c.csv"); }, {"c.csv:3:", "x_0"});
}

TEST(LandmarkIo, ImglabXmlReadsBoxesAndParts) {
  std::string xml = "<?xml version='1.0'?>\n<dataset><images>\n<image file='a.jpg'>\n<box top='1' left='2' width='30' height='31'>\n";
  for (int k = 0; k < 68; ++k) xml += "<part name='" + std::string(k < 10 ? "0" : "") + std::to_string(k) + "' x='" + std::to_string(k) + "' y='" + std::to_string(2 * k) + "'/>\n";
  xml += "</box>\n<box top='5' left='5' width='9' height='9'/>\n</image></images></dataset>\n";
  const LandmarkFile file = ParseLandmarks(xml, "f.xml");
  EXPECT_EQ(file.format, LandmarkFormat::kImglabXml);
  ASSERT_EQ(file.sets.size(), 1u);
  EXPECT_EQ(file.skipped, 1);
  EXPECT_EQ(file.sets[0].points(1, 67), 134.0);
  EXPECT_EQ(file.sets[0].image, "a.jpg");
  ASSERT_TRUE(file.sets[0].box.has_value());
  EXPECT_EQ(file.sets[0].box->width, 30.0);
  std::string bad = xml;
  bad.replace(bad.find("x='7'"), 5, "x='q'");
  ExpectInputError([&] { ParseLandmarks(bad, "f.xml"); }, {"f.xml:12:", "\"q\""});
  ExpectInputError([&] { ParseLandmarks(xml.substr(0, 300), "f.xml"); }, {"f.xml:", "well-formed XML"});
}

TEST(LandmarkIo, ImglabXmlReadsDlibAnnotations) {
  FAPBAYES_REQUIRE_SHARED(shared);
  const LandmarkFile train = ReadLandmarkFile(shared + "/data/dlib-faces/training_with_face_landmarks.xml");
  const LandmarkFile testing = ReadLandmarkFile(shared + "/data/dlib-faces/testing_with_face_landmarks.xml");
  EXPECT_EQ(train.sets.size() + testing.sets.size(), 43u);
  EXPECT_EQ(train.sets[0].image, "2007_007763.jpg");
  EXPECT_EQ(train.sets[0].points(0, 0), 201.0);
  EXPECT_EQ(train.sets[0].points(1, 0), 107.0);
}

TEST(LandmarkIo, ReadsFilesAndRejectsEmptyBinaryAndMissingOnes) {
  TempDir dir;
  WriteText(dir / "empty.txt", "  \n\n");
  WriteText(dir / "bin.txt", std::string("1 2\n3 \0\x01\xff 4\n", 12));
  WriteText(dir / "junk.txt", "\x89PNG\r\n\x1a\n garbage");
  ExpectInputError([&] { ReadLandmarkFile(dir / "empty.txt"); }, {dir / "empty.txt", "empty file"});
  ExpectInputError([&] { ReadLandmarkFile(dir / "bin.txt"); }, {dir / "bin.txt:2:", "binary data"});
  ExpectInputError([&] { ReadLandmarkFile(dir / "junk.txt"); }, {dir / "junk.txt:1:", "unrecognised landmark file"});
  ExpectInputError([&] { ReadLandmarkFile(dir / "nope.txt"); }, {dir / "nope.txt", "no such file"});
  ExpectInputError([&] { ReadLandmarkFile(dir.path().string()); }, {"found a directory"});
}

TEST(LandmarkIo, ReadOneLandmarkSetSelectsASetOfAMultiSetFile) {
  TempDir dir;
  const LandmarkSet face = Face();
  WriteText(dir / "of.csv", OpenFaceCsv(face, {1, 1, 1}));
  ExpectInputError([&] { ReadOneLandmarkSet(dir / "of.csv"); }, {"expected one landmark set, found 3", "#k"});
  EXPECT_DOUBLE_EQ(ReadOneLandmarkSet(dir / "of.csv#3").points(0, 0), face.points(0, 0) + 2.0);
  ExpectInputError([&] { ReadOneLandmarkSet(dir / "of.csv#4"); }, {"from 1 to 3"});
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// Photographs go through the landmarker the caller passes in; there is no
// process-wide one: without it, reading a photograph says so.
TEST(LandmarkIo, PhotographsGoThroughTheLandmarkerPassedIn) {
  test::ExpectInputError([] { ReadOneLandmarkSet("face.jpg"); }, {"face.jpg", "photograph", "detection stage"});
  LandmarkSet made;
  made.points = Eigen::Matrix2Xd::Constant(2, 68, 7.0);
  std::vector<std::string> asked;
  const ImageLandmarker images = [&](const std::string& path) {
    asked.push_back(path);
    return made;
  };
  EXPECT_EQ(ReadOneLandmarkSet("face.PNG", images).points(0, 3), 7.0);
  EXPECT_EQ(asked, std::vector<std::string>{"face.PNG"});
  // A dataset reader hands its own landmarker to the samples it loads.
  SampleRef ref;
  ref.id = "p";
  ref.neutral = "n.jpg";
  ref.expressive = "e.bmp";
  auto reader = DatasetReader::FromPair(ref);
  reader->SetImageLandmarker(images);
  std::size_t seen = 0;
  ForEachSample(*reader, BatchOptions{}, [&](const Sample& s) { seen += s.neutral.size() == 68 && s.expressive.size() == 68; });
  EXPECT_EQ(seen, 1u);
  EXPECT_EQ(asked.size(), 3u);
}

}  // namespace
}  // namespace fapbayes
