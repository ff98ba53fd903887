// Pictures drawn with OpenCV and written as PNG (atomically): curves over
// time (FAP animations), heat maps (confusion matrices) and reliability
// diagrams (calibration of posteriors).
#pragma once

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

// One reliability diagram per panel, side by side: per equal-width bin of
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
  std::vector<ReliabilityPanel> panels;
};
void DrawReliability(const ReliabilityPlot& plot, const std::string& png_path);
// The PNG file's bytes, for outputs committed together with others (`name` in error messages).
std::string RenderReliability(const ReliabilityPlot& plot, const std::string& name);

}  // namespace fapbayes
