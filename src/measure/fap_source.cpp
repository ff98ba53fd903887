#include "measure/fap_source.hpp"

#include <algorithm>
#include <exception>
#include <future>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {

// Rows of a FAP table, parsed in blocks on every core: while fn sees the
// rows of one block, the next block is read and parsed in the background.
// Rows and errors keep the table's order.
class TableSource : public FapSource {
 public:
  explicit TableSource(const std::string& path) : reader_(path) {}
  const std::vector<int>& faps() const override { return reader_.faps(); }
  std::string measurement() const override { return ""; }
  BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) override {
    Block current, next;
    bool more = Fill(current, options.threads);
    std::future<bool> pending;
    if (more) pending = std::async(std::launch::async, [&] { return Fill(next, options.threads); });
    std::size_t k = 0;
    BatchSummary summary = RunBatch(options, [&] {
      while (k == current.size()) {
        if (!more) return false;
        more = pending.get();
        std::swap(current, next);
        k = 0;
        if (more) pending = std::async(std::launch::async, [&] { return Fill(next, options.threads); });
      }
      const std::size_t i = k++;
      if (current.errors[i]) std::rethrow_exception(current.errors[i]);
      fn(current.rows[i]);
      return true;
    });
    if (pending.valid()) pending.wait();
    return summary;
  }

 private:
  static constexpr std::size_t kBlockLines = 8192;
  struct Block {
    std::string text;                                    // the lines, one after the other
    std::vector<std::pair<std::size_t, std::size_t>> spans;  // offset and length in text
    std::vector<std::size_t> numbers;                    // line numbers
    std::vector<FapRow> rows;
    std::vector<std::exception_ptr> errors;              // per line, or null
    std::size_t size() const { return numbers.size(); }
  };
  // Reads and parses up to kBlockLines lines; false when the table had no more.
  bool Fill(Block& b, int threads) {
    b.text.clear();
    b.spans.clear();
    b.numbers.clear();
    std::vector<std::exception_ptr> read_errors;
    while (b.numbers.size() < kBlockLines) {
      std::string_view line;
      std::size_t number = 0;
      try {
        if (!reader_.NextLine(line, number)) break;
        b.spans.emplace_back(b.text.size(), line.size());
        b.text.append(line);
        read_errors.emplace_back();
      } catch (const InputError&) {  // a line too long, or with a NUL byte: reading goes on after it
        b.spans.emplace_back(b.text.size(), 0);
        read_errors.push_back(std::current_exception());
      }
      b.numbers.push_back(number);
    }
    const std::size_t n = b.size();
    b.rows.resize(n);
    b.errors = std::move(read_errors);
    const std::size_t parts = n < 1024 ? 1 : ThreadCount(threads);
    ParallelFor(parts, threads, [&](std::size_t part) {
      for (std::size_t i = part * n / parts; i < (part + 1) * n / parts; ++i) {
        if (b.errors[i]) continue;
        try {
          reader_.ParseLine(std::string_view(b.text).substr(b.spans[i].first, b.spans[i].second), b.numbers[i], b.rows[i]);
        } catch (const InputError&) {
          b.errors[i] = std::current_exception();
        }
      }
    });
    return n == kBlockLines;
  }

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

BatchSummary FapSource::ForEach(const BatchOptions& options, const std::function<void(const FapRow&)>& fn) {
  return ForEachRow(options, [&](FapRow& row) {
    if (gender_) row.gender = *gender_;
    if (intensity_) row.intensity = *intensity_;
    fn(row);
  });
}

std::unique_ptr<FapSource> FapSource::Open(const std::string& path, const MeasureOptions& measurement, ImageLandmarker images,
                                           MeanFaceReference mean_face, bool keep_unlabelled) {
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
