#include <gtest/gtest.h>

#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::WriteText;

std::string Frame(double shift) {
  LandmarkSet face = test::MeanNeutralFace(1.0, 300 + shift, 200);
  return FormatCkplus(face);
}

// A CK+ tree: two labelled sequences, one contempt, one without a label.
void MakeCkplusTree(const TempDir& dir) {
  for (const auto& [subject, seq, code] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"S005", "001", "   3.0000000e+00"}, {"S010", "002", "   2.0000000e+00"}, {"S011", "001", ""}, {"S012", "004", "5"}}) {
    const std::string stem = subject + "_" + seq + "_";
    for (int f = 1; f <= 3; ++f) {
      WriteText(dir / ("Landmarks/" + subject + "/" + seq + "/" + stem + "0000000" + std::to_string(f) + "_landmarks.txt"), Frame(f));
    }
    if (!code.empty()) WriteText(dir / ("Emotion/" + subject + "/" + seq + "/" + stem + "00000003_emotion.txt"), code + "\n");
  }
}

std::vector<SampleRef> ReadAllRefs(DatasetReader& reader, std::vector<std::string>* errors = nullptr) {
  std::vector<SampleRef> refs;
  while (true) {
    try {
      SampleRef ref;
      if (!reader.Next(ref)) break;
      refs.push_back(ref);
    } catch (const InputError& e) {
      if (!errors) throw;
      errors->push_back(e.what());
    }
  }
  return refs;
}

TEST(Dataset, CkplusTreeGivesFirstAndLastFramesAndSkipsContemptAndUnlabelled) {
  TempDir dir;
  MakeCkplusTree(dir);
  auto reader = DatasetReader::Open(dir.path().string());
  const auto refs = ReadAllRefs(*reader);
  ASSERT_EQ(refs.size(), 2u);
  EXPECT_EQ(reader->skipped(), 2);
  EXPECT_EQ(refs[0].id, "S005_001");
  EXPECT_EQ(refs[0].subject, "S005");
  EXPECT_EQ(refs[0].emotion, Emotion::kDisgust);
  EXPECT_EQ(refs[0].intensity, Intensity::kStrong);
  EXPECT_EQ(refs[0].gender, Gender::kUnknown);
  EXPECT_NE(refs[0].neutral.find("S005_001_00000001_landmarks.txt"), std::string::npos);
  EXPECT_NE(refs[0].expressive.find("S005_001_00000003_landmarks.txt"), std::string::npos);
  EXPECT_EQ(refs[1].emotion, Emotion::kJoy);
  const Sample s = LoadSample(refs[1]);
  EXPECT_DOUBLE_EQ(s.expressive.points(0, 0) - s.neutral.points(0, 0), 2.0);
}

TEST(Dataset, CkplusBadEmotionCodeIsAnErrorAndTheReaderGoesOn) {
  TempDir dir;
  MakeCkplusTree(dir);
  WriteText(dir / "Emotion/S005/001/S005_001_00000003_emotion.txt", "9\n");
  auto reader = DatasetReader::Open(dir.path().string());
  std::vector<std::string> errors;
  const auto refs = ReadAllRefs(*reader, &errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("S005_001_00000003_emotion.txt:1: expected a CK+ emotion code 1-7, found \"9\""), std::string::npos) << errors[0];
  EXPECT_EQ(refs.size(), 1u);
  ExpectInputError([&] { DatasetReader::Open((dir / "Landmarks")); }, {"no Landmarks/ folder"});
}

std::string Manifest(const std::string& rows) { return "subject,emotion,intensity,gender,neutral,expressive\n" + rows; }

TEST(Dataset, ManifestResolvesPathsAndLabels) {
  TempDir dir;
  WriteText(dir / "faces/n.txt", Frame(0));
  WriteText(dir / "faces/e.txt", Frame(1));
  WriteText(dir / "m.csv", Manifest("s1,joy,mild,female,faces/n.txt,faces/e.txt\n\ns2,,,,faces/n.txt,faces/e.txt\n"));
  auto reader = DatasetReader::Open(dir / "m.csv");
  const auto refs = ReadAllRefs(*reader);
  ASSERT_EQ(refs.size(), 2u);
  EXPECT_EQ(refs[0].emotion, Emotion::kJoy);
  EXPECT_EQ(refs[0].intensity, Intensity::kMild);
  EXPECT_EQ(refs[0].gender, Gender::kFemale);
  EXPECT_EQ(refs[0].id, "e");
  EXPECT_EQ(refs[0].origin, dir / "m.csv" + ":2");
  EXPECT_FALSE(refs[1].emotion.has_value());
  EXPECT_EQ(refs[1].intensity, Intensity::kUnknown);
  EXPECT_EQ(refs[1].origin, dir / "m.csv" + ":4");
  EXPECT_EQ(LoadSample(refs[0]).neutral.size(), 68);
}

TEST(Dataset, ManifestErrorsNameTheLineAndTheReaderGoesOn) {
  TempDir dir;
  WriteText(dir / "n.txt", Frame(0));
  WriteText(dir / "m.csv", Manifest("s1,rage,strong,male,n.txt,n.txt\n"
                                    "s2,joy,strong,male,n.txt,missing.txt\n"
                                    "s3,joy,loud,male,n.txt,n.txt\n"
                                    "s4,joy,strong,x,n.txt,n.txt\n"
                                    "s5,joy,strong\n"
                                    "s6,fear,strong,male,n.txt,n.txt\n"));
  auto reader = DatasetReader::Open(dir / "m.csv");
  std::vector<std::string> errors;
  const auto refs = ReadAllRefs(*reader, &errors);
  ASSERT_EQ(refs.size(), 2u);  // s2 lists a missing file: found when it is loaded
  EXPECT_EQ(refs[0].subject, "s2");
  EXPECT_EQ(refs[1].subject, "s6");
  ASSERT_EQ(errors.size(), 4u);
  const std::string m = dir / "m.csv";
  EXPECT_NE(errors[0].find(m + ":2: expected an emotion"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("\"rage\""), std::string::npos);
  EXPECT_NE(errors[1].find(m + ":4: expected an intensity"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find(m + ":5: expected a gender"), std::string::npos) << errors[2];
  EXPECT_NE(errors[3].find(m + ":6: expected 6 fields"), std::string::npos) << errors[3];
  // The missing file is named with the manifest line that lists it.
  std::vector<std::string> load_errors;
  BatchOptions o;
  o.on_error = [&](const InputError& e) { load_errors.push_back(e.what()); };
  auto again = DatasetReader::Open(m);
  ForEachSample(*again, o, [](const Sample&) {});
  ASSERT_EQ(load_errors.size(), 5u);
  EXPECT_NE(load_errors[1].find(dir / "missing.txt: no such file (sample missing, listed at " + m + ":3)"), std::string::npos) << load_errors[1];
}

TEST(Dataset, ManifestWithMissingColumnsIsRejected) {
  TempDir dir;
  WriteText(dir / "m.csv", "subject,emotion,neutral\n");
  ExpectInputError([&] { DatasetReader::Open(dir / "m.csv"); }, {dir / "m.csv:1:", "missing: intensity, gender, expressive"});
  WriteText(dir / "e.csv", "");
  ExpectInputError([&] { DatasetReader::Open(dir / "e.csv"); }, {dir / "e.csv", "empty manifest"});
}

TEST(Dataset, ForEachSampleGoesOnPastBadSamplesOrStopsWhenStrict) {
  TempDir dir;
  WriteText(dir / "n.txt", Frame(0));
  WriteText(dir / "bad.txt", "1 2\n");
  WriteText(dir / "m.csv", Manifest("a,joy,,,n.txt,n.txt\nb,joy,,,n.txt,bad.txt\nc,joy,,,n.txt,n.txt\n"));
  std::vector<std::string> seen, errors;
  BatchOptions options;
  options.on_error = [&](const InputError& e) { errors.push_back(e.what()); };
  auto reader = DatasetReader::Open(dir / "m.csv");
  const auto summary = ForEachSample(*reader, options, [&](const Sample& s) { seen.push_back(s.ref.subject); });
  EXPECT_EQ(seen, (std::vector<std::string>{"a", "c"}));
  EXPECT_EQ(summary.processed, 2u);
  EXPECT_EQ(summary.failed, 1u);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find(dir / "bad.txt:1: expected 68 points, found 1"), std::string::npos) << errors[0];
  options.strict = true;
  auto again = DatasetReader::Open(dir / "m.csv");
  EXPECT_THROW(ForEachSample(*again, options, [](const Sample&) {}), InputError);
}

TEST(Dataset, ParallelLoadingKeepsTheOrderOfSamplesAndErrors) {
  // More entries than two load-ahead buffers, with bad manifest lines, missing
  // and malformed files around the buffer boundaries and at the very end.
  TempDir dir;
  WriteText(dir / "bad.txt", "1 2\n");
  std::string rows;
  const std::size_t n = 2 * kLoadAhead + 37;
  std::size_t bad = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string file = "f" + std::to_string(k) + ".txt";
    WriteText(dir / file, Frame(static_cast<double>(k)));
    const std::string subject = "s" + std::to_string(k);
    if (k % 97 == 5 || k == kLoadAhead - 1) {
      rows += subject + ",rage,strong,male,f0.txt," + file + "\n";  // a bad entry of the reader
      ++bad;
    } else if (k == kLoadAhead || k == n - 1) {
      rows += subject + ",joy,strong,male,f0.txt,missing.txt\n";
      ++bad;
    } else if (k % 50 == 3) {
      rows += subject + ",joy,strong,male,bad.txt," + file + "\n";
      ++bad;
    } else {
      rows += subject + ",joy,strong,male,f0.txt," + file + "\n";
    }
  }
  WriteText(dir / "m.csv", Manifest(rows));
  const auto run = [&](int threads, std::vector<std::string>& events) {
    BatchOptions o;
    o.threads = threads;
    o.on_error = [&](const InputError& e) { events.push_back(std::string("error ") + e.what()); };
    auto reader = DatasetReader::Open(dir / "m.csv");
    return ForEachSample(*reader, o, [&](const Sample& s) {
      events.push_back(s.ref.subject + " " + FormatNumber(s.expressive.points(0, 0)));
    });
  };
  std::vector<std::string> one, two, four;
  const BatchSummary a = run(1, one), b = run(2, two), c = run(4, four);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, four);
  EXPECT_EQ(a.processed, b.processed);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.failed, c.failed);
  EXPECT_EQ(a.processed + a.failed, n);
  EXPECT_EQ(a.failed, bad);
  ASSERT_EQ(one.size(), n);
  // Each sample comes with its own files, in the manifest's order.
  EXPECT_EQ(one[1].substr(0, 3), "s1 ");
  EXPECT_EQ(one.back().substr(0, 6), "error ");
  EXPECT_NE(one.back().find("listed at " + (dir / "m.csv") + ":" + std::to_string(n + 1)), std::string::npos) << one.back();
  // Strict: the first bad sample stops the batch, whatever is loading ahead.
  BatchOptions strict;
  strict.strict = true;
  strict.threads = 2;
  auto reader = DatasetReader::Open(dir / "m.csv");
  std::size_t delivered = 0;
  EXPECT_THROW(ForEachSample(*reader, strict, [&](const Sample&) { ++delivered; }), InputError);
  EXPECT_EQ(delivered, 3u);  // s0, s1, s2; s3 lists bad.txt
}

}  // namespace
}  // namespace fapbayes
