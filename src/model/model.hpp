// The statistical observation model of the paper (section 4.2): for each
// emotion e, FAP f, gender g (female, male, mixt) and intensity i (mild,
// strong), a mean m and a standard deviation sd, in FAPU.
//
// A cell is one (emotion, gender, intensity); the neutral class's cells have
// intensity none and serve every intensity. It holds FapStats for the FAPs
// it has (a missing FAP is an absent cell of the paper's Table 2, "*").
// Cells trained from data keep counts, so models trained on disjoint data
// merge exactly. A model also records its FAP list (column order), the
// number of training samples per emotion and intensity (for trained priors),
// and its provenance (source, date, counts, measurement, and the reference
// its FAPs were measured against: own-neutral or mean-neutral).
//
// A cell may also hold its scatter matrix (FAPU^2): the sum over its samples
// of (x - mean)(x - mean)^T, F x F in the model's FAP order, for the
// shared-covariance classifier. A cell with a scatter matrix has statistics
// with counts for every FAP, all from the same n samples, and its diagonal
// is each FAP's m2. Scatter matrices merge exactly, as the per-FAP
// statistics do: S = S_a + S_b + (n_a n_b / n) d d^T, d = mean_a - mean_b.
//
// Thread safety: a const Model may be read from several threads at once.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/labels.hpp"
#include "model/stats.hpp"

namespace fapbayes {

struct CellKey {
  Emotion emotion;
  CellGender gender;
  Intensity intensity;  // mild or strong; none for the neutral class (and only for it)
  friend bool operator<(const CellKey& a, const CellKey& b) {
    if (a.emotion != b.emotion) return a.emotion < b.emotion;
    if (a.gender != b.gender) return a.gender < b.gender;
    return a.intensity < b.intensity;
  }
  friend bool operator==(const CellKey& a, const CellKey& b) {
    return a.emotion == b.emotion && a.gender == b.gender && a.intensity == b.intensity;
  }
};
std::string ToString(const CellKey& key);  // "joy/mixt/strong"
// True when a cell of intensity `cell` serves intensity i: the same, or none (the neutral class).
inline bool ServesIntensity(Intensity cell, Intensity i) { return cell == i || cell == Intensity::kNone; }
// The cells whose scatter matrices pool into the covariance of intensity i:
// the mixt cells of that intensity and of intensity none.
inline bool PooledAt(const CellKey& key, Intensity i) { return key.gender == CellGender::kMixt && ServesIntensity(key.intensity, i); }

struct Provenance {
  // The four texts; reference and software are set apart (own-neutral and "" by default).
  Provenance(std::string source_ = "", std::string created_ = "", std::string measurement_ = "", std::string notes_ = "")
      : source(std::move(source_)), created(std::move(created_)), measurement(std::move(measurement_)), notes(std::move(notes_)) {}
  std::string source;       // what the statistics were made from
  std::string created;      // ISO date
  std::string measurement;  // name of the FAP measurement (MeasureOptions::name)
  std::string notes;
  Reference reference = Reference::kOwnNeutral;  // what the FAPs were measured against
  std::string software;  // the fapbayes that wrote the model ("fapbayes 0.1.0 (git ...)"); empty when unknown
};

class Model {
 public:
  // Per FAP column, the statistics of a cell (nullopt = absent).
  using Cell = std::vector<std::optional<FapStats>>;

  Model() = default;
  explicit Model(std::vector<int> faps) : faps_(std::move(faps)) {}

  const std::vector<int>& faps() const { return faps_; }
  int num_faps() const { return static_cast<int>(faps_.size()); }
  // Column of a FAP number, or -1.
  int Column(int fap) const;

  const std::map<CellKey, Cell>& cells() const { return cells_; }
  const Cell* FindCell(const CellKey& key) const;
  // Creates the cell (all FAPs absent) when needed.
  Cell& MutableCell(const CellKey& key);
  void SetStats(const CellKey& key, int column, const FapStats& stats);

  // The cell's scatter matrix (F x F, FAPU^2), or nullptr.
  const Eigen::MatrixXd* FindScatter(const CellKey& key) const;
  // Requires: the cell exists with counted statistics for every FAP.
  void SetScatter(const CellKey& key, Eigen::MatrixXd scatter);
  void ClearScatters() { scatters_.clear(); }
  // True when the model has cells and every one of them has a scatter matrix.
  bool has_scatter() const { return !cells_.empty() && scatters_.size() == cells_.size(); }
  // Samples behind a cell: the largest n of its FAP statistics (0 without counts).
  double CellCount(const CellKey& key) const;

  // Training samples per emotion and intensity (empty when unknown).
  const std::map<std::pair<Emotion, Intensity>, double>& counts() const { return counts_; }
  void SetCount(Emotion e, Intensity i, double n) { counts_[{e, i}] = n; }
  bool has_counts() const { return !counts_.empty(); }

  // The emotions, genders and intensities that have at least one cell
  // (HasIntensity(kMild) is false for a model of neutral cells only).
  std::vector<Emotion> Emotions() const;
  bool HasGender(CellGender g) const;
  bool HasIntensity(Intensity i) const;

  Provenance provenance;

 private:
  friend Model WithoutEmotion(const Model& model, Emotion e);
  friend Model MergeModels(const Model& a, const Model& b, const std::string& where_a, const std::string& where_b);
  std::vector<int> faps_;
  std::map<CellKey, Cell> cells_;
  std::map<CellKey, Eigen::MatrixXd> scatters_;
  std::map<std::pair<Emotion, Intensity>, double> counts_;
};

// Merges two models trained on disjoint data: statistics and scatter
// matrices cell by cell (exactly), counts added. A cell present in both
// keeps a scatter matrix only when both have one. Throws InputError (naming `where_a`/`where_b`)
// when their FAP lists, measurements or references differ (CheckSameMeasurement), or when a cell to merge has
// no counts (imported statistics).
Model MergeModels(const Model& a, const Model& b, const std::string& where_a, const std::string& where_b);

// The model without the cells and counts of one emotion (e.g. neutral, to
// compare with six-class results).
Model WithoutEmotion(const Model& model, Emotion e);

// The one check that statistics and samples agree on how FAPs were
// measured: InputError naming `where_b` and both sides when the measurement
// names (an empty name is unknown and agrees with any) or the references differ.
void CheckSameMeasurement(const std::string& measurement_a, Reference reference_a, const std::string& where_a,
                          const std::string& measurement_b, Reference reference_b, const std::string& where_b);

}  // namespace fapbayes
