// Where FAP rows come from: a FAP table written by `extract` (read as is),
// or samples measured on the fly: a dataset of landmark pairs (CK+ root,
// manifest, one pair), or any SampleSource (the frames of a sequence).
// Either way rows stream one at a time.
//
// A sample with a neutral frame is measured against it (reference
// own-neutral); a sample without one against the mean neutral face
// (mean-neutral; measure/neutral_face.hpp), with the same measurement
// otherwise. Each row says which (FapRow::reference).
//
// Thread safety: a FapSource is used by one thread at a time. ForEach calls
// fn on the calling thread, row by row in the source's order; meanwhile a
// FAP table's next lines are parsed, and a dataset's next files are read,
// on background threads (BatchOptions::threads).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "landmarks/dataset.hpp"
#include "measure/fap_table.hpp"
#include "measure/measure.hpp"
#include "measure/neutral_face.hpp"

namespace fapbayes {

// Why `path` cannot be read as a dataset or FAP table before anything is
// read: InputError for standard input ("-"), a pipe or device (their start
// would be consumed telling their kind), and JSON lines. FapSource::Open
// calls it.
void CheckReadableInput(const std::string& path);

class FapSource {
 public:
  // A FAP table when the file starts like one, else a dataset.
  // `images` gives the landmarks of samples that name photographs.
  // `mean_face`: what samples without a neutral frame are measured against.
  // `keep_unlabelled`: DatasetReader::KeepUnlabelled.
  static std::unique_ptr<FapSource> Open(const std::string& path, const MeasureOptions& measurement, ImageLandmarker images = {},
                                         MeanFaceReference mean_face = MeanFaceReference(), bool keep_unlabelled = false);
  static std::unique_ptr<FapSource> FromDataset(std::unique_ptr<DatasetReader> dataset, const MeasureOptions& measurement,
                                                MeanFaceReference mean_face = MeanFaceReference());
  // Any source of loaded samples (a dataset's pairs, a sequence's frames),
  // each measured as it arrives. The neutral's half of the measurement is
  // kept from one sample to the next while the neutral is the same (the
  // frames of a sequence; the samples of a subject with one neutral frame).
  static std::unique_ptr<FapSource> FromSamples(std::unique_ptr<SampleSource> samples, const MeasureOptions& measurement,
                                                MeanFaceReference mean_face = MeanFaceReference());

  virtual ~FapSource() = default;
  virtual const std::vector<int>& faps() const = 0;
  // The measurement the rows were made with, when known ("" for a FAP table that does not say: FapTableReader::measurement).
  virtual std::string measurement() const = 0;
  // Calls fn for every row; bad rows or samples count as failed (see ForEachSample).
  BatchSummary ForEach(const BatchOptions& options, const std::function<void(const FapRow&)>& fn);

  // Labels that replace those of every row (a user's --gender, --intensity).
  void OverrideLabels(std::optional<Gender> gender, std::optional<Intensity> intensity) {
    gender_ = gender;
    intensity_ = intensity;
  }

 protected:
  virtual BatchSummary ForEachRow(const BatchOptions& options, const std::function<void(FapRow&)>& fn) = 0;

 private:
  std::optional<Gender> gender_;
  std::optional<Intensity> intensity_;
};

// Picks `wanted` FAP columns out of rows with columns `have`.
class ColumnSelection {
 public:
  // Throws InputError naming `where` and every wanted column that is missing.
  ColumnSelection(const std::vector<int>& have, const std::vector<int>& wanted, const std::string& where);
  Eigen::VectorXd Select(const Eigen::VectorXd& row) const;
  bool identity() const { return identity_; }

 private:
  std::vector<int> index_;
  bool identity_ = true;
};

}  // namespace fapbayes
