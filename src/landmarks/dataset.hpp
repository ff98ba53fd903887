// Labelled datasets of neutral/expressive pairs.
//
// A dataset is either
//  - a CK+ root directory (Landmarks/ and Emotion/ as CK+ ships them): one
//    sample per sequence Landmarks/<subject>/<seq>/, neutral = first frame,
//    expressive = last (peak) frame, intensity strong, gender unknown,
//    emotion from Emotion/<subject>/<seq>/*_emotion.txt (CK+ codes 1 anger,
//    3 disgust, 4 fear, 5 happy = joy, 6 sadness, 7 surprise). Sequences
//    labelled contempt (2) are skipped and counted, and so are sequences
//    without an emotion file unless KeepUnlabelled (then: no emotion);
//  - a manifest CSV whose header names subject, emotion, intensity, gender,
//    neutral, expressive (any order; an `id` column is optional; other
//    columns are ignored; ids are unique: one made from the expressive file's
//    name that another row has gets "_row<line>", one given twice is an error).
//    Paths are relative to the manifest. An empty
//    intensity or gender is unknown; an empty emotion is an unlabelled sample;
//    an empty neutral is a face without a neutral frame (the measurement then
//    uses the mean neutral face: measure/fap_source.hpp). Rows with and
//    without a neutral frame may be mixed.
// Datasets are read as a stream, one sample at a time, so memory does not
// grow with their size.
//
// Thread safety: a DatasetReader is used by one thread at a time (Next
// moves its position). ForEachSample loads the files of the samples ahead
// on worker threads (ReadLandmarkFile is safe on any thread; photographs go
// through the registered image landmarker on the calling thread) and calls
// fn on the calling thread, in the dataset's order.
#pragma once

#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/batch.hpp"
#include "core/error.hpp"
#include "core/labels.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "landmarks/landmark_set.hpp"

namespace fapbayes {

// A labelled pair whose landmark files have not been read yet.
struct SampleRef {
  std::string id;
  std::string subject;
  std::optional<Emotion> emotion;  // nullopt: unlabelled
  Intensity intensity = Intensity::kUnknown;
  Gender gender = Gender::kUnknown;
  std::string neutral;     // landmark file (see ReadOneLandmarkSet for "#k"); empty: no neutral frame
  std::string expressive;
  std::string origin;      // where the sample was listed: "manifest.csv:12", "ckplus/Landmarks/S005/001"
};

struct Sample {
  SampleRef ref;
  LandmarkSet neutral;     // no points when the sample has no neutral frame
  LandmarkSet expressive;
  bool has_neutral() const { return !ref.neutral.empty(); }
};

// Reads the landmark files of a sample (the neutral one when it has one).
Sample LoadSample(const SampleRef& ref, const ImageLandmarker& images = {});

class DatasetReader {
 public:
  virtual ~DatasetReader() = default;
  // Opens a CK+ root (a directory) or a manifest (a file). InputError when
  // it is neither.
  static std::unique_ptr<DatasetReader> Open(const std::string& path);
  // A dataset of one given pair.
  static std::unique_ptr<DatasetReader> FromPair(SampleRef ref);

  // Next sample; false at the end. A bad entry throws InputError naming the
  // place; the reader then stays usable and the next call goes on after it.
  virtual bool Next(SampleRef& out) = 0;
  // Entries left out on purpose (contempt, no emotion label), with why.
  int skipped() const { return skipped_; }
  const std::vector<std::string>& skip_reasons() const { return skip_reasons_; }
  // Keep samples without an emotion label instead of skipping them (a CK+
  // sequence without an emotion file: classifying needs no label).
  void KeepUnlabelled(bool keep) { keep_unlabelled_ = keep; }
  // How samples that name photographs get their landmarks (none: such samples fail, saying so).
  void SetImageLandmarker(ImageLandmarker images) { images_ = std::move(images); }
  const ImageLandmarker& image_landmarker() const { return images_; }

 protected:
  void Skip(std::string reason);
  bool keep_unlabelled_ = false;

 private:
  int skipped_ = 0;
  std::vector<std::string> skip_reasons_;  // the first few, for messages
  ImageLandmarker images_;
};

// Calls fn for every sample that loads; an InputError thrown by the reader,
// by loading or by fn counts as a failed sample. A file that cannot be read
// is named with the place that listed it ("... (sample S1, listed at m.csv:3)").
// Samples whose files are photographs are read on the calling thread (the
// detector is loaded on first use).
BatchSummary ForEachSample(DatasetReader& reader, const BatchOptions& options, const std::function<void(const Sample&)>& fn);
inline constexpr std::size_t kLoadAhead = 256;

// Where samples come from, already loaded, in order: the pairs of a dataset
// (DatasetSamples), or the frames of a landmark sequence (the timeline
// stage's SequenceSamples: each frame a sample against its neutral). One
// interface, so that extract, classify, evaluate, train and the timeline
// measure samples through one path (measure/fap_source.hpp: FapSource::FromSamples).
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Calls fn for every sample, in order, on the calling thread; a sample
  // that cannot be loaded, or an InputError thrown by fn, counts as failed
  // (options.on_error is told) and the batch goes on, as ForEachSample.
  virtual BatchSummary ForEach(const BatchOptions& options, const std::function<void(const Sample&)>& fn) = 0;
};
// A dataset's pairs (ForEachSample: the files of the samples ahead loaded on worker threads).
std::unique_ptr<SampleSource> DatasetSamples(std::unique_ptr<DatasetReader> reader);

// True when `path` names a directory (a CK+ root) rather than a file (a manifest).
bool IsDirectory(const std::string& path);

}  // namespace fapbayes
