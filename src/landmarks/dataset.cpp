#include "landmarks/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <functional>
#include <unordered_map>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "landmarks/landmark_io.hpp"

namespace fapbayes {

namespace fs = std::filesystem;

Sample LoadSample(const SampleRef& ref, const ImageLandmarker& images) {
  Sample s{ref, {}, ReadOneLandmarkSet(ref.expressive, images)};
  if (!ref.neutral.empty()) s.neutral = ReadOneLandmarkSet(ref.neutral, images);
  return s;
}

void DatasetReader::Skip(std::string reason) {
  ++skipped_;
  if (skip_reasons_.size() < 20) skip_reasons_.push_back(std::move(reason));
}

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

namespace {

std::vector<fs::path> SortedEntries(const fs::path& dir, bool directories) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec) == directories) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class CkplusReader : public DatasetReader {
 public:
  explicit CkplusReader(const std::string& root) : root_(root) {
    if (!fs::is_directory(root_ / "Landmarks")) {
      throw InputError(root, "expected a CK+ root with Landmarks/ and Emotion/ folders, found no Landmarks/ folder");
    }
    if (!fs::is_directory(root_ / "Emotion")) {
      throw InputError(root, "expected a CK+ root with Landmarks/ and Emotion/ folders, found no Emotion/ folder");
    }
    for (const auto& subject : SortedEntries(root_ / "Landmarks", true)) {
      for (const auto& sequence : SortedEntries(subject, true)) sequences_.push_back(sequence);
    }
    if (sequences_.empty()) throw InputError((root_ / "Landmarks").string(), "expected Landmarks/<subject>/<sequence>/ folders, found none");
  }

  bool Next(SampleRef& out) override {
    while (next_ < sequences_.size()) {
      const fs::path seq_dir = sequences_[next_++];
      const std::string subject = seq_dir.parent_path().filename().string();
      const std::string seq = seq_dir.filename().string();
      std::vector<fs::path> frames;
      for (const auto& f : SortedEntries(seq_dir, false)) {
        if (f.extension() == ".txt") frames.push_back(f);
      }
      const std::string where = seq_dir.string();
      if (frames.size() < 2) throw InputError(where, "expected at least 2 landmark frames, found " + std::to_string(frames.size()));
      const fs::path emotion_dir = root_ / "Emotion" / subject / seq;
      std::vector<fs::path> labels;
      for (const auto& f : SortedEntries(emotion_dir, false)) {
        if (f.extension() == ".txt") labels.push_back(f);
      }
      if (labels.empty() && keep_unlabelled_) {
        out = SampleRef{subject + "_" + seq, subject, std::nullopt, Intensity::kStrong, Gender::kUnknown, frames.front().string(), frames.back().string(), where};
        return true;
      }
      if (labels.empty()) {
        Skip(where + ": no emotion file");
        continue;
      }
      if (labels.size() > 1) throw InputError(emotion_dir.string(), "expected one emotion file, found " + std::to_string(labels.size()));
      const std::string label_path = labels.front().string();
      const std::string text = ReadTextFile(label_path, 4096);
      const auto tokens = SplitWhitespace(text);
      if (tokens.size() != 1) throw InputError(label_path, 1, "expected one CK+ emotion code, found " + Quote(Trim(text)));
      const double code = ParseDouble(tokens[0], {label_path, 1}, "a CK+ emotion code");
      if (code == 2.0) {
        Skip(where + ": contempt (CK+ code 2) is not one of the six emotions");
        continue;
      }
      const auto emotion = code == std::floor(code) ? EmotionFromCkplusCode(static_cast<int>(code)) : std::nullopt;
      if (!emotion) throw InputError(label_path, 1, "expected a CK+ emotion code 1-7, found " + Quote(tokens[0]));
      out = SampleRef{subject + "_" + seq, subject, emotion, Intensity::kStrong, Gender::kUnknown,
                      frames.front().string(), frames.back().string(), where};
      return true;
    }
    return false;
  }

 private:
  fs::path root_;
  std::vector<fs::path> sequences_;
  std::size_t next_ = 0;
};

class ManifestReader : public DatasetReader {
 public:
  explicit ManifestReader(const std::string& path) : path_(path), file_(path, std::ios::binary), lines_(file_, path) {
    if (!file_) throw InputError(path, "cannot open the manifest");
    base_ = fs::path(path).parent_path();
    std::string_view header;
    while (lines_.Next(header) && Trim(header).empty()) {
    }
    if (Trim(header).empty()) throw InputError(path, "empty manifest: expected a header subject,emotion,intensity,gender,neutral,expressive");
    const auto names = SplitCsvLine(header, {path_, lines_.line_number()});
    columns_ = names.size();
    std::string missing;
    for (auto [name, slot] : {std::pair{"subject", &subject_}, {"emotion", &emotion_}, {"intensity", &intensity_},
                              {"gender", &gender_}, {"neutral", &neutral_}, {"expressive", &expressive_}, {"id", &id_}}) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it != names.end()) {
        *slot = static_cast<int>(it - names.begin());
      } else if (std::string(name) != "id") {
        missing += (missing.empty() ? "" : ", ") + std::string(name);
      }
    }
    if (!missing.empty()) {
      throw InputError(path_, lines_.line_number(),
                       "expected manifest columns subject,emotion,intensity,gender,neutral,expressive; missing: " + missing);
    }
  }

  bool Next(SampleRef& out) override {
    std::string_view line;
    while (lines_.Next(line)) {
      if (Trim(line).empty()) continue;
      const Location at{path_, lines_.line_number()};
      const auto f = SplitCsvLine(line, at);
      if (f.size() != columns_) {
        Fail(at, "expected " + std::to_string(columns_) + " fields as in the header, found " + std::to_string(f.size()));
      }
      auto field = [&](int col) -> const std::string& { return f[static_cast<std::size_t>(col)]; };
      SampleRef ref;
      ref.origin = path_ + ":" + std::to_string(at.line);
      ref.subject = field(subject_);
      if (ref.subject.empty()) Fail(at, "expected a subject, found an empty field");
      if (!IsUnknownLabel(field(emotion_))) {
        ref.emotion = ParseEmotion(field(emotion_));
        if (!ref.emotion) Fail(at, "expected an emotion (" + EmotionNameList() + ", a synonym such as happy, or empty or unknown), found " + Quote(field(emotion_)));
      }
      const auto intensity = ParseIntensity(field(intensity_));
      if (!intensity) Fail(at, "expected an intensity (mild, strong, none or empty), found " + Quote(field(intensity_)));
      ref.intensity = *intensity;
      const auto gender = ParseGender(field(gender_));
      if (!gender) Fail(at, "expected a gender (female, male or empty), found " + Quote(field(gender_)));
      ref.gender = *gender;
      // An empty neutral: a face without a neutral frame (measured against the mean face).
      ref.neutral = field(neutral_).empty() ? std::string() : Resolve(field(neutral_), "neutral", at);
      ref.expressive = Resolve(field(expressive_), "expressive", at);
      // Ids are unique in a dataset: an id made from the expressive file's
      // name that another row already has gets the row's line number; an id
      // given twice is an error. (64-bit hashes: 16 bytes or so a row.)
      const bool given = id_ >= 0 && !field(id_).empty();
      ref.id = given ? field(id_) : fs::path(field(expressive_)).stem().string();
      // (The value: line * 2, + 1 when the id was made from a file name rather than given.)
      const auto seen = ids_.emplace(std::hash<std::string>()(ref.id), at.line * 2 + (given ? 0 : 1));
      if (!seen.second) {
        const std::size_t line = seen.first->second / 2;
        const bool made = seen.first->second % 2 == 1;
        if (given) {
          Fail(at, "expected a unique id, found " + Quote(ref.id) + " again (" +
                       (made ? "line " + std::to_string(line) + " has it as the id made from its file name" : "first at line " + std::to_string(line)) + ")");
        }
        // A made id: the row's line added, and a count after it should that be taken too (by an id given earlier).
        const std::string base = ref.id + "_row" + std::to_string(at.line);
        ref.id = base;
        for (int k = 2; !ids_.emplace(std::hash<std::string>()(ref.id), at.line * 2 + 1).second; ++k) ref.id = base + "-" + std::to_string(k);
      }
      out = std::move(ref);
      return true;
    }
    return false;
  }

 private:
  std::string Resolve(const std::string& relative, const char* column, const Location& at) const {
    if (relative.empty()) Fail(at, std::string("expected a landmark file in column ") + column + ", found an empty field");
    const fs::path p = fs::path(relative).is_absolute() ? fs::path(relative) : base_ / relative;
    // Existence is checked when the sample is loaded (one system call less
    // per file); the error then names the file and this manifest line.
    return p.string();
  }

  std::string path_;
  std::ifstream file_;
  LineReader lines_;
  fs::path base_;
  std::size_t columns_ = 0;
  int subject_ = -1, emotion_ = -1, intensity_ = -1, gender_ = -1, neutral_ = -1, expressive_ = -1, id_ = -1;
  std::unordered_map<std::size_t, std::size_t> ids_;  // hash of each id -> its line * 2 (+ 1: made from the file name)
};

class PairReader : public DatasetReader {
 public:
  explicit PairReader(SampleRef ref) : ref_(std::move(ref)) {}
  bool Next(SampleRef& out) override {
    if (done_) return false;
    done_ = true;
    out = ref_;
    return true;
  }

 private:
  SampleRef ref_;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<DatasetReader> DatasetReader::FromPair(SampleRef ref) { return std::make_unique<PairReader>(std::move(ref)); }


namespace {
// Loads a sample; a file that cannot be read is named with the place that
// listed it ("... (sample S1, listed at m.csv:3)").
Sample LoadListedSample(const SampleRef& ref, const ImageLandmarker& images = {}) {
  try {
    return LoadSample(ref, images);
  } catch (const InputError& e) {
    if (ref.origin.empty()) throw;
    throw InputError(e.where(), e.line(), e.message() + " (sample " + ref.id + ", listed at " + ref.origin + ")");
  }
}

// One entry of the dataset on its way to fn: a sample, or what went wrong
// (a bad entry of the reader, a file that did not load).
struct Slot {
  SampleRef ref;
  std::optional<Sample> sample;
  std::exception_ptr error;
  bool deferred = false;  // photographs: loaded when delivered
};
}  // namespace

BatchSummary ForEachSample(DatasetReader& reader, const BatchOptions& options, const std::function<void(const Sample&)>& fn) {
  // Two buffers of up to kLoadAhead entries: with more than one thread, the
  // files of the next buffer load in the background while the samples of
  // the current one go to fn.
  std::vector<Slot> current, ahead;
  std::future<void> loading;
  std::size_t next = 0;
  bool end = false;
  const bool parallel = ThreadCount(options.threads) > 1;
  const auto load = [threads = options.threads](std::vector<Slot>& slots) {
    ParallelFor(slots.size(), threads, [&slots](std::size_t k) {
      Slot& slot = slots[k];
      if (slot.error || slot.deferred) return;
      try {
        slot.sample = LoadListedSample(slot.ref);
      } catch (...) {
        slot.error = std::current_exception();
      }
    });
  };
  // Reads the next entries of the reader (on this thread) and starts loading their files.
  const auto read_ahead = [&] {
    ahead.clear();
    while (!end && ahead.size() < kLoadAhead) {
      Slot slot;
      try {
        if (!reader.Next(slot.ref)) {
          end = true;
          break;
        }
      } catch (const InputError&) {
        slot.error = std::current_exception();
      }
      slot.deferred = !slot.error && (IsImagePath(slot.ref.neutral) || IsImagePath(slot.ref.expressive));
      ahead.push_back(std::move(slot));
    }
    if (parallel) {
      loading = std::async(std::launch::async, load, std::ref(ahead));
    } else {
      load(ahead);
    }
  };
  read_ahead();
  // Waits for the loads still running (also when fn or a strict batch throws).
  struct Join {
    std::future<void>& f;
    ~Join() {
      if (f.valid()) f.wait();
    }
  } join{loading};
  BatchSummary summary = RunBatch(options, [&] {
    if (next == current.size()) {
      if (loading.valid()) loading.get();
      if (ahead.empty()) return false;
      std::swap(current, ahead);
      next = 0;
      read_ahead();
    }
    Slot& slot = current[next++];
    if (slot.error) std::rethrow_exception(slot.error);
    if (slot.deferred) slot.sample = LoadListedSample(slot.ref, reader.image_landmarker());
    fn(*slot.sample);
    slot.sample.reset();
    return true;
  });
  summary.skipped = static_cast<std::size_t>(reader.skipped());
  summary.skip_reasons = reader.skip_reasons();
  return summary;
}

namespace {
class DatasetSampleSource : public SampleSource {
 public:
  explicit DatasetSampleSource(std::unique_ptr<DatasetReader> reader) : reader_(std::move(reader)) {}
  BatchSummary ForEach(const BatchOptions& options, const std::function<void(const Sample&)>& fn) override {
    return ForEachSample(*reader_, options, fn);
  }

 private:
  std::unique_ptr<DatasetReader> reader_;
};
}  // namespace

std::unique_ptr<SampleSource> DatasetSamples(std::unique_ptr<DatasetReader> reader) {
  return std::make_unique<DatasetSampleSource>(std::move(reader));
}

std::unique_ptr<DatasetReader> DatasetReader::Open(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file or directory: expected a CK+ root or a manifest CSV");
  if (fs::is_directory(path, ec)) return std::make_unique<CkplusReader>(path);
  return std::make_unique<ManifestReader>(path);
}

}  // namespace fapbayes
