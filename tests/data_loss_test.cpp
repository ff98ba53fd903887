// The data-loss defects of the new-user and reliability issues (28, 31):
// an output that is an input, two outputs that are one file, synth --force
// on a folder it did not make, runs that race for one output folder,
// temporaries left by signals, a closed stderr or pipe, dangling links,
// outputs of one command written half, drawn videos on a full disk. Each
// test fails on the code before these fixes.
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include <sstream>

#include "core/error.hpp"
#include "core/output.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

namespace fs = std::filesystem;
using test::ReadAll;
using test::RunBinary;
using test::RunCli;
using test::RunShell;
using test::TempDir;
using test::WriteText;

using test::Contains;
using test::kManifest;
using test::kModel;
using test::kRepo;

// The hidden temporaries ("." + name + ".tmp...") left in a folder.
std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && Contains(name, ".tmp")) out.push_back(name);
  }
  return out;
}

// A FAP table of the shipped synthetic pairs, made by extract.
std::string FapTable(const TempDir& dir, const std::string& name = "x.csv") {
  const std::string path = dir / name;
  const auto r = RunCli({"extract", kManifest, "-o", path});
  EXPECT_EQ(r.status, 0) << r.err;
  return path;
}

TEST(DataLoss, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  TempDir dir;
  const std::string x = FapTable(dir);
  const std::string table = ReadAll(x);
  fs::copy_file(kModel, dir / "m.json");
  fs::copy_file(kModel, dir / "m2.json");
  fs::create_symlink(x, dir / "link.csv");
  const std::string model = ReadAll(dir / "m.json");
  const std::vector<std::vector<std::string>> commands = {
      {"classify", x, "-o", x},
      {"classify", x, "-o", dir / "./sub/../x.csv"},  // another spelling of the same file
      {"classify", x, "-o", dir / "link.csv"},        // a link to it
      {"classify", x, "--model", dir / "m.json", "-o", dir / "m.json"},
      {"extract", kManifest, "-o", kManifest},
      {"train", x, "-o", x},
      {"evaluate", x, "--csv", x},
      {"model", "merge", dir / "m.json", dir / "m2.json", "-o", dir / "m.json"},
  };
  fs::create_directories(dir / "sub");
  for (const auto& argv : commands) {
    const auto r = RunCli(argv);
    EXPECT_EQ(r.status, 2) << argv[0] << " " << argv.back() << ": " << r.err;
    EXPECT_TRUE(Contains(r.err, "is the input")) << r.err;
  }
  EXPECT_EQ(ReadAll(x), table);
  EXPECT_EQ(ReadAll(dir / "m.json"), model);
  EXPECT_EQ(ReadAll(kManifest).substr(0, 7), "subject");
  // The same names for different files are fine.
  const auto other = RunCli({"classify", x, "-o", dir / "y.csv"});
  EXPECT_EQ(other.status, 0) << other.err;
}

TEST(DataLoss, AFolderOfOutputsThatHoldsAnInputIsRefused) {
  TempDir dir;
  // A timeline whose --out-dir holds its input would write the input's timeline over it.
  const std::string seq = dir / "seqs/s.csv";
  fs::create_directories(dir / "seqs");
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", seq}).status, 0);
  const std::string before = ReadAll(seq);
  const auto t = RunCli({"timeline", seq, "--out-dir", dir / "seqs"});
  EXPECT_EQ(t.status, 2) << t.err;
  EXPECT_TRUE(Contains(t.err, "holds the input")) << t.err;
  EXPECT_EQ(ReadAll(seq), before);
  const auto self = RunCli({"timeline", seq, "-o", seq});
  EXPECT_EQ(self.status, 2) << self.err;
  EXPECT_EQ(ReadAll(seq), before);
  // synth --force over a dataset that holds the model it draws from.
  ASSERT_EQ(RunCli({"synth", "--out", dir / "ds", "--per-class", "1", "--subjects", "1"}).status, 0);
  fs::copy_file(kModel, dir / "ds/m.json");
  const auto s = RunCli({"synth", "--out", dir / "ds", "--force", "--model", dir / "ds/m.json", "--per-class", "1", "--subjects", "1"});
  EXPECT_EQ(s.status, 2) << s.err;
  EXPECT_TRUE(fs::exists(dir / "ds/m.json"));
}

TEST(DataLoss, TwoOutputsOfOneCommandThatAreOneFileAreRefused) {
  TempDir dir;
  const std::string x = FapTable(dir);
  const auto animate = RunCli({"animate", "neutral@0", "joy@1", "-o", dir / "same.fap", "--plot", dir / "same.fap"});
  EXPECT_EQ(animate.status, 2) << animate.err;
  EXPECT_TRUE(Contains(animate.err, "are the same file")) << animate.err;
  EXPECT_FALSE(fs::exists(dir / "same.fap"));
  const auto evaluate = RunCli({"evaluate", x, "--json", dir / "same.out", "--csv", dir / "./same.out"});
  EXPECT_EQ(evaluate.status, 2) << evaluate.err;
  EXPECT_FALSE(fs::exists(dir / "same.out"));
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  const auto timeline = RunCli({"timeline", dir / "s.csv", "-o", dir / "t.csv", "--events", dir / "t.csv"});
  EXPECT_EQ(timeline.status, 2) << timeline.err;
  EXPECT_FALSE(fs::exists(dir / "t.csv"));
  // A device may be named twice: it is written in place.
  const auto devices = RunCli({"evaluate", x, "--json", "/dev/null", "--csv", "/dev/null"});
  EXPECT_EQ(devices.status, 0) << devices.err;
}

TEST(DataLoss, TimelinesOfSeveralInputsAreWrittenAllOrNone) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full on this machine";
  TempDir dir;
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  const auto events = RunCli({"timeline", dir / "s.csv", "--events", "/dev/full", "-o", dir / "t.csv"});
  EXPECT_EQ(events.status, 1) << events.err;
  EXPECT_FALSE(fs::exists(dir / "t.csv")) << "the timeline was written though its events could not be";
  const auto plot = RunCli({"timeline", dir / "s.csv", "-o", dir / "t.csv", "--plot", "/dev/full"});
  EXPECT_EQ(plot.status, 1) << plot.err;
  EXPECT_FALSE(fs::exists(dir / "t.csv"));
  EXPECT_TRUE(Leftovers(dir.path()).empty());
}

TEST(DataLoss, AnInputNamedLikeTheIndexKeepsItsOwnTimeline) {
  TempDir dir;
  fs::create_directories(dir / "c");
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", dir / "c/timelines.csv"}).status, 0);
  const auto r = RunCli({"timeline", dir / "c/timelines.csv", "--out-dir", dir / "D"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string index = ReadAll(dir / "D/timelines.csv");
  EXPECT_EQ(index.substr(0, 12), "input,output") << index;
  // The index names a file other than itself, and that file holds the timeline.
  const std::string row = index.substr(index.find('\n') + 1);
  const std::string output = row.substr(row.find(',') + 1, row.find(',', row.find(',') + 1) - row.find(',') - 1);
  EXPECT_NE(fs::path(output).filename(), "timelines.csv") << index;
  ASSERT_TRUE(fs::exists(output)) << index;
  EXPECT_EQ(ReadAll(output).substr(0, 15), "source,face_id,") << ReadAll(output).substr(0, 80);
}

TEST(DataLoss, SynthForceReplacesOnlyDatasetsThatSynthMade) {
  TempDir dir;
  WriteText(dir / "userdir/thesis.tex", "important\n");
  WriteText(dir / "userdir/sub/data.bin", "keep\n");
  const auto r = RunCli({"synth", "--out", dir / "userdir", "--force", "--per-class", "1", "--subjects", "1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "is not a dataset made by fapbayes synth")) << r.err;
  EXPECT_EQ(ReadAll(dir / "userdir/thesis.tex"), "important\n");
  EXPECT_EQ(ReadAll(dir / "userdir/sub/data.bin"), "keep\n");
  // A dataset synth made is replaced whole; a link to it stays a link.
  ASSERT_EQ(RunCli({"synth", "--out", dir / "ds", "--per-class", "2", "--subjects", "2", "--seed", "1"}).status, 0);
  fs::create_directory_symlink(dir / "ds", dir / "link");
  const auto again = RunCli({"synth", "--out", dir / "link", "--force", "--per-class", "1", "--subjects", "1", "--seed", "2"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_TRUE(Contains(ReadAll(dir / "ds/synth-info.txt"), "seed: 2,")) << ReadAll(dir / "ds/synth-info.txt");
  // 6 samples of one per class, not 12 of the first run mixed in.
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "ds/landmarks")) files += e.is_regular_file();
  EXPECT_EQ(files, 12u);  // a neutral and an expressive frame each
  EXPECT_TRUE(Leftovers(dir.path()).empty());
  // Standing inside the folder: refused, nothing deleted.
  const auto inside = RunShell("cd '" + (dir / "ds/landmarks") + "' && " + FAPBAYES_BINARY + " synth --out .. --force --per-class 1 --subjects 1");
  EXPECT_EQ(inside.status, 2) << inside.err;
  EXPECT_TRUE(Contains(inside.err, "holds the current folder")) << inside.err;
  EXPECT_TRUE(fs::exists(dir / "ds/synthetic-manifest.csv"));
}

TEST(DataLoss, AFinishedFolderIsNotMovedOverOneThatAnotherRunMadeMeanwhile) {
  TempDir dir;
  WriteText(dir / ".new/a.txt", "this run\n");
  // Another run made the target after this one checked it.
  WriteText(dir / "out/b.txt", "other run\n");
  test::ExpectInputError([&] { MoveFolderIntoPlace(dir / ".new", dir / "out", false); }, {"out", "appeared while this run worked"});
  EXPECT_EQ(ReadAll(dir / "out/b.txt"), "other run\n");
  EXPECT_FALSE(fs::exists(dir / "out/a.txt"));
  // An absent or empty target takes the folder.
  MoveFolderIntoPlace(dir / ".new", dir / "fresh", false);
  EXPECT_EQ(ReadAll(dir / "fresh/a.txt"), "this run\n");
  EXPECT_FALSE(fs::exists(dir / ".new"));
  fs::create_directories(dir / "empty");
  WriteText(dir / ".new2/c.txt", "c\n");
  MoveFolderIntoPlace(dir / ".new2", dir / "empty", false);
  EXPECT_EQ(ReadAll(dir / "empty/c.txt"), "c\n");
  // Replacing: the old folder's files are gone, the new one's in place, no temporary left.
  WriteText(dir / ".new3/d.txt", "d\n");
  MoveFolderIntoPlace(dir / ".new3", dir / "out", true);
  EXPECT_EQ(ReadAll(dir / "out/d.txt"), "d\n");
  EXPECT_FALSE(fs::exists(dir / "out/b.txt"));
  EXPECT_FALSE(fs::exists(dir / ".new3"));
}

TEST(DataLoss, TwoSynthRunsToOneNewFolderDoNotBothSucceed) {
  TempDir dir;
  // Started together; whichever finishes second finds the folder taken (or is refused before work).
  const auto r = RunShell("cd '" + dir.path().string() + "' && { (" + FAPBAYES_BINARY + " synth --out conc --per-class 50 --seed 1 2>e1; echo $? > s1) & (" +
                          FAPBAYES_BINARY + " synth --out conc --per-class 50 --seed 2 2>e2; echo $? > s2) & wait; }");
  ASSERT_EQ(r.status, 0) << r.err;
  const int s1 = std::stoi(ReadAll(dir / "s1")), s2 = std::stoi(ReadAll(dir / "s2"));
  EXPECT_EQ((s1 == 0) + (s2 == 0), 1) << "exit statuses " << s1 << " and " << s2 << "; " << ReadAll(dir / "e1") << ReadAll(dir / "e2");
  const std::string info = ReadAll(dir / "conc/synth-info.txt");
  EXPECT_TRUE(Contains(info, s1 == 0 ? "seed: 1," : "seed: 2,")) << info;
  EXPECT_TRUE(Leftovers(dir.path()).empty());
}

// Runs the binary with default signal dispositions (a test runner or a
// shell may ignore some), waits until `appears` exists, sends `sig`, and
// returns how the process ended (its wait status).
int InterruptWhen(const std::vector<std::string>& argv, const std::string& directory, const std::function<bool()>& appears, int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(s, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::chdir(directory.c_str()) != 0) ::_exit(127);
    std::vector<char*> args;
    std::string binary = FAPBAYES_BINARY;
    args.push_back(binary.data());
    std::vector<std::string> copy = argv;
    for (auto& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(binary.c_str(), args.data());
    ::_exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  while (!appears() && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(DataLoss, SignalsLeaveNoTemporaryFilesOrFolders) {
  TempDir dir;
  const auto has_temp = [&] { return !Leftovers(dir.path()).empty(); };
  // A dataset folder being built (SIGTERM) and a FAP table being written (SIGINT, Ctrl-C).
  const int folder = InterruptWhen({"synth", "--out", "ds", "--per-class", "20000", "--subjects", "50"}, dir.path().string(), has_temp, SIGTERM);
  EXPECT_TRUE(WIFSIGNALED(folder) && WTERMSIG(folder) == SIGTERM) << "wait status " << folder;
  EXPECT_TRUE(Leftovers(dir.path()).empty()) << Leftovers(dir.path()).front();
  EXPECT_FALSE(fs::exists(dir / "ds"));
  const int file = InterruptWhen({"synth", "--format", "fapcsv", "--out", "t.csv", "--per-class", "300000"}, dir.path().string(), has_temp, SIGINT);
  EXPECT_TRUE(WIFSIGNALED(file) && WTERMSIG(file) == SIGINT) << "wait status " << file;
  EXPECT_TRUE(Leftovers(dir.path()).empty()) << Leftovers(dir.path()).front();
  EXPECT_FALSE(fs::exists(dir / "t.csv"));
  // A replace in progress (SIGHUP): the old dataset stays whole.
  ASSERT_EQ(RunCli({"synth", "--out", dir / "old", "--per-class", "3", "--subjects", "2"}).status, 0);
  const std::string manifest = ReadAll(dir / "old/synthetic-manifest.csv");
  const int replace = InterruptWhen({"synth", "--out", "old", "--force", "--per-class", "20000", "--subjects", "50"}, dir.path().string(), has_temp, SIGHUP);
  EXPECT_TRUE(WIFSIGNALED(replace) && WTERMSIG(replace) == SIGHUP) << "wait status " << replace;
  EXPECT_TRUE(Leftovers(dir.path()).empty());
  EXPECT_EQ(ReadAll(dir / "old/synthetic-manifest.csv"), manifest);
}

TEST(DataLoss, AClosedStandardErrorDoesNotLandInTheOutput) {
  TempDir dir;
  const std::string x = FapTable(dir);
  const auto r = RunBinary("classify '" + x + "' -o '" + (dir / "y.csv") + "' 2>&-");
  EXPECT_EQ(r.status, 0);
  const std::string y = ReadAll(dir / "y.csv");
  EXPECT_EQ(y.substr(0, 3), "id,") << y.substr(0, 120);
  EXPECT_FALSE(Contains(y, "accuracy")) << y.substr(0, 120);
}

TEST(DataLoss, AClosedPipeIsAReportedWriteError) {
  TempDir dir;
  ASSERT_EQ(RunCli({"synth", "--format", "fapcsv", "--out", dir / "big.csv", "--per-class", "1000"}).status, 0);
  // bash's PIPESTATUS: the exit status of fapbayes, whose reader stopped after 100 bytes.
  const auto r = RunShell("bash -c '" + std::string(FAPBAYES_BINARY) + " classify \"" + (dir / "big.csv") + "\" 2> \"" + (dir / "err") +
                          "\" | head -c 100 > /dev/null; echo ${PIPESTATUS[0]}'");
  EXPECT_EQ(r.out, "1\n") << "exit status " << r.out << "(141: killed by SIGPIPE)";
  EXPECT_TRUE(Contains(ReadAll(dir / "err"), "write error")) << ReadAll(dir / "err");
}

TEST(DataLoss, LinksAsOutputsLeadWhereTheyPointOrAreRefused) {
  TempDir dir;
  const std::string x = FapTable(dir);
  // A dangling link into a missing folder: refused as a missing folder would be, the link untouched.
  fs::create_symlink("nonexistent_dir/x.csv", dir / "dangling.csv");
  const auto missing = RunCli({"classify", x, "-o", dir / "dangling.csv"});
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_TRUE(Contains(missing.err, "does not exist")) << missing.err;
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.csv"));
  // A dangling link into an existing folder: the file is made where it points, the link kept.
  fs::create_directories(dir / "b");
  fs::create_symlink("b/made.csv", dir / "ahead.csv");
  const auto ahead = RunCli({"classify", x, "-o", dir / "ahead.csv"});
  EXPECT_EQ(ahead.status, 0) << ahead.err;
  EXPECT_TRUE(fs::is_symlink(dir / "ahead.csv"));
  EXPECT_EQ(ReadAll(dir / "b/made.csv").substr(0, 3), "id,");
  // A loop: refused.
  fs::create_symlink("loop2", dir / "loop1");
  fs::create_symlink("loop1", dir / "loop2");
  const auto loop = RunCli({"classify", x, "-o", dir / "loop1"});
  EXPECT_EQ(loop.status, 2) << loop.err;
  EXPECT_TRUE(Contains(loop.err, "loop")) << loop.err;
  EXPECT_TRUE(fs::is_symlink(dir / "loop1"));
}

// A 64 KiB tmpfs at `path` for disk-full tests (root only); false when it cannot be mounted.
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& path) : path_(path) {
    fs::create_directories(path);
    mounted_ = ::mount("tmpfs", path.c_str(), "tmpfs", 0, "size=64k") == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount(path_.c_str());
  }
  bool mounted() const { return mounted_; }

 private:
  std::string path_;
  bool mounted_ = false;
};

TEST(DataLoss, ADrawnVideoOnAFullDiskFailsAndKeepsTheOldFile) {
  TempDir dir;
  SmallDisk full(dir / "full");
  if (!full.mounted()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): the disk-full case is not tested";
  fs::create_directories(dir / "frames");
  for (int i = 10; i < 50; ++i) fs::copy_file(kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg", dir / ("frames/f" + std::to_string(i) + ".jpg"));
  WriteText(dir / "full/d.avi", "OLD\n");
  const auto r = RunCli({"timeline", dir / "frames", "--draw", dir / "full/d.avi", "-o", dir / "t.csv"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "write error")) << r.err;
  EXPECT_EQ(ReadAll(dir / "full/d.avi"), "OLD\n");
  EXPECT_TRUE(Leftovers(dir / "full").empty()) << Leftovers(dir / "full").front();
}

// Damaged media are reported, naming the file, and the run exits 1; what
// could be read is kept (a video's frames) or the item fails alone (a photo).
TEST(DamagedMedia, ACutOrBrokenVideoIsReportedAndItsReadableFramesKept) {
  TempDir dir;
  fs::create_directories(dir / "frames");
  for (int i = 10; i < 50; ++i) fs::copy_file(kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg", dir / ("frames/f" + std::to_string(i) + ".jpg"));
  ASSERT_EQ(RunCli({"timeline", dir / "frames", "--draw", dir / "good.avi", "-o", dir / "t.csv"}).status, 0);
  const std::string good = ReadAll(dir / "good.avi");
  WriteText(dir / "half.avi", good.substr(0, good.size() / 2));
  WriteText(dir / "magic.avi", "RIFX" + good.substr(4));  // the RIFF magic broken
  const auto whole = RunBinary("timeline '" + (dir / "good.avi") + "' -o '" + (dir / "g.csv") + "'");
  EXPECT_EQ(whole.status, 0) << whole.err;
  const auto half = RunBinary("timeline '" + (dir / "half.avi") + "' -o '" + (dir / "h.csv") + "'");
  EXPECT_EQ(half.status, 1) << half.err;
  EXPECT_TRUE(Contains(half.err, dir / "half.avi: damaged or cut video: its container announces 40 frames, 20 could be read")) << half.err;
  EXPECT_TRUE(Contains(half.err, "1 input, 20 frames, 0 events; 1 video damaged or cut")) << half.err;
  EXPECT_FALSE(Contains(half.err, "[mjpeg @")) << half.err;  // FFmpeg's own chatter not printed
  const std::string rows = ReadAll(dir / "h.csv");
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 21);  // the header and the 20 frames read
  const auto magic = RunBinary("timeline '" + (dir / "magic.avi") + "' -o '" + (dir / "m.csv") + "'");
  EXPECT_EQ(magic.status, 1) << magic.err;
  EXPECT_TRUE(Contains(magic.err, dir / "magic.avi: damaged video header: a frame rate of")) << magic.err;
}

TEST(DamagedMedia, AJpegWithDamagedDataFailsAloneWithLibjpegsReason) {
  TempDir dir;
  std::string bytes = ReadAll(kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg");
  for (std::size_t k = 0; k < 50; ++k) bytes[bytes.size() / 4 + k * 997] = static_cast<char>(0x5A + k);  // inside the entropy data
  WriteText(dir / "bad.jpg", bytes);
  const auto r = RunBinary("classify --images '" + (dir / "bad.jpg") + "' '" + kRepo + "/data/photos/2009_004587.jpg' -o '" + (dir / "p.csv") + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, dir / "bad.jpg: cannot decode the jpeg image: damaged JPEG data (libjpeg: ")) << r.err;
  EXPECT_TRUE(Contains(r.err, "2 faces classified in 1 of 2 photographs (0 without a face); 1 photograph and 0 faces failed")) << r.err;
  // Every line is fapbayes's own: libjpeg's warning is not printed raw.
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) EXPECT_EQ(line.rfind("fapbayes classify:", 0), 0u) << line;
  EXPECT_EQ(test::ReadAll(dir / "p.csv").find("bad.jpg"), std::string::npos);
}

TEST(DataLoss, DetectOnAFullDiskLeavesNoUnlistedFiles) {
  TempDir dir;
  SmallDisk full(dir / "full");
  if (!full.mounted()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): the disk-full case is not tested";
  const auto r = RunCli({"detect", kRepo + "/data/photos", "-o", dir / "full/det", "--draw"});
  EXPECT_EQ(r.status, 1) << r.err;
  // Whatever is there is listed in detections.csv; nothing hidden is left.
  if (fs::exists(dir / "full/det")) {
    const std::string listed = ReadAll(dir / "full/det/detections.csv");
    for (const auto& e : fs::directory_iterator(dir / "full/det")) {
      const std::string name = e.path().filename().string();
      if (name == "detections.csv") continue;
      const std::string image = name.substr(0, name.find("_face"));
      EXPECT_TRUE(Contains(listed, name) || Contains(listed, image + ".jpg")) << name << " is not in detections.csv:\n" << listed;
    }
  }
  EXPECT_TRUE(Leftovers(dir / "full").empty()) << Leftovers(dir / "full").front();
}

// strace's fault injection holds a rename of the set for 2 s, so that a
// signal or another run can be placed between two renames (the window is
// microseconds long otherwise). Skipped where strace is missing or ptrace
// is not allowed.
bool StraceWorks() { return RunShell("strace -f -o /dev/null true").status == 0; }
// A shell line that starts fapbayes under strace, its second rename held 2 s, in the background ($s: strace's pid).
// (LeakSanitizer cannot run under ptrace: a sanitized build's leak check is off for this one run.)
std::string HeldAtSecondRename(const std::string& args) {
  return "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 strace -f -o /dev/null -e trace=rename -e inject=rename:delay_enter=2000000:when=2 " + std::string(FAPBAYES_BINARY) + " " + args +
         " > /dev/null 2>&1 & s=$!; ";
}
// The pids whose parent is `pid` (strace's child: fapbayes).
std::string ChildOf(const std::string& pid) {
  return "for p in /proc/[0-9]*; do [ \"$(cut -d\\) -f2 $p/stat 2>/dev/null | cut -d\\  -f3)\" = " + pid + " ] && echo ${p#/proc/}; done";
}
// Waits until `file` no longer reads OLD (the first rename done: the run is held at its second).
std::string UntilReplaced(const std::string& file) { return "for i in $(seq 1 400); do grep -q OLD '" + file + "' || break; sleep 0.05; done; "; }

TEST(DataLoss, ASignalBetweenTwoRenamesOfASetWaitsForTheLast) {
  if (!StraceWorks()) GTEST_SKIP() << "strace is missing or may not trace here: a signal between two renames is not tested";
  TempDir dir;
  const std::string x = FapTable(dir);
  WriteText(dir / "a.json", "OLD\n");
  WriteText(dir / "a.csv", "OLD\n");
  // SIGTERM to fapbayes (strace's child) while its second rename is held.
  const auto r = RunShell("cd '" + dir.path().string() + "' || exit 9; " + HeldAtSecondRename("evaluate '" + x + "' --json a.json --csv a.csv") +
                          UntilReplaced("a.json") + "kill -TERM $(" + ChildOf("$s") + "); wait $s; echo $?");
  EXPECT_EQ(r.out, "143\n") << "exit status " << r.out << "(143: ended by SIGTERM, as the signal asks)";
  // Both files new: the signal waited for the last rename.
  EXPECT_EQ(ReadAll(dir / "a.json").substr(0, 1), "{") << r.err;
  EXPECT_EQ(ReadAll(dir / "a.csv").substr(0, 7), "record,") << "a.csv was left old while a.json is new";
  EXPECT_TRUE(Leftovers(dir.path()).empty()) << Leftovers(dir.path()).front();
}

TEST(DataLoss, TwoRunsWritingTheSameOutputsNeverMixTheirFiles) {
  if (!StraceWorks()) GTEST_SKIP() << "strace is missing or may not trace here: two concurrent commits are not tested";
  TempDir dir;
  ASSERT_EQ(RunCli({"synth", "--format", "fapcsv", "--out", dir / "small.csv", "--per-class", "20", "--subjects", "10"}).status, 0);  // 120 rows
  ASSERT_EQ(RunCli({"synth", "--format", "fapcsv", "--out", dir / "large.csv", "--per-class", "30", "--subjects", "10"}).status, 0);  // 180 rows
  WriteText(dir / "r.json", "OLD\n");
  WriteText(dir / "r.csv", "OLD\n");
  // Run A holds its second rename; run B, started then, commits the same two files.
  const auto r = RunShell("cd '" + dir.path().string() + "' || exit 9; " + HeldAtSecondRename("evaluate small.csv --json r.json --csv r.csv") + UntilReplaced("r.json") +
                          FAPBAYES_BINARY + " evaluate large.csv --json r.json --csv r.csv > /dev/null 2>&1; b=$?; wait $s; echo $? $b");
  EXPECT_EQ(r.out, "0 0\n");
  const std::string json = ReadAll(dir / "r.json"), csv = ReadAll(dir / "r.csv");
  std::size_t in_json = 0, in_csv = 0;
  for (std::size_t at = 0; (at = json.find("{\"fold\":", at)) != std::string::npos; ++at) ++in_json;
  for (std::size_t at = 0; (at = csv.find("\nprediction,", at)) != std::string::npos; ++at) ++in_csv;
  EXPECT_TRUE(in_json == 120 || in_json == 180) << in_json;
  EXPECT_EQ(in_json, in_csv) << "r.json and r.csv come from different runs";
}

TEST(DataLoss, DetectChecksItsFolderBeforeLoadingThePredictor) {
  TempDir dir;
  WriteText(dir / "afile", "x\n");
  // A file where the folder should be: a usage error, before the 95 MB predictor is read (a bad --predictor is not even opened).
  const auto r = RunCli({"detect", kRepo + "/data/photos", "-o", dir / "afile/det", "--predictor", dir / "no-such-predictor.dat"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "is a file")) << r.err;
}

TEST(NewUserRound3, AnEmptyShardWritesEmptyOutputsAndSucceeds) {
  TempDir dir;
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  const auto r = RunCli({"timeline", dir / "s.csv", "--shard", "2/2", "--out-dir", dir / "part2"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "shard 2/2 has no inputs")) << r.err;
  EXPECT_EQ(ReadAll(dir / "part2/timelines.csv"), "input,output,faces,frames,events,status\n");
}

TEST(NewUserRound3, FaceModesAreNeverWrittenBesideADevice) {
  TempDir dir;
  const std::string face = kRepo + "/data/neutral-face.csv", modes = kRepo + "/data/neutral-face-modes.csv";
  const auto r = RunCli({"face", "import", face, "--modes", modes, "-o", "/dev/stdout"});
  std::error_code ec;
  const bool made = fs::exists("/dev/stdout-modes.csv", ec);
  if (made) fs::remove("/dev/stdout-modes.csv", ec);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(made) << "/dev/stdout-modes.csv was written";
  // To a file: both files, whole.
  const auto good = RunCli({"face", "import", face, "--modes", modes, "-o", dir / "f.csv"});
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_TRUE(fs::exists(dir / "f.csv"));
  EXPECT_TRUE(fs::exists(dir / "f-modes.csv"));
}

TEST(NewUserRound3, ATimelineFolderOfAPreviousRunNeedsForceAndLosesOnlyThatRunsFiles) {
  TempDir dir;
  fs::create_directories(dir / "seqs");
  for (const char* name : {"s1.csv", "s2.csv"}) {
    ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "-o", dir / "a.fap", "--landmarks", dir / (std::string("seqs/") + name)}).status, 0);
  }
  ASSERT_EQ(RunCli({"timeline", dir / "seqs", "--out-dir", dir / "tl"}).status, 0);
  WriteText(dir / "tl/notes.txt", "mine\n");
  const auto refused = RunCli({"timeline", dir / "seqs/s1.csv", "--out-dir", dir / "tl"});
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_TRUE(Contains(refused.err, "is not empty")) << refused.err;
  const auto forced = RunCli({"timeline", dir / "seqs/s1.csv", "--out-dir", dir / "tl", "--force"});
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_FALSE(fs::exists(dir / "tl/s2.csv")) << "a stale timeline of the previous run is left; " << forced.err << ReadAll(dir / "tl/timelines.csv");
  EXPECT_TRUE(fs::exists(dir / "tl/s1.csv"));
  EXPECT_EQ(ReadAll(dir / "tl/notes.txt"), "mine\n");
  EXPECT_FALSE(Contains(ReadAll(dir / "tl/timelines.csv"), "s2.csv"));
}

TEST(NewUserRound3, SeveralDrawnTimelinesGoToAFolderNotToAFileNamedLikeAVideo) {
  TempDir dir;
  for (const char* folder : {"frames", "frames2"}) {
    fs::create_directories(dir / folder);
    fs::copy_file(kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg", dir / (std::string(folder) + "/f1.jpg"));
  }
  const auto r = RunCli({"timeline", dir / "frames", dir / "frames2", "--draw", dir / "x.avi", "-o", dir / "two.csv"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.avi"));
}

TEST(NewUserRound3, DrawingsIntoAUsedFolderNeedForceAndReplaceOnlyDrawings) {
  TempDir dir;
  WriteText(dir / "draw/old_emotions.png", "stale\n");
  WriteText(dir / "draw/notes.txt", "mine\n");
  const std::string photo = kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg";
  const auto refused = RunCli({"classify", "--images", photo, "--draw", dir / "draw"});
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_TRUE(Contains(refused.err, "is not empty")) << refused.err;
  const auto forced = RunCli({"classify", "--images", photo, "--draw", dir / "draw", "--force"});
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_FALSE(fs::exists(dir / "draw/old_emotions.png"));
  EXPECT_TRUE(fs::exists(dir / "draw/Tom_Cruise_avp_2014_4_emotions.png"));
  EXPECT_EQ(ReadAll(dir / "draw/notes.txt"), "mine\n");
}

}  // namespace
}  // namespace fapbayes
