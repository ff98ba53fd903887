// Results drawn over the images they were measured on: detected faces
// (boxes, the 68 landmarks and the feature points they give), faces with
// labels placed so that none overlaps another, and timelines over their
// frames (each face's landmarks and a label by its box: face id, the
// filtered emotion and its posterior) as a video file.
//
// Units: pixels, image x right, y down; frames numbered from 1, as the
// sequences number them (track/track.hpp).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "detect/detect.hpp"
#include "timeline/sequence.hpp"
#include "timeline/timeline.hpp"

namespace fapbayes {

// The image with each face's box, score, landmarks (blue) and feature points (red, named when the face is 120 pixels wide or more).
cv::Mat DrawFaces(const cv::Mat& bgr, const ImageFaces& faces);

// Where to put a text label of size sizes[k] for each face box boxes[k]
// (pixels) so that no two labels overlap, none covers another face and each
// lies inside the image (when there is such a place; then without the
// image, then over faces): the first free place among just above the box,
// just below it, inside its top edge, left and right of it, then further
// above and below in steps of a label's height. Faces are placed in the
// order given (largest first).
std::vector<cv::Rect> PlaceLabels(const std::vector<cv::Rect>& boxes, const std::vector<cv::Size>& sizes, cv::Size image);

// The image with each face's box and its label (e.g. "joy 0.97"), placed by PlaceLabels.
cv::Mat DrawLabelledFaces(const cv::Mat& bgr, const std::vector<cv::Rect>& boxes, const std::vector<std::string>& labels);

// The frames again (the video file `source`, or the image frames' paths
// when `images` is not empty), each with the landmarks of every face at that
// frame (sequences[k], as tracked) and a label by its box (face id, the
// filtered emotion of timelines[k] and its posterior), written as an MJPG
// AVI at the video's frame rate (`fps` for image frames, or when the video
// does not say). Written to a temporary file beside `output` and renamed
// into place: whole or not at all. InputError naming the file otherwise.
void DrawTimelineVideo(const std::string& source, const std::vector<std::string>& images, const std::vector<Sequence>& sequences,
                       const std::vector<Timeline>& timelines, double fps, const std::string& output);

}  // namespace fapbayes
