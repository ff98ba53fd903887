#include "measure/neutral_face.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

#ifndef FAPBAYES_SOURCE_TREE
#define FAPBAYES_SOURCE_TREE "."
#endif

namespace fapbayes {

NeutralFace ParseNeutralFace(std::string_view text, const std::string& where) {
  NeutralFace face;
  face.mean.resize(2, kNumIbugPoints);
  face.sd.resize(2, kNumIbugPoints);
  std::vector<bool> seen(kNumIbugPoints, false);
  bool header = false;
  int count = 0;
  std::size_t line_no = 0;
  for (std::string_view line : SplitLines(text)) {
    ++line_no;
    const Location at{where, line_no};
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t.front() == '#') {
      face.provenance += std::string(Trim(t.substr(1))) + "\n";
      continue;
    }
    const auto f = SplitCsvLine(t, at);
    if (!header) {
      if (f != std::vector<std::string>{"point", "x", "y", "sd_x", "sd_y"}) Fail(at, "expected the header point,x,y,sd_x,sd_y, found " + Quote(t));
      header = true;
      continue;
    }
    if (f.size() != 5) Fail(at, "expected 5 fields (point,x,y,sd_x,sd_y), found " + std::to_string(f.size()));
    const long long k = ParseInteger(f[0], at, "a point index 0-67");
    if (k < 0 || k >= kNumIbugPoints) Fail(at, "expected a point index 0-67, found " + Quote(f[0]));
    if (seen[static_cast<std::size_t>(k)]) Fail(at, "point " + std::to_string(k) + " given twice");
    seen[static_cast<std::size_t>(k)] = true;
    face.mean(0, k) = ParseDouble(f[1], at, "x");
    face.mean(1, k) = ParseDouble(f[2], at, "y");
    face.sd(0, k) = ParseDouble(f[3], at, "sd_x");
    face.sd(1, k) = ParseDouble(f[4], at, "sd_y");
    if (face.sd(0, k) < 0 || face.sd(1, k) < 0) Fail(at, "expected standard deviations >= 0, found " + Quote(f[3] + "," + f[4]));
    ++count;
  }
  if (count != kNumIbugPoints) throw InputError(where, line_no, "expected 68 points, found " + std::to_string(count));
  return face;
}

std::string ModesPathFor(const std::string& face_path) {
  const std::filesystem::path p(face_path);
  return (p.parent_path() / (p.stem().string() + "-modes.csv")).string();
}

void ParseNeutralFaceModes(std::string_view text, const std::string& where, NeutralFace& face) {
  const auto lines = SplitLines(text);
  std::vector<std::string> expected{"mode", "variance"};
  for (int k = 0; k < kNumIbugPoints; ++k) {
    expected.push_back("x" + std::to_string(k));
    expected.push_back("y" + std::to_string(k));
  }
  if (lines.empty() || SplitCsvLine(lines.front(), {where, 1}) != expected) {
    Fail({where, 1}, "expected the header mode,variance,x0,y0,...,x67,y67, found " + Quote(lines.empty() ? "" : lines.front(), 60));
  }
  std::vector<double> variances;
  std::vector<Eigen::VectorXd> loadings;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    const Location at{where, r + 1};
    const auto f = SplitCsvLine(lines[r], at);
    if (f.size() != expected.size()) Fail(at, "expected " + std::to_string(expected.size()) + " fields, found " + std::to_string(f.size()));
    if (ParseInteger(f[0], at, "a mode number") != static_cast<long long>(variances.size()) + 1) {
      Fail(at, "expected mode " + std::to_string(variances.size() + 1) + ", found " + Quote(f[0]));
    }
    const double v = ParseDouble(f[1], at, "a variance");
    if (!(v >= 0)) Fail(at, "expected a variance >= 0, found " + Quote(f[1]));
    Eigen::VectorXd m(2 * kNumIbugPoints);
    for (Eigen::Index j = 0; j < m.size(); ++j) m[j] = ParseDouble(f[static_cast<std::size_t>(j) + 2], at, "a loading");
    if (std::abs(m.norm() - 1.0) > 1e-3) Fail(at, "expected a unit-length loading vector, found length " + FormatNumber(m.norm()));
    variances.push_back(v);
    loadings.push_back(m);
  }
  if (variances.empty()) throw InputError(where, "expected at least one mode after the header, found none");
  face.mode_variance = Eigen::Map<const Eigen::VectorXd>(variances.data(), static_cast<Eigen::Index>(variances.size()));
  face.modes.resize(2 * kNumIbugPoints, static_cast<Eigen::Index>(loadings.size()));
  for (std::size_t k = 0; k < loadings.size(); ++k) face.modes.col(static_cast<Eigen::Index>(k)) = loadings[k];
}

std::string FormatNeutralFaceModes(const NeutralFace& face) {
  std::string out = "mode,variance";
  for (int k = 0; k < kNumIbugPoints; ++k) out += ",x" + std::to_string(k) + ",y" + std::to_string(k);
  out += "\n";
  for (Eigen::Index k = 0; k < face.modes.cols(); ++k) {
    out += std::to_string(k + 1) + "," + FormatNumber(face.mode_variance[k]);
    for (Eigen::Index j = 0; j < face.modes.rows(); ++j) out += "," + FormatNumber(face.modes(j, k));
    out += "\n";
  }
  return out;
}

NeutralFace ReadNeutralFace(const std::string& path) {
  NeutralFace face = ParseNeutralFace(ReadTextFile(path), path);
  const std::string modes = ModesPathFor(path);
  if (std::filesystem::exists(modes)) ParseNeutralFaceModes(ReadTextFile(modes), modes, face);
  return face;
}

std::string FormatNeutralFace(const NeutralFace& face) {
  std::string out;
  for (std::string_view line : SplitLines(face.provenance)) out += "# " + std::string(line) + "\n";
  out += "point,x,y,sd_x,sd_y\n";
  for (int k = 0; k < kNumIbugPoints; ++k) {
    out += std::to_string(k) + "," + FormatNumber(face.mean(0, k)) + "," + FormatNumber(face.mean(1, k)) + "," +
           FormatNumber(face.sd(0, k)) + "," + FormatNumber(face.sd(1, k)) + "\n";
  }
  return out;
}

std::string DefaultNeutralFacePath() { return ShippedFile("data/neutral-face.csv", FAPBAYES_SOURCE_TREE); }

LandmarkSet MeanFaceLandmarks(const NeutralFace& face, const std::string& source) {
  LandmarkSet set;
  set.scheme = LandmarkScheme::kIbug68;
  set.points = face.mean;
  set.source = source;
  return set;
}

MeanFaceReference::MeanFaceReference(std::string path) : state_(std::make_shared<State>()) { state_->path = std::move(path); }

const LandmarkSet& MeanFaceReference::landmarks() const {
  std::call_once(state_->once, [s = state_.get()] {
    try {
      s->landmarks = MeanFaceLandmarks(ReadNeutralFace(s->path), s->path);
    } catch (const InputError&) {
      s->error = std::current_exception();
    }
  });
  if (state_->error) std::rethrow_exception(state_->error);
  return state_->landmarks;
}

}  // namespace fapbayes
