#include "model/model.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "core/error.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

std::string ToString(const CellKey& key) {
  return std::string(Name(key.emotion)) + "/" + std::string(Name(key.gender)) + "/" + std::string(Name(key.intensity));
}

int Model::Column(int fap) const {
  const auto it = std::find(faps_.begin(), faps_.end(), fap);
  return it == faps_.end() ? -1 : static_cast<int>(it - faps_.begin());
}

const Model::Cell* Model::FindCell(const CellKey& key) const {
  const auto it = cells_.find(key);
  return it == cells_.end() ? nullptr : &it->second;
}

Model::Cell& Model::MutableCell(const CellKey& key) {
  auto it = cells_.find(key);
  if (it == cells_.end()) it = cells_.emplace(key, Cell(faps_.size())).first;
  return it->second;
}

void Model::SetStats(const CellKey& key, int column, const FapStats& stats) {
  MutableCell(key)[static_cast<std::size_t>(column)] = stats;
}

const Eigen::MatrixXd* Model::FindScatter(const CellKey& key) const {
  const auto it = scatters_.find(key);
  return it == scatters_.end() ? nullptr : &it->second;
}

void Model::SetScatter(const CellKey& key, Eigen::MatrixXd scatter) {
  if (scatter.rows() != num_faps() || scatter.cols() != num_faps()) {
    throw std::invalid_argument("Model::SetScatter: expected a " + std::to_string(num_faps()) + " x " + std::to_string(num_faps()) + " matrix");
  }
  scatters_[key] = std::move(scatter);
}

double Model::CellCount(const CellKey& key) const {
  const Cell* cell = FindCell(key);
  double n = 0;
  if (cell) {
    for (const auto& s : *cell) {
      if (s) n = std::max(n, s->n);
    }
  }
  return n;
}

std::vector<Emotion> Model::Emotions() const {
  std::vector<Emotion> out;
  for (const auto& [key, cell] : cells_) {
    if (std::find(out.begin(), out.end(), key.emotion) == out.end()) out.push_back(key.emotion);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool Model::HasGender(CellGender g) const {
  return std::any_of(cells_.begin(), cells_.end(), [g](const auto& c) { return c.first.gender == g; });
}

bool Model::HasIntensity(Intensity i) const {
  return std::any_of(cells_.begin(), cells_.end(), [i](const auto& c) { return c.first.intensity == i; });
}

Model MergeModels(const Model& a, const Model& b, const std::string& where_a, const std::string& where_b) {
  if (a.faps() != b.faps()) throw InputError(where_b, "cannot merge: its FAP columns differ from those of " + where_a);
  try {
    CheckSameMeasurement(a.provenance.measurement, a.provenance.reference, where_a, b.provenance.measurement, b.provenance.reference, where_b);
  } catch (const InputError& e) {
    throw InputError(e.where(), "cannot merge: " + e.message());
  }
  Model out = a;
  // Scatter first, from the statistics before they are merged.
  for (const auto& [key, cell] : b.cells()) {
    const Eigen::MatrixXd* sb = b.FindScatter(key);
    if (!a.FindCell(key)) {
      if (sb) out.scatters_[key] = *sb;
      continue;
    }
    const Eigen::MatrixXd* sa = a.FindScatter(key);
    if (!sa || !sb) {
      out.scatters_.erase(key);
      continue;
    }
    const Model::Cell& ca = *a.FindCell(key);
    const double na = a.CellCount(key), nb = b.CellCount(key), n = na + nb;
    Eigen::VectorXd d(a.num_faps());
    for (std::size_t c = 0; c < cell.size(); ++c) d[static_cast<Eigen::Index>(c)] = ca[c]->mean - cell[c]->mean;
    out.scatters_[key] = *sa + *sb + (na * nb / n) * d * d.transpose();
  }
  for (const auto& [key, cell] : b.cells()) {
    for (std::size_t c = 0; c < cell.size(); ++c) {
      if (!cell[c]) continue;
      auto& mine = out.MutableCell(key)[c];
      if (!mine) {
        mine = cell[c];
        continue;
      }
      if (!mine->has_counts() || !cell[c]->has_counts()) {
        throw InputError(mine->has_counts() ? where_b : where_a,
                         "cannot merge cell " + ToString(key) + " " + FapColumnName(a.faps()[c]) + ": its statistics have no sample counts");
      }
      mine = Merge(*mine, *cell[c]);
    }
  }
  for (const auto& [key, n] : b.counts()) out.SetCount(key.first, key.second, (a.counts().count(key) ? a.counts().at(key) : 0.0) + n);
  out.provenance.source = a.provenance.source + " + " + b.provenance.source;
  out.provenance.notes = "merged from " + where_a + " and " + where_b;
  out.provenance.software.clear();  // written by the fapbayes that merges
  return out;
}

Model WithoutEmotion(const Model& model, Emotion e) {
  Model out = model;
  for (auto it = out.cells_.begin(); it != out.cells_.end();) it = it->first.emotion == e ? out.cells_.erase(it) : std::next(it);
  for (auto it = out.scatters_.begin(); it != out.scatters_.end();) it = it->first.emotion == e ? out.scatters_.erase(it) : std::next(it);
  for (auto it = out.counts_.begin(); it != out.counts_.end();) it = it->first.first == e ? out.counts_.erase(it) : std::next(it);
  return out;
}

void CheckSameMeasurement(const std::string& measurement_a, Reference reference_a, const std::string& where_a,
                          const std::string& measurement_b, Reference reference_b, const std::string& where_b) {
  if (!measurement_a.empty() && !measurement_b.empty() && measurement_a != measurement_b) {
    throw InputError(where_b, "measured with \"" + measurement_b + "\", " + where_a + " with \"" + measurement_a + "\"");
  }
  if (reference_a != reference_b) {
    throw InputError(where_b, "measured against the " + std::string(Name(reference_b)) + " reference, " + where_a + " against the " +
                                  std::string(Name(reference_a)) + " one");
  }
}

}  // namespace fapbayes
