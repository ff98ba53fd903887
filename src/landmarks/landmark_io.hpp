// Reading and writing landmark files.
//
// Formats, recognised by content (the extension is not trusted):
//  - CK+ landmark text: 68 lines of "x y" ("   2.1779900e+02   2.1708700e+02").
//  - iBUG/300-W .pts: "version: 1", "n_points: 68", "{", 68 lines, "}".
//  - OpenFace 2.x CSV (FeatureExtraction, FaceLandmarkImg): a header naming
//    x_0..x_67 and y_0..y_67 among other columns; one set per row; rows whose
//    `success` is 0 are skipped and counted.
//  - dlib imglab XML: one set per <box> with 68 <part name='NN' x y/>.
//  - MPEG-4 feature-point files: "<group>.<index> <x> <y> [z]" per line (z
//    ignored), '#' starts a comment; only defined FPs, each at most once.
// All coordinates: pixels, x right, y down. Every error is an InputError
// naming the file and the line: wrong counts, non-numbers, NaN/Inf,
// truncation, binary data.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/text.hpp"
#include "landmarks/landmark_set.hpp"

namespace fapbayes {

enum class LandmarkFormat { kCkplus, kPts, kOpenFaceCsv, kImglabXml, kFpFile };
std::string_view Name(LandmarkFormat f);  // ckplus, pts, openface-csv, imglab-xml, fp

// One data row of an OpenFace CSV, success 0 included (a frame without a
// face: a gap of a video's timeline). NaN where the file has no such column.
struct OpenFaceRow {
  double frame = 0, face_id = 0, timestamp = 0, confidence = 0;
  bool success = true;
  int set = -1;  // index into LandmarkFile::sets; -1 for success 0
};

struct LandmarkFile {
  LandmarkFormat format;
  std::vector<LandmarkSet> sets;
  int skipped = 0;  // OpenFace rows with success = 0; imglab boxes without parts
  std::vector<OpenFaceRow> rows;  // OpenFace CSVs: every data row, in file order
};

// Recognises the format of `text` (named `where` in messages).
LandmarkFormat DetectLandmarkFormat(std::string_view text, const std::string& where);

// Each parser takes the whole text of a file; `where` names it in messages.
LandmarkSet ParseCkplus(std::string_view text, const std::string& where);
LandmarkSet ParsePts(std::string_view text, const std::string& where);
LandmarkFile ParseOpenFaceCsv(std::string_view text, const std::string& where);
LandmarkFile ParseImglabXml(std::string_view text, const std::string& where);
LandmarkSet ParseFpFile(std::string_view text, const std::string& where);

// The largest landmark coordinate read, in pixels (larger or infinite ones
// are errors naming the point; NaN stays: no point).
inline constexpr double kMaxLandmarkCoordinate = 1e7;

// Any of those formats, told by DetectLandmarkFormat; coordinates are checked
// against kMaxLandmarkCoordinate.
LandmarkFile ParseLandmarks(std::string_view text, const std::string& where);
// The file at `path`. An OpenFace CSV over kStreamedCsvBytes is read line
// by line, its text never held whole (memory: the landmarks, about 1.1 kB
// a frame; ten minutes of video pass 64 MiB); other files are read whole,
// up to kWholeFileBytes (anything else larger is an InputError).
inline constexpr std::size_t kWholeFileBytes = std::size_t{64} << 20;
inline constexpr std::size_t kStreamedCsvBytes = std::size_t{1} << 20;
LandmarkFile ReadLandmarkFile(const std::string& path);
// An OpenFace CSV read line by line (the same result as ParseOpenFaceCsv of its text, coordinates checked).
LandmarkFile ReadOpenFaceCsvFile(const std::string& path);

// Photographs instead of landmark files: paths ending in .jpg, .jpeg, .png
// or .bmp are handed to an image landmarker that the caller passes in (the
// detection stage makes one: the largest face of the photograph). Without
// one, reading an image is an InputError that says so.
using ImageLandmarker = std::function<LandmarkSet(const std::string& image_path)>;
bool IsImagePath(const std::string& path);

// Reads exactly one landmark set. `spec` is a path, or "path#k" for the
// k-th set (1-based) of a file that holds several (OpenFace rows, imglab
// boxes). A file with several sets and no "#k" is an error. A photograph
// goes through `images`.
LandmarkSet ReadOneLandmarkSet(const std::string& spec, const ImageLandmarker& images = {});

// Writers; each output parses back with its reader to the same points.
// Numbers are written in the shortest form that reads back exactly.
std::string FormatPts(const LandmarkSet& set);     // requires a 68-point set
std::string FormatCkplus(const LandmarkSet& set);  // requires a 68-point set
// OpenFace 2.x style CSV, one row per set (frame, face_id, confidence,
// success, x_0..x_67, y_0..y_67); confidence = the box's score when known.
std::string FormatOpenFaceCsv(const std::vector<LandmarkSet>& sets);
// The FPs of the set (for a 68-point set, the FPs its points give).
std::string FormatFpFile(const LandmarkSet& set);

}  // namespace fapbayes
