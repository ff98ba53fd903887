// What a new user ran into (issue 17): lost output, outputs checked before
// the work, all-or-nothing outputs, conflicting and abbreviated options,
// --version and help, label synonyms. Each test fails on the code before.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "core/labels.hpp"
#include "core/version.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::RunBinary;
using test::RunCli;
using test::TempDir;

const std::string kRepo = FAPBAYES_SOURCE_DIR;
const std::string kManifest = kRepo + "/data/synthetic-ckplus/synthetic-manifest.csv";

bool IsCharacterDevice(const char* path) {
  struct stat st {};
  return ::stat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

TEST(NewUser, AFullDiskOnStandardOutputOrOutputFileFailsTheCommand) {
  if (!IsCharacterDevice("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  for (const std::string command : {"extract", "classify"}) {
    const auto piped = RunBinary(command + " '" + kManifest + "' > /dev/full");
    EXPECT_EQ(piped.status, 1) << command << ": " << piped.err;
    EXPECT_NE(piped.err.find("standard output: write error"), std::string::npos) << piped.err;
    const auto file = RunBinary(command + " '" + kManifest + "' -o /dev/full");
    EXPECT_EQ(file.status, 1) << command << ": " << file.err;
    EXPECT_NE(file.err.find("/dev/full: write error"), std::string::npos) << file.err;
  }
  // A device is written in place, never replaced by a renamed file.
  EXPECT_TRUE(IsCharacterDevice("/dev/full"));
  // The version too is a write that is checked.
  EXPECT_EQ(RunBinary("--version > /dev/full").status, 1);
}

TEST(NewUser, OutputDestinationsAreCheckedBeforeAnyWork) {
  TempDir dir;
  // A folder as -o: a usage error before the work (no accuracy line, nothing written).
  const auto folder = RunCli({"classify", kManifest, "-o", dir.path().string()});
  EXPECT_EQ(folder.status, 2);
  EXPECT_NE(folder.err.find("is a folder"), std::string::npos) << folder.err;
  EXPECT_EQ(folder.err.find("accuracy"), std::string::npos) << folder.err;
  const auto missing = RunCli({"train", kManifest, "-o", dir / "no/such/model.json"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  // Several outputs: one bad destination, none written.
  const auto several = RunCli({"evaluate", kManifest, "--json", dir / "ok.json", "--plot", dir / "no-such-dir/h.png"});
  EXPECT_EQ(several.status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "ok.json"));
  // All good: every output appears.
  const auto good = RunCli({"evaluate", kManifest, "--json", dir / "ok.json", "--csv", dir / "ok.csv", "--plot", dir / "h.png"});
  EXPECT_EQ(good.status, 0) << good.err;
  for (const char* f : {"ok.json", "ok.csv", "h.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_NE(good.out.find(std::string("software: fapbayes ") + Version()), std::string::npos) << good.out;
  EXPECT_NE(test::ReadAll(dir / "ok.json").find("\"software\""), std::string::npos);
}

TEST(NewUser, ConflictingAndAbbreviatedOptionsAreUsageErrors) {
  const auto loso = RunCli({"evaluate", kManifest, "--loso", "--folds", "3"});
  EXPECT_EQ(loso.status, 2);
  EXPECT_NE(loso.err.find("--folds"), std::string::npos) << loso.err;
  EXPECT_NE(loso.err.find("--loso"), std::string::npos) << loso.err;
  for (const char* flag : {"--loso", "--repeats"}) {
    std::vector<std::string> args = {"evaluate", kManifest, "--model", kRepo + "/models/ckplus.json", "--no-train", flag};
    if (std::string(flag) == "--repeats") args.push_back("3");
    const auto r = RunCli(args);
    EXPECT_EQ(r.status, 2) << flag;
    EXPECT_NE(r.err.find(std::string(flag) + " is for cross-validation; --no-train makes no folds"), std::string::npos) << r.err;
  }
  // Boost would take --mod for --model and --form for --format.
  EXPECT_EQ(RunCli({"classify", kManifest, "--mod", kRepo + "/models/ckplus.json"}).status, 2);
  EXPECT_EQ(RunCli({"classify", kManifest, "--form", "csv"}).status, 2);
}

TEST(NewUser, VersionAndHelpOfACommand) {
  const auto version = RunCli({"--version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("fapbayes 0.1.0", 0), 0u) << version.out;
  const auto help = RunCli({"help", "classify"}), direct = RunCli({"classify", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_EQ(help.out, direct.out);
  EXPECT_NE(help.out.find("usage: fapbayes classify"), std::string::npos);
  // Positional arguments are shown in the usage lines, not as --options; each command lists only what it uses.
  EXPECT_EQ(help.out.find("--dataset"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--expressive"), std::string::npos);
  const auto train = RunCli({"train", "--help"});
  EXPECT_EQ(train.out.find("--neutral"), std::string::npos) << train.out;
  EXPECT_EQ(train.out.find("--image "), std::string::npos) << train.out;
  EXPECT_EQ(RunCli({"model", "--help"}).out.find("--inputs"), std::string::npos);
  EXPECT_EQ(RunCli({"detect", "--help"}).out.find("--images"), std::string::npos);
  EXPECT_EQ(RunCli({"train", "--neutral", "a.pts", "--expressive", "b.pts", "-o", "m.json"}).status, 2);
  // Models record the fapbayes that wrote them.
  TempDir dir;
  ASSERT_EQ(RunCli({"train", kManifest, "-o", dir / "m.json"}).status, 0);
  EXPECT_NE(test::ReadAll(dir / "m.json").find(std::string("\"software\":\"fapbayes ") + Version()), std::string::npos);
}

TEST(NewUser, EmotionSynonymsAndOneRuleForUnknown) {
  // Typed in from the README's table.
  const std::vector<std::pair<const char*, Emotion>> synonyms = {
      {"angry", Emotion::kAnger},   {"Disgusted", Emotion::kDisgust}, {"fearful", Emotion::kFear},    {"scared", Emotion::kFear},
      {"afraid", Emotion::kFear},   {"happy", Emotion::kJoy},         {"HAPPINESS", Emotion::kJoy},   {"joyful", Emotion::kJoy},
      {"sad", Emotion::kSadness},   {"surprised", Emotion::kSurprise}, {"neutral", Emotion::kNeutral}};
  for (const auto& [text, emotion] : synonyms) EXPECT_EQ(ParseEmotion(text), emotion) << text;
  EXPECT_FALSE(ParseEmotion("contempt").has_value());
  EXPECT_TRUE(IsUnknownLabel("Unknown"));
  EXPECT_TRUE(IsUnknownLabel(""));
  // A manifest row labelled "unknown" is unlabelled, one labelled "angry" is anger.
  TempDir dir;
  std::string manifest = test::ReadAll(kManifest);
  const std::string base = kRepo + "/data/synthetic-ckplus/";
  std::string out = "subject,emotion,intensity,gender,neutral,expressive,id\n";
  std::stringstream lines(manifest);
  std::string line;
  std::getline(lines, line);
  for (int k = 0; k < 2 && std::getline(lines, line); ++k) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    out += f[0] + "," + (k == 0 ? "angry" : "unknown") + "," + f[2] + "," + f[3] + "," + base + f[4] + "," + base + f[5] + "," + f[6] + "\n";
  }
  test::WriteText(dir / "m.csv", out);
  const auto r = RunCli({"extract", dir / "m.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(",anger,"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
}

TEST(NewUser, TheTableIsAlignedWithoutTrailingSpacesAndExplainsItsStar) {
  TempDir dir;
  // A long id would push its row out of line in a fixed-width table.
  std::string manifest = test::ReadAll(kManifest);
  const std::string base = kRepo + "/data/synthetic-ckplus/";
  std::stringstream lines(manifest);
  std::string line, out = "subject,emotion,intensity,gender,neutral,expressive,id\n";
  std::getline(lines, line);
  for (int k = 0; std::getline(lines, line); ++k) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    out += f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "," + base + f[4] + "," + base + f[5] + "," +
           (k == 3 ? "a_very_long_identifier_of_this_sample_that_is_wider_than_any_column" : f[6]) + "\n";
  }
  test::WriteText(dir / "m.csv", out);
  const auto r = RunCli({"classify", dir / "m.csv", "--format", "table", "--covariance", "diagonal"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> rows;
  std::stringstream text(r.out);
  for (std::string l; std::getline(text, l);) rows.push_back(l);
  ASSERT_GE(rows.size(), 51u);  // header, 48 rows, legend, accuracy
  const std::size_t predicted = rows[0].find("predicted"), reference = rows[0].find("reference");
  ASSERT_NE(predicted, std::string::npos);
  for (std::size_t k = 0; k < 49; ++k) {
    EXPECT_NE(rows[k].back(), ' ') << "trailing space in line " << k;
    EXPECT_EQ(rows[k][predicted - 1], ' ') << rows[k];
    EXPECT_NE(rows[k][predicted], ' ') << rows[k];
    EXPECT_NE(rows[k][reference], ' ') << rows[k];
  }
  // The diagonal classifier gets some wrong (35 of 48): marked, and the mark explained.
  EXPECT_NE(r.out.find("* = the predicted emotion is not the true one"), std::string::npos) << r.out;
}

TEST(NewUser, DegenerateModelsAreWarnedOfOrRefused) {
  TempDir dir;
  ASSERT_EQ(RunCli({"synth", "--out", dir / "one", "--per-class", "1", "--subjects", "1"}).status, 0);
  // One sample per class: no cell has a spread. Warned of cell by cell, refused, nothing written.
  const auto one = RunCli({"train", dir / "one/synthetic-manifest.csv", "-o", dir / "m.json"});
  EXPECT_EQ(one.status, 1);
  EXPECT_NE(one.err.find("warning: the cell joy/mixt/mild has only 1 sample"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("no cell has 2 or more samples"), std::string::npos) << one.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
  // Three per class (mild, strong, mild): the strong cells have one sample each; the model is written, and show flags them.
  ASSERT_EQ(RunCli({"synth", "--out", dir / "three", "--per-class", "3", "--subjects", "3"}).status, 0);
  const auto three = RunCli({"train", dir / "three/synthetic-manifest.csv", "-o", dir / "m3.json"});
  EXPECT_EQ(three.status, 0) << three.err;
  EXPECT_NE(three.err.find("warning: the cell anger/mixt/strong has only 1 sample"), std::string::npos) << three.err;
  const auto show = RunCli({"model", "show", dir / "m3.json"});
  EXPECT_NE(show.out.find("cells of fewer than 2 samples, left out by the classifier: anger/mixt/strong"), std::string::npos) << show.out;
}

TEST(NewUser, ModelMergeTakesAnyNumberButNotAModelTwice) {
  TempDir dir;
  for (const auto& [name, seed] : std::vector<std::pair<std::string, std::string>>{{"a", "1"}, {"b", "2"}, {"c", "3"}}) {
    ASSERT_EQ(RunCli({"synth", "--out", dir / name, "--per-class", "4", "--subjects", "2", "--seed", seed}).status, 0);
    ASSERT_EQ(RunCli({"train", dir / (name + "/synthetic-manifest.csv"), "-o", dir / (name + ".json")}).status, 0);
  }
  const auto three = RunCli({"model", "merge", dir / "a.json", dir / "b.json", dir / "c.json", "-o", dir / "abc.json"});
  ASSERT_EQ(three.status, 0) << three.err;
  // 4 samples per class in each: 12 in the merged model (2 mild + 2 strong per input: 6 each).
  EXPECT_NE(test::ReadAll(dir / "abc.json").find("{\"emotion\":\"joy\",\"intensity\":\"mild\",\"n\":6.0}"), std::string::npos)
      << test::ReadAll(dir / "abc.json").substr(0, 2000);
  const auto twice = RunCli({"model", "merge", dir / "a.json", dir / "b.json", dir / "a.json", "-o", dir / "aba.json"});
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("merging a model with itself"), std::string::npos) << twice.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "aba.json"));
  EXPECT_EQ(RunCli({"model", "merge", dir / "a.json", "-o", dir / "x.json"}).status, 2);
}

TEST(NewUser, AFapTableIsAFileAndKeyFramesAreArguments) {
  TempDir dir;
  const auto table = RunCli({"synth", "--format", "fapcsv", "--out", dir / "syn.csv", "--per-class", "2"});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "syn.csv"));
  EXPECT_EQ(test::ReadAll(dir / "syn.csv").rfind("id,subject,emotion,intensity,gender,reference,f3_open_jaw", 0), 0u);
  EXPECT_EQ(RunCli({"synth", "--format", "fapcsv", "-o", dir / "syn.csv"}).status, 2);  // exists: --force to replace
  EXPECT_EQ(RunCli({"synth", "--format", "fapcsv", "-o", dir / "syn.csv", "--force"}).status, 0);
  // Malformed key frames and an existing synth folder are usage errors (2), as the README defines.
  EXPECT_EQ(RunCli({"animate", "joy@1", "bogus@2", "-o", dir / "a.fap"}).status, 2);
  ASSERT_EQ(RunCli({"synth", "--out", dir / "ds", "--per-class", "1"}).status, 0);
  EXPECT_EQ(RunCli({"synth", "--out", dir / "ds", "--per-class", "1"}).status, 2);
}

TEST(NewUser, DetectRefusesToMixTwoRunsInOneFolder) {
  if (!std::filesystem::exists("/usr/share/dlib/shape_predictor_68_face_landmarks.dat")) GTEST_SKIP() << "no shape predictor (apt-get install libdlib-data)";
  TempDir dir;
  const std::string photos = kRepo + "/data/photos";
  ASSERT_EQ(RunCli({"detect", photos, "-o", dir / "out"}).status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/Tom_Cruise_avp_2014_4_face1.pts"));
  const auto again = RunCli({"detect", photos + "/2008_002506.jpg", "-o", dir / "out"});
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  // --force removes the previous run's files: only this run's remain.
  ASSERT_EQ(RunCli({"detect", photos + "/2008_002506.jpg", "-o", dir / "out", "--force"}).status, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "out/Tom_Cruise_avp_2014_4_face1.pts"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/2008_002506_face3.pts"));
  // OpenFace's confidence column is in [0, 1]: dlib's detector score goes to a column of its own.
  ASSERT_EQ(RunCli({"detect", photos + "/2008_002506.jpg", "-o", dir / "of", "--format", "openface-csv"}).status, 0);
  const std::string csv = test::ReadAll(dir / "of/2008_002506.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.substr(header.size() - 16), ", detector_score");
  EXPECT_EQ(csv.substr(csv.find('\n') + 1, 12), "1, 0, 0, , 1");
}

TEST(NewUser, MessagesSayWhatTheInputIs) {
  // A CSV with comments is not an FP file.
  const auto csv = RunCli({"extract", "--neutral", kRepo + "/data/neutral-face.csv", "--expressive", kRepo + "/data/neutral-face.csv"});
  EXPECT_EQ(csv.status, 1);
  EXPECT_NE(csv.err.find("unrecognised landmark file: a CSV whose header has no x_0..x_67 columns"), std::string::npos) << csv.err;
  // A photograph given as a dataset: which options take photographs.
  const auto photo = RunCli({"classify", kRepo + "/data/photos/2008_002506.jpg"});
  EXPECT_EQ(photo.status, 2);
  EXPECT_NE(photo.err.find("is a photograph, not a dataset"), std::string::npos) << photo.err;
  EXPECT_NE(photo.err.find("--images"), std::string::npos) << photo.err;
  // An emotion the model lacks altogether: which emotions it has.
  TempDir dir;
  const auto animate = RunCli({"animate", "anger@1", "neutral@2", "--model", kRepo + "/models/paper-table2.json", "-o", dir / "a.fap"});
  EXPECT_EQ(animate.status, 1);
  EXPECT_NE(animate.err.find("no anger cells at all (it has joy, surprise)"), std::string::npos) << animate.err;
}

TEST(NewUser, IdsAreUniqueInADataset) {
  TempDir dir;
  const std::string base = kRepo + "/data/synthetic-ckplus/landmarks/synth001/";
  const std::string n = base + "synth001_anger_0001_neutral.txt", e = base + "synth001_anger_0001_expressive.txt";
  // No id column: two rows of the same expressive file; the second gets its line number.
  test::WriteText(dir / "m.csv", "subject,emotion,intensity,gender,neutral,expressive\ns1,anger,mild,," + n + "," + e + "\ns2,joy,mild,,," + e + "\n");
  const auto r = RunCli({"extract", dir / "m.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\nsynth001_anger_0001_expressive,s1,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nsynth001_anger_0001_expressive_row3,s2,"), std::string::npos) << r.out;
  // An id given twice is an error naming both lines; the other rows go on.
  test::WriteText(dir / "d.csv", "subject,emotion,intensity,gender,neutral,expressive,id\ns1,anger,mild,," + n + "," + e + ",a\ns2,joy,mild,," + n + "," + e +
                                     ",a\ns3,joy,mild,," + n + "," + e + ",b\n");
  const auto d = RunCli({"extract", dir / "d.csv"});
  EXPECT_EQ(d.status, 1);
  EXPECT_NE(d.err.find(dir / "d.csv:3: expected a unique id, found \"a\" again (first at line 2)"), std::string::npos) << d.err;
  EXPECT_EQ(std::count(d.out.begin(), d.out.end(), '\n'), 3) << d.out;
}

TEST(NewUser, TheReadmesFirstCommandClassifiesTheShippedPhotographs) {
  if (!std::filesystem::exists("/usr/share/dlib/shape_predictor_68_face_landmarks.dat")) GTEST_SKIP() << "no shape predictor (apt-get install libdlib-data)";
  const auto r = RunCli({"classify", "--images", kRepo + "/data/photos", "--format", "table"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 6) << r.out;  // header and the six faces of the three photos
  EXPECT_EQ(r.out.rfind("image", 0), 0u);
  EXPECT_NE(r.out.find("Tom_Cruise_avp_2014_4.jpg"), std::string::npos);
  EXPECT_NE(r.err.find("6 faces classified in 3 of 3 photographs (0 without a face)"), std::string::npos) << r.err;
  EXPECT_NE(test::ReadAll(kRepo + "/README.md").find("./build/fapbayes classify --images data/photos --format table\n```"), std::string::npos);
}

TEST(NewUser, ProgressOnATerminalHasItsOwnLineClearedBeforeMessages) {
  if (!std::filesystem::exists("/usr/share/dlib/shape_predictor_68_face_landmarks.dat")) GTEST_SKIP() << "no shape predictor (apt-get install libdlib-data)";
  if (test::RunShell("command -v script").status != 0) GTEST_SKIP() << "no script(1) to run on a pseudo-terminal";
  TempDir dir;
  const std::string photos = kRepo + "/data/photos";
  // script(1) runs the command on a pseudo-terminal: the terminal path of the progress line.
  const auto r = test::RunShell("script -qec \"'" + std::string(FAPBAYES_BINARY) + "' detect '" + photos + "' '" + photos + "/Tom_Cruise_avp_2014_4.jpg' '" +
                                (dir / "missing.jpg") + "' -o '" + (dir / "out") + "' --threads 1\" /dev/null");
  const std::string& t = r.out;
  EXPECT_NE(t.find(" of 5 images, "), std::string::npos) << t;  // what it counts, of the total, and a rate
  // Every message starts on a clean line: after a newline, or after the erase of the progress line.
  for (std::size_t at = t.find("fapbayes detect:"); at != std::string::npos; at = t.find("fapbayes detect:", at + 1)) {
    const bool clean = at == 0 || t[at - 1] == '\n' || (at >= 4 && t.compare(at - 4, 4, "\r\033[K") == 0);
    EXPECT_TRUE(clean) << "message glued to the progress line: " << t.substr(at >= 40 ? at - 40 : 0, 80);
  }
  EXPECT_NE(t.find("7 faces in 4 of 5 images"), std::string::npos) << t;
  EXPECT_EQ(test::RunCli({"detect", photos + "/Tom_Cruise_avp_2014_4.jpg", "-o", dir / "one"}).err.find("1 face in 1 of 1 image\n"), 0u + std::string("fapbayes detect: ").size());
}

}  // namespace
}  // namespace fapbayes
