#include "model/train.hpp"

#include <cmath>
#include <stdexcept>

namespace fapbayes {

bool Trainer::Add(std::optional<Emotion> emotion, Gender gender, Intensity intensity, const Eigen::VectorXd& values) {
  if (!emotion || intensity == Intensity::kUnknown) return false;
  if (values.size() != model_.num_faps()) {
    throw std::invalid_argument("Trainer::Add: expected " + std::to_string(model_.num_faps()) + " FAP values, got " +
                                std::to_string(values.size()));
  }
  std::vector<CellKey> keys = {{*emotion, CellGender::kMixt, intensity}};
  if (gender != Gender::kUnknown) keys.push_back({*emotion, ToCellGender(gender), intensity});
  for (const CellKey& key : keys) {
    Model::Cell& cell = model_.MutableCell(key);
    for (Eigen::Index c = 0; c < values.size(); ++c) {
      if (std::isnan(values[c])) continue;
      auto& stats = cell[static_cast<std::size_t>(c)];
      if (!stats) stats = FapStats{};
      stats->Add(values[c]);
    }
  }
  const auto key = std::make_pair(*emotion, intensity);
  model_.SetCount(*emotion, intensity, (model_.counts().count(key) ? model_.counts().at(key) : 0.0) + 1.0);
  ++added_;
  return true;
}

Model Trainer::Finish(Provenance provenance) const {
  Model model = model_;
  model.provenance = std::move(provenance);
  return model;
}

}  // namespace fapbayes
