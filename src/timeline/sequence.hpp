// Landmark sequences: the frames of one video (or image sequence) in time
// order, each with the 68 landmarks of a face or none (a gap).
//
// Sources (ReadSequences):
//  - an OpenFace 2.x CSV (FeatureExtraction's one row per frame and face:
//    frame, face_id, timestamp, confidence, success, x_0..x_67, y_0..y_67;
//    spaces after commas as OpenFace writes them). Rows with success 0 are
//    kept as gaps (status "missing"); timestamps are used when the file has
//    them and they increase (one timestamp throughout, as OpenFace writes
//    for a folder of images, is read as frame / fps; a face's timestamp that
//    stands still or goes back is an error); one sequence per face_id;
//  - a folder of landmark files, one frame each, in name order (a CK+
//    sequence folder Landmarks/Sxxx/yyy/ is one), at a given frame rate.
// Units: pixels, image x right, y down; times in seconds.
#pragma once

#include <string>
#include <vector>

#include "landmarks/landmark_set.hpp"

namespace fapbayes {

// detected / tracked / lost come from video tracking; read: landmarks
// from a file; missing: the source has no face for the frame.
enum class FrameStatus { kDetected, kTracked, kLost, kRead, kMissing };
std::string_view Name(FrameStatus s);

struct SequenceFrame {
  long frame = 0;      // the source's frame number (1-based for files)
  double time = 0;     // seconds
  FrameStatus status = FrameStatus::kRead;
  double fit = 0;      // fit quality in [0, 1] where the source gives one (OpenFace confidence), NaN otherwise
  LandmarkSet landmarks;  // no points for a frame without a face
  bool has_face() const { return landmarks.size() > 0; }
};

struct Sequence {
  std::string source;  // the file or folder
  int face_id = 0;
  bool timestamps = false;  // times from the source (else frame / fps)
  std::vector<SequenceFrame> frames;
};

// The sequences of one input (a file or a folder), one per face. `fps`
// gives the times of frames without timestamps. InputError naming the
// file and line for anything unreadable; a folder without landmark files
// or a file that is no OpenFace CSV is an InputError too.
std::vector<Sequence> ReadSequences(const std::string& path, double fps);

}  // namespace fapbayes
