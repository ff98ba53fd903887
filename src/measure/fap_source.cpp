#include "measure/fap_source.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <exception>
#include <array>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {

// Rows of a FAP table, read and parsed ahead of the caller: one thread
// reads blocks of lines into a ring of kSlots blocks, `threads` workers
// parse whole blocks (any free worker takes the next block read), and the
// caller takes the parsed blocks in order, so every core has work while
// the caller uses the rows. Rows and errors keep the table's order.
class TableSource : public FapSource {
 public:
  explicit TableSource(const std::string& path) : reader_(path) {}
  const std::vector<int>& faps() const override { return reader_.faps(); }
  std::string measurement() const override { return reader_.measurement(); }
  BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) override {
    Pipeline pipeline(reader_, ThreadCount(options.threads));
    Block* current = nullptr;
    std::size_t k = 0;
    return RunBatch(options, [&] {
      while (!current || k == current->size()) {
        if (current && current->fatal) {  // reading failed after this block's lines: nothing more comes
          const std::exception_ptr fatal = current->fatal;
          current->fatal = nullptr;
          std::rethrow_exception(fatal);
        }
        if (current) pipeline.Release();
        current = pipeline.Next();
        if (!current) return false;
        k = 0;
      }
      const std::size_t i = k++;
      if (current->errors[i]) std::rethrow_exception(current->errors[i]);
      fn(current->rows[i]);
      return true;
    });
  }

 private:
  static constexpr std::size_t kBlockLines = 2048;
  static constexpr std::size_t kSlots = 8;
  struct Block {
    std::string text;                                        // the lines, one after the other
    std::vector<std::pair<std::size_t, std::size_t>> spans;  // offset and length in text
    std::vector<std::size_t> numbers;                        // line numbers
    std::vector<FapRow> rows;
    std::vector<std::exception_ptr> errors;  // per line, or null
    std::exception_ptr fatal;                // reading stopped here (after the lines above)
    std::size_t size() const { return numbers.size(); }
  };

  // Reads up to kBlockLines lines; false when the table had no more.
  static bool Read(FapTableReader& reader, Block& b) {
    b.text.clear();
    b.spans.clear();
    b.numbers.clear();
    b.errors.clear();
    b.fatal = nullptr;
    while (b.numbers.size() < kBlockLines) {
      std::string_view line;
      std::size_t number = 0;
      try {
        if (!reader.NextLine(line, number)) return false;
        b.spans.emplace_back(b.text.size(), line.size());
        b.text.append(line);
        b.errors.emplace_back();
      } catch (const InputError&) {  // a line too long, or with a NUL byte: reading goes on after it
        b.spans.emplace_back(b.text.size(), 0);
        b.errors.push_back(std::current_exception());
      }
      b.numbers.push_back(number);
    }
    return true;
  }
  static void Parse(const FapTableReader& reader, Block& b) {
    b.rows.resize(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (b.errors[i]) continue;
      try {
        reader.ParseLine(std::string_view(b.text).substr(b.spans[i].first, b.spans[i].second), b.numbers[i], b.rows[i]);
      } catch (const InputError&) {
        b.errors[i] = std::current_exception();
      }
    }
  }

  // The threads and the ring. Block n lives in slot n % kSlots; its reading
  // waits until the caller has released block n - kSlots.
  class Pipeline {
   public:
    Pipeline(FapTableReader& reader, std::size_t workers) : reader_(reader) {
      reading_ = std::thread([this] { ReadAll(); });
      for (std::size_t w = 0; w < workers; ++w) parsing_.emplace_back([this] { ParseAll(); });
    }
    ~Pipeline() {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
      }
      changed_.notify_all();
      reading_.join();
      for (auto& t : parsing_) t.join();
    }
    // The next block, parsed; null after the last.
    Block* Next() {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return (consumed_ < read_ && slots_[consumed_ % kSlots].parsed) || (read_all_ && consumed_ >= read_); });
      return consumed_ < read_ ? &slots_[consumed_ % kSlots].block : nullptr;
    }
    // The block Next gave is done with.
    void Release() {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        slots_[consumed_ % kSlots].parsed = false;
        ++consumed_;
      }
      changed_.notify_all();
    }

   private:
    struct Slot {
      Block block;
      bool parsed = false;
    };
    void ReadAll() {
      for (std::size_t n = 0;; ++n) {
        {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait(lock, [&] { return stop_ || n < consumed_ + kSlots; });
          if (stop_) return;
        }
        Block& b = slots_[n % kSlots].block;
        bool more = false;
        try {
          more = Read(reader_, b);
        } catch (...) {
          b.fatal = std::current_exception();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          read_ = n + 1;
          read_all_ = !more;
        }
        changed_.notify_all();
        if (!more) return;
      }
    }
    void ParseAll() {
      while (true) {
        std::size_t n = 0;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait(lock, [&] { return stop_ || to_parse_ < read_ || read_all_; });
          if (stop_ || to_parse_ >= read_) return;  // stopped, or every block read is taken
          n = to_parse_++;
        }
        Slot& s = slots_[n % kSlots];
        try {
          Parse(reader_, s.block);
        } catch (...) {  // not a bad line (those are kept per line): out of memory, say
          if (!s.block.fatal) s.block.fatal = std::current_exception();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          s.parsed = true;
        }
        changed_.notify_all();
      }
    }

    FapTableReader& reader_;
    std::array<Slot, kSlots> slots_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::size_t read_ = 0, to_parse_ = 0, consumed_ = 0;  // blocks read, taken by a parser, released by the caller
    bool read_all_ = false, stop_ = false;
    std::thread reading_;
    std::vector<std::thread> parsing_;
  };

  FapTableReader reader_;
};

bool SameFace(const LandmarkSet& a, const LandmarkSet& b) {
  return a.scheme == b.scheme && a.points.cols() == b.points.cols() && a.points == b.points && a.fps == b.fps && a.source == b.source;
}

class SampleRows : public FapSource {
 public:
  SampleRows(std::unique_ptr<SampleSource> samples, MeasureOptions measurement, MeanFaceReference mean_face)
      : samples_(std::move(samples)), measurement_(std::move(measurement)), mean_face_(std::move(mean_face)) {}
  const std::vector<int>& faps() const override { return measurement_.faps; }
  std::string measurement() const override { return measurement_.name; }
  BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) override {
    FapRow row;
    return samples_->ForEach(options, [&](const Sample& s) {
      row.id = s.ref.id;
      row.subject = s.ref.subject;
      row.emotion = s.ref.emotion;
      row.intensity = s.ref.intensity;
      row.gender = s.ref.gender;
      row.reference = s.has_neutral() ? Reference::kOwnNeutral : Reference::kMeanNeutral;
      const LandmarkSet& neutral = s.has_neutral() ? s.neutral : mean_face_.landmarks();
      if (!prepared_ || !SameFace(neutral, prepared_for_)) {  // the neutral's half once per neutral (see FromSamples)
        prepared_.reset();
        prepared_ = std::make_unique<PreparedNeutral>(neutral, measurement_);
        prepared_for_ = neutral;
      }
      row.values = prepared_->Measure(s.expressive, s.ref.id).values;
      fn(row);
    });
  }

 private:
  std::unique_ptr<SampleSource> samples_;
  MeasureOptions measurement_;
  MeanFaceReference mean_face_;
  std::unique_ptr<PreparedNeutral> prepared_;
  LandmarkSet prepared_for_;
};

}  // namespace

void CheckReadableInput(const std::string& path) {
  if (path == "-") {
    throw InputError("standard input", "datasets and FAP tables are read from files, not from standard input (their kind is told from their start, and a manifest's paths are relative to its folder): save it to a file first");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    throw InputError(path, "is a pipe or a device: datasets and FAP tables are read from files (their kind is told from their start, and a manifest's paths are relative to its folder); save it to a file first");
  }
  if (S_ISREG(st.st_mode)) {
    std::ifstream in(path, std::ios::binary);
    char c = ' ';
    while (in.get(c) && (c == ' ' || c == '\n' || c == '\r' || c == '\t')) {
    }
    if (in && c == '{') throw InputError(path, 1, "expected a FAP table (CSV) or a manifest, found JSON lines: FAP rows written as JSONL are not read back; write them as CSV");
  }
}

BatchSummary FapSource::ForEach(const BatchOptions& options, const std::function<void(const FapRow&)>& fn) {
  return ForEachRow(options, [&](FapRow& row) {
    if (gender_) row.gender = *gender_;
    if (intensity_) row.intensity = *intensity_;
    fn(row);
  });
}

std::unique_ptr<FapSource> FapSource::Open(const std::string& path, const MeasureOptions& measurement, ImageLandmarker images,
                                           MeanFaceReference mean_face, bool keep_unlabelled) {
  CheckReadableInput(path);
  if (!IsDirectory(path) && LooksLikeFapTable(path)) return std::make_unique<TableSource>(path);
  auto dataset = DatasetReader::Open(path);
  dataset->KeepUnlabelled(keep_unlabelled);
  dataset->SetImageLandmarker(std::move(images));
  return FromDataset(std::move(dataset), measurement, std::move(mean_face));
}

std::unique_ptr<FapSource> FapSource::FromDataset(std::unique_ptr<DatasetReader> dataset, const MeasureOptions& measurement,
                                                  MeanFaceReference mean_face) {
  return FromSamples(DatasetSamples(std::move(dataset)), measurement, std::move(mean_face));
}

std::unique_ptr<FapSource> FapSource::FromSamples(std::unique_ptr<SampleSource> samples, const MeasureOptions& measurement, MeanFaceReference mean_face) {
  return std::make_unique<SampleRows>(std::move(samples), measurement, std::move(mean_face));
}

ColumnSelection::ColumnSelection(const std::vector<int>& have, const std::vector<int>& wanted, const std::string& where) {
  std::string missing;
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const auto it = std::find(have.begin(), have.end(), wanted[k]);
    if (it == have.end()) {
      missing += (missing.empty() ? "" : ", ") + FapColumnName(wanted[k]);
      continue;
    }
    index_.push_back(static_cast<int>(it - have.begin()));
    identity_ = identity_ && index_.back() == static_cast<int>(k);
  }
  identity_ = identity_ && have.size() == wanted.size();
  if (!missing.empty()) throw InputError(where, "expected the model's FAP columns, missing: " + missing);
}

Eigen::VectorXd ColumnSelection::Select(const Eigen::VectorXd& row) const {
  if (identity_) return row;
  Eigen::VectorXd out(static_cast<Eigen::Index>(index_.size()));
  for (std::size_t k = 0; k < index_.size(); ++k) out[static_cast<Eigen::Index>(k)] = row[index_[k]];
  return out;
}

}  // namespace fapbayes
