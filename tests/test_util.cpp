#include "test_util.hpp"


#include "measure/neutral_face.hpp"

namespace fapbayes::test {

LandmarkSet MeanNeutralFace(double scale, double dx, double dy) {
  const NeutralFace face = ReadNeutralFace(std::string(FAPBAYES_SOURCE_DIR) + "/data/neutral-face.csv");
  LandmarkSet set;
  set.points = (face.mean * scale).colwise() + Eigen::Vector2d(dx, dy);
  set.source = "mean-face";
  return set;
}

}  // namespace fapbayes::test
