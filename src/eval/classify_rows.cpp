#include "eval/classify_rows.hpp"

#include "core/error.hpp"

namespace fapbayes {

namespace {
std::string WrongReference(Reference row, Reference model, const std::string& model_name);
}

RowPredictions ClassifyFaces(const Classifier& classifier, const std::vector<LandmarkSet>& faces, const LandmarkSet& mean_face,
                             const MeasureOptions& measurement, const ColumnSelection& columns, const std::string& where) {
  RowPredictions out;
  out.Reset(faces.size());
  std::vector<Eigen::VectorXd> values(faces.size());
  std::vector<ClassifierInput> inputs;
  std::vector<std::size_t> measured;
  const PreparedNeutral mean(mean_face, measurement);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    try {
      values[k] = columns.Select(mean.Measure(faces[k], where + " face " + std::to_string(k + 1)).values);
      measured.push_back(k);
    } catch (const InputError& e) {
      out.SetError(k, e.what());
    }
  }
  for (std::size_t k : measured) inputs.push_back({&values[k], Gender::kUnknown, Intensity::kUnknown});
  const RowPredictions p = ClassifyMany(classifier, inputs);
  for (std::size_t j = 0; j < measured.size(); ++j) {
    if (p.ok(j)) {
      out.mutable_predictions()[measured[j]] = p.prediction(j);
    } else {
      out.SetError(measured[j], p.error(j));
    }
  }
  return out;
}

RowPredictions ClassifyFapRows(const Classifier& classifier, const std::vector<FapRow>& rows, const std::vector<std::size_t>* indices,
                               const ColumnSelection* columns) {
  const std::size_t n = indices ? indices->size() : rows.size();
  const auto row_of = [&](std::size_t k) -> const FapRow& { return rows[indices ? (*indices)[k] : k]; };
  std::vector<Eigen::VectorXd> selected;
  if (columns && !columns->identity()) {
    selected.reserve(n);
    for (std::size_t k = 0; k < n; ++k) selected.push_back(columns->Select(row_of(k).values));
  }
  std::vector<ClassifierInput> samples;
  std::vector<std::size_t> at;  // the results' row of each sample classified
  samples.reserve(n);
  const Reference mine = classifier.model().provenance.reference;
  for (std::size_t k = 0; k < n; ++k) {
    const FapRow& row = row_of(k);
    if (row.reference != mine) continue;
    samples.push_back({selected.empty() ? &row.values : &selected[k], row.gender, row.intensity});
    at.push_back(k);
  }
  if (at.size() == n) return ClassifyMany(classifier, samples);
  RowPredictions some = ClassifyMany(classifier, samples), out;
  out.Reset(n);
  for (std::size_t k = 0; k < n; ++k) {
    out.SetError(k, WrongReference(row_of(k).reference, mine, "the model"));
  }
  for (std::size_t j = 0; j < at.size(); ++j) {
    out.SetError(at[j], some.ok(j) ? std::string() : some.error(j));
    if (some.ok(j)) out.mutable_predictions()[at[j]] = some.prediction(j);
  }
  return out;
}

namespace {
std::string WrongReference(Reference row, Reference model, const std::string& model_name) {
  return std::string("measured against the ") + (row == Reference::kMeanNeutral ? "mean neutral face (mean-neutral: no neutral frame)" : "person's neutral frame (own-neutral)") +
         ", but " + model_name + " was measured against the " + std::string(Name(model)) + " reference";
}
}  // namespace

RowPredictions ClassifyByReference(const std::map<Reference, std::unique_ptr<Classifier>>& classifiers, const std::map<Reference, std::string>& names,
                                   const std::map<Reference, ColumnSelection>& columns, const std::vector<FapRow>& rows) {
  if (classifiers.size() == 1) {
    const auto& [r, c] = *classifiers.begin();
    RowPredictions p = ClassifyFapRows(*c, rows, nullptr, &columns.at(r));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k].reference != r) p.SetError(k, WrongReference(rows[k].reference, r, names.at(r)));
    }
    return p;
  }
  RowPredictions out;
  out.Reset(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!classifiers.count(rows[k].reference)) {
      const auto& [r, name] = *names.begin();
      out.SetError(k, WrongReference(rows[k].reference, r, name));
    }
  }
  for (const auto& [r, c] : classifiers) {
    std::vector<std::size_t> indices;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k].reference == r) indices.push_back(k);
    }
    if (indices.empty()) continue;
    const RowPredictions p = ClassifyFapRows(*c, rows, &indices, &columns.at(r));
    for (std::size_t j = 0; j < indices.size(); ++j) {
      if (p.ok(j)) {
        out.mutable_predictions()[indices[j]] = p.prediction(j);
      } else {
        out.SetError(indices[j], p.error(j));
      }
    }
  }
  return out;
}

}  // namespace fapbayes
