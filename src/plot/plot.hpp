// Pictures drawn with OpenCV and written as PNG (atomically): curves over
// time (FAP animations), heat maps (confusion matrices) and reliability
// diagrams (calibration of posteriors).
#pragma once

#include <array>

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fapbayes {

struct Curve {
  std::string name;
  std::vector<double> y;
};
struct Marker {
  double x;
  std::string label;
};
struct CurvePlot {
  std::string title, x_label, y_label;
  std::vector<double> x;
  std::vector<Curve> curves;    // one colour each, named in the legend
  std::vector<Marker> markers;  // vertical lines (key frames)
  int width = 1400, height = 800;
};
void DrawCurves(const CurvePlot& plot, const std::string& png_path);
// The PNG file's bytes, for outputs committed together with others (`name` in error messages).
std::string RenderCurves(const CurvePlot& plot, const std::string& name);

struct HeatMap {
  std::string title, subtitle, row_label, column_label;
  std::vector<std::string> rows, columns;
  Eigen::MatrixXd values;       // shown in colour (0..1 of the colour scale)
  Eigen::MatrixXd annotations;  // printed in each cell
  bool integer_annotations = true;
};
void DrawHeatMap(const HeatMap& map, const std::string& png_path);
// The PNG file's bytes, for outputs committed together with others (`name` in error messages).
std::string RenderHeatMap(const HeatMap& map, const std::string& name);

// Stacked shares over time (a timeline's posteriors): per panel, at each
// time the classes' values (summing to 1) stacked bottom to top in order,
// each class a band of its colour (BandColour); spans (events) drawn as
// bars above the bands, each with its label and a mark at its apex. One
// panel per timeline, stacked vertically, with a shared legend.
struct BandSpan {
  double from, to, apex;
  std::size_t band;  // whose colour
  std::string label;
};
struct BandPanel {
  std::string title;
  std::vector<double> x;   // times, non-decreasing
  Eigen::MatrixXd values;  // x.size() x bands
  std::vector<BandSpan> spans;
};
struct BandPlot {
  std::string title, x_label;
  std::vector<std::string> bands;
  std::vector<BandPanel> panels;
  int width = 1400, panel_height = 240;
};
// The colour (B, G, R) of band k of n: the same for the same k and n in every picture.
std::array<int, 3> BandColour(std::size_t k, std::size_t n);
std::string RenderBands(const BandPlot& plot, const std::string& name);

// One reliability diagram per panel, in rows of at most three under the
// title and the protocol (subtitle): per equal-width bin of
// the top posterior over [0, 1], a bar up to the bin's accuracy, a dot at
// its mean top posterior, the bin's count under it; the diagonal is
// perfect calibration. Empty bins (count 0) are left blank.
struct ReliabilityPanel {
  std::string title;
  std::vector<double> accuracy, confidence;
  std::vector<std::size_t> count;
};
struct ReliabilityPlot {
  std::string title;
  std::string subtitle;  // the protocol the posteriors come from
  std::vector<ReliabilityPanel> panels;
};
void DrawReliability(const ReliabilityPlot& plot, const std::string& png_path);
// The PNG file's bytes, for outputs committed together with others (`name` in error messages).
std::string RenderReliability(const ReliabilityPlot& plot, const std::string& name);

}  // namespace fapbayes
