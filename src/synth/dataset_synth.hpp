// Synthetic labelled datasets drawn from a model, in the formats `extract`
// reads, so every stage can be tested by round trip.
//
// Layout: `subjects` synthetic people, each with a neutral face of their own
// (identity variation of the neutral face model). For every emotion of the
// model, `per_class` samples, spread over the subjects in turn (so every
// subject shows every emotion when per_class >= subjects). Each sample is a
// neutral frame and an expressive frame of its subject, FAPs drawn from the
// model (SampleFaps), optionally with a random head pose per frame and
// landmark noise. Gender: the given one (drawn from that gender's cells where
// the model has them, else the mixt ones), else subjects alternate female and
// male when the model has gender cells, else unknown. Intensity: the given
// one, else the intensities the model has, in turn from sample to sample and
// shifted by one each round of subjects (so that every subject shows each
// intensity, and a class of as many samples as subjects has both).
//
// Reference mean-neutral (for a mean-neutral model, with its neutral
// class): each sample is a single frame, no neutral frame, made by
// FaceAgainstMeanFace from its subject's face, so that measuring it against
// the mean face gives back the drawn FAPs; the manifest's neutral column is
// empty. The neutral class has intensity none.
//
// Every sample has its own random stream derived from (seed, sample index),
// so the same seed gives the same dataset on any machine.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "landmarks/dataset.hpp"
#include "landmarks/landmark_set.hpp"
#include "model/model.hpp"
#include "measure/neutral_face.hpp"

namespace fapbayes {

enum class SynthFormat { kCkplus, kPts, kFp, kFapCsv };
SynthFormat ParseSynthFormat(const std::string& name);  // ckplus, pts, fp, fapcsv

struct SynthOptions {
  int per_class = 10;
  int subjects = 5;
  std::optional<Gender> gender;
  std::optional<Intensity> intensity;
  double noise = 0.0;  // pixels
  bool pose = false;
  bool within_range = false;
  std::uint64_t seed = 1;
  double face_size = 200.0;  // pixels
  SynthFormat format = SynthFormat::kPts;
  Reference reference = Reference::kOwnNeutral;
};

struct SynthSample {
  std::string id, subject;
  Emotion emotion;
  Intensity intensity;
  Gender gender;
  Eigen::VectorXd faps;  // the drawn values, one per model FAP column
  LandmarkSet neutral, expressive;  // neutral: no points for the mean-neutral reference
  Reference reference = Reference::kOwnNeutral;
};

// Calls fn for every sample, in a fixed order. Throws InputError naming
// `model_name` when the model lacks a requested cell.
void GenerateSamples(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name,
                     const std::function<void(const SynthSample&)>& fn);

// The same samples as a SampleSource (landmarks/dataset.hpp), so that they
// are measured through the one path of samples (FapSource::FromSamples): a
// mean-neutral sample has no neutral frame. The model and face are kept by
// reference; options and name are copied.
std::unique_ptr<SampleSource> SyntheticSamples(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name);

// Writes the dataset into `out_dir`: synthetic-manifest.csv (subject,
// emotion, intensity, gender, neutral, expressive, id) and landmarks/, or
// plus synth-info.txt saying how it was made (the fapcsv format: a FAP
// table file instead, WriteSyntheticFapTable).
// The folder appears whole or not at all (built beside it, then moved into
// place: MoveFolderIntoPlace of core/output.hpp). An existing non-empty
// folder is an error unless `replace`, and even then unless it is a dataset
// that synth made (SyntheticDatasetProblem): synth never deletes anything
// else. A link to a folder is kept (where it leads is replaced). Two runs
// writing the same new folder at once: the second to finish fails.
// Returns the number of samples.
std::size_t WriteSyntheticDataset(const Model& model, const NeutralFace& face, const SynthOptions& options,
                                  const std::string& model_name, const std::string& out_dir, bool replace);

// Why `out_dir` cannot take a new dataset, before any work: "" when it does
// not exist, is an empty folder, or (with `replace`) is a dataset made by
// synth (its synth-info.txt says so); else what is wrong ("is not empty",
// "is not a dataset made by synth", "is a file", "holds the current folder").
std::string SyntheticDatasetProblem(const std::string& out_dir, bool replace);

// The fapcsv format: the drawn FAPs as one FAP table file at `path`
// (written whole or not at all; no landmarks). Returns the number of samples.
std::size_t WriteSyntheticFapTable(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name,
                                   const std::string& path);

// The manifest's file name inside a synthetic dataset.
inline constexpr const char* kSyntheticManifest = "synthetic-manifest.csv";

}  // namespace fapbayes
