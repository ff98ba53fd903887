#include "timeline/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace fs = std::filesystem;

std::string_view Name(FrameStatus s) {
  switch (s) {
    case FrameStatus::kDetected: return "detected";
    case FrameStatus::kTracked: return "tracked";
    case FrameStatus::kLost: return "lost";
    case FrameStatus::kRead: return "read";
    case FrameStatus::kMissing: return "missing";
  }
  return "?";
}

namespace {

std::vector<Sequence> FromOpenFace(const LandmarkFile& file, const std::string& path, double fps) {
  std::map<int, Sequence> by_face;
  bool times = true;
  for (const OpenFaceRow& r : file.rows) times = times && !std::isnan(r.timestamp);
  // One timestamp throughout (OpenFace writes 0 for a folder of images) says nothing of time: frame / fps instead.
  if (times && file.rows.size() > 1 &&
      std::all_of(file.rows.begin(), file.rows.end(), [&](const OpenFaceRow& r) { return r.timestamp == file.rows.front().timestamp; })) {
    times = false;
  }
  long row_number = 0;
  for (const OpenFaceRow& r : file.rows) {
    ++row_number;
    const int face = std::isnan(r.face_id) ? 0 : static_cast<int>(r.face_id);
    Sequence& s = by_face[face];
    s.source = path;
    s.face_id = face;
    s.timestamps = times;
    SequenceFrame f;
    f.frame = std::isnan(r.frame) ? row_number : static_cast<long>(r.frame);
    f.time = times ? r.timestamp : static_cast<double>(f.frame - 1) / fps;
    f.fit = r.confidence;
    f.status = r.success ? FrameStatus::kRead : FrameStatus::kMissing;
    if (r.set >= 0) f.landmarks = file.sets[static_cast<std::size_t>(r.set)];
    if (!s.frames.empty() && f.time < s.frames.back().time) {
      throw InputError(path, "the frames of face " + std::to_string(face) + " go back in time at frame " + std::to_string(f.frame) +
                                 " (timestamp " + std::to_string(f.time) + " after " + std::to_string(s.frames.back().time) + ")");
    }
    // Frames at one time would freeze the filter (no time passes, no state can change).
    if (!s.frames.empty() && f.time == s.frames.back().time) {
      throw InputError(path, "the timestamps of face " + std::to_string(face) + " stand still at frame " + std::to_string(f.frame) + " (timestamp " +
                                 FormatNumber(f.time) + " again): expected increasing timestamps (or one timestamp throughout, read as frame / fps)");
    }
    s.frames.push_back(std::move(f));
  }
  if (by_face.empty()) throw InputError(path, "the OpenFace CSV has no frames");
  std::vector<Sequence> out;
  for (auto& [face, s] : by_face) out.push_back(std::move(s));
  return out;
}

}  // namespace

std::vector<Sequence> ReadSequences(const std::string& path, double fps) {
  if (!(fps > 0 && fps <= 10000)) throw InputError(path, "the frame rate must be in (0, 10000] frames per second");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> files;
    std::size_t images = 0;
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (!entry.is_regular_file()) continue;
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] == '.') continue;
      if (IsImagePath(name)) {
        ++images;
        continue;
      }
      files.push_back(entry.path().string());
    }
    if (ec) throw InputError(path, "cannot list the folder: " + ec.message());
    std::sort(files.begin(), files.end());
    if (images > 0) {
      throw InputError(path, "the folder holds " + std::to_string(images) +
                                 " image frames, which need face detection and tracking; this reads folders of landmark files, one per frame");
    }
    if (files.empty()) throw InputError(path, "the folder holds no landmark files (one per frame, in name order)");
    Sequence s;
    s.source = path;
    for (std::size_t k = 0; k < files.size(); ++k) {
      const LandmarkFile file = ReadLandmarkFile(files[k]);
      if (file.sets.size() != 1 || file.sets[0].size() != kNumIbugPoints) {
        throw InputError(files[k], "expected one face of 68 landmarks per frame file, found " + std::to_string(file.sets.size()) + " sets");
      }
      SequenceFrame f;
      f.frame = static_cast<long>(k) + 1;
      f.time = static_cast<double>(k) / fps;
      f.fit = std::nan("");
      f.landmarks = file.sets[0];
      s.frames.push_back(std::move(f));
    }
    return {std::move(s)};
  }
  const LandmarkFile file = ReadLandmarkFile(path);
  if (file.format != LandmarkFormat::kOpenFaceCsv) {
    throw InputError(path, "expected a landmark sequence (an OpenFace CSV, or a folder of landmark files), found " + std::string(Name(file.format)) +
                               " landmarks (" + Counted(file.sets.size(), "set") + "), which are no sequence of frames");
  }
  return FromOpenFace(file, path, fps);
}

}  // namespace fapbayes
