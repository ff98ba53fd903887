#include "measure/fap_source.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {

class TableSource : public FapSource {
 public:
  explicit TableSource(const std::string& path) : reader_(path) {}
  const std::vector<int>& faps() const override { return reader_.faps(); }
  std::string measurement() const override { return ""; }
  BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) override {
    FapRow row;
    return RunBatch(options, [&] {
      if (!reader_.Next(row)) return false;
      fn(row);
      return true;
    });
  }

 private:
  FapTableReader reader_;
};

class DatasetSource : public FapSource {
 public:
  DatasetSource(std::unique_ptr<DatasetReader> dataset, MeasureOptions measurement)
      : dataset_(std::move(dataset)), measurement_(std::move(measurement)) {}
  const std::vector<int>& faps() const override { return measurement_.faps; }
  std::string measurement() const override { return measurement_.name; }
  BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) override {
    FapRow row;
    return ForEachSample(*dataset_, options, [&](const Sample& s) {
      row.id = s.ref.id;
      row.subject = s.ref.subject;
      row.emotion = s.ref.emotion;
      row.intensity = s.ref.intensity;
      row.gender = s.ref.gender;
      row.values = MeasureFaps(s.neutral, s.expressive, measurement_, s.ref.id).values;
      fn(row);
    });
  }

 private:
  std::unique_ptr<DatasetReader> dataset_;
  MeasureOptions measurement_;
};

}  // namespace

BatchSummary FapSource::ForEach(const BatchOptions& options, const std::function<void(const FapRow&)>& fn) {
  return ForEachRow(options, [&](FapRow& row) {
    if (gender_) row.gender = *gender_;
    if (intensity_) row.intensity = *intensity_;
    fn(row);
  });
}

std::unique_ptr<FapSource> FapSource::Open(const std::string& path, const MeasureOptions& measurement) {
  if (!IsDirectory(path) && LooksLikeFapTable(path)) return std::make_unique<TableSource>(path);
  return FromDataset(DatasetReader::Open(path), measurement);
}

std::unique_ptr<FapSource> FapSource::FromDataset(std::unique_ptr<DatasetReader> dataset, const MeasureOptions& measurement) {
  return std::make_unique<DatasetSource>(std::move(dataset), measurement);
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
