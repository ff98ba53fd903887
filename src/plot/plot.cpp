#include "plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "codec/codec.hpp"
#include "core/error.hpp"
#include "core/output.hpp"

namespace fapbayes {

namespace {
const cv::Scalar kBlack(0, 0, 0), kGrey(160, 160, 160), kLight(225, 225, 225), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string EncodedPng(const cv::Mat& image, const std::string& path) {
  const std::vector<unsigned char> png = EncodePng(image, path);
  return std::string(png.begin(), png.end());
}

cv::Scalar Colour(std::size_t k, std::size_t n) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<double>(180 * k / std::max<std::size_t>(n, 1)), 220, k % 2 ? 170 : 230));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto p = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(p[0], p[1], p[2]);
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, cv::Scalar colour = kBlack, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = 0.5) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

std::string Tick(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2g", v);
  return buf;
}

// A "nice" step for about n ticks over span.
double NiceStep(double span, int n) {
  const double raw = span / n, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10 * mag;
}
}  // namespace

std::string RenderCurves(const CurvePlot& plot, const std::string& png_path) {
  const int legend_columns = plot.curves.size() > 24 ? 2 : 1;
  const int legend_width = 230 * legend_columns;
  cv::Mat img(plot.height, plot.width, CV_8UC3, kWhite);
  const int left = 80, right = plot.width - legend_width - 20, top = 50, bottom = plot.height - 60;
  double xmin = plot.x.empty() ? 0 : plot.x.front(), xmax = plot.x.empty() ? 1 : plot.x.back();
  if (xmax <= xmin) xmax = xmin + 1;
  double ymin = 0, ymax = 0;
  for (const auto& c : plot.curves) {
    for (double v : c.y) {
      ymin = std::min(ymin, v);
      ymax = std::max(ymax, v);
    }
  }
  if (ymax - ymin < 1e-9) ymax = ymin + 1;
  const double pad = 0.05 * (ymax - ymin);
  ymin -= pad;
  ymax += pad;
  const auto px = [&](double x) { return static_cast<int>(std::lround(left + (x - xmin) / (xmax - xmin) * (right - left))); };
  const auto py = [&](double y) { return static_cast<int>(std::lround(bottom - (y - ymin) / (ymax - ymin) * (bottom - top))); };
  // Grid and ticks.
  const double ystep = NiceStep(ymax - ymin, 8), xstep = NiceStep(xmax - xmin, 10);
  for (double y = std::ceil(ymin / ystep) * ystep; y <= ymax; y += ystep) {
    cv::line(img, {left, py(y)}, {right, py(y)}, std::abs(y) < 1e-9 ? kGrey : kLight, 1);
    Text(img, Tick(y), {left - 8 - TextWidth(Tick(y), 0.45), py(y) + 5}, 0.45);
  }
  for (double x = std::ceil(xmin / xstep) * xstep; x <= xmax + 1e-9; x += xstep) {
    cv::line(img, {px(x), bottom}, {px(x), bottom + 5}, kBlack, 1);
    Text(img, Tick(x), {px(x) - TextWidth(Tick(x), 0.45) / 2, bottom + 22}, 0.45);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, kBlack, 1);
  // Key frames.
  for (const Marker& m : plot.markers) {
    const int x = px(m.x);
    for (int y = top; y < bottom; y += 8) cv::line(img, {x, y}, {x, std::min(y + 4, bottom)}, kGrey, 1);
    Text(img, m.label, {std::min(x + 4, right - TextWidth(m.label, 0.45) - 2), top + 16}, 0.45, kBlack);
  }
  // Curves and the legend.
  for (std::size_t k = 0; k < plot.curves.size(); ++k) {
    const cv::Scalar colour = Colour(k, plot.curves.size());
    const auto& y = plot.curves[k].y;
    for (std::size_t i = 1; i < y.size() && i < plot.x.size(); ++i) {
      cv::line(img, {px(plot.x[i - 1]), py(y[i - 1])}, {px(plot.x[i]), py(y[i])}, colour, 2, cv::LINE_AA);
    }
    const int per_column = static_cast<int>((plot.curves.size() + static_cast<std::size_t>(legend_columns) - 1) / static_cast<std::size_t>(legend_columns));
    const int col = static_cast<int>(k) / per_column, row = static_cast<int>(k) % per_column;
    const int lx = right + 20 + col * 230, ly = top + 10 + row * std::min(22, (bottom - top) / std::max(per_column, 1));
    cv::line(img, {lx, ly}, {lx + 24, ly}, colour, 3, cv::LINE_AA);
    Text(img, plot.curves[k].name, {lx + 30, ly + 5}, 0.42);
  }
  Text(img, plot.title, {left, 30}, 0.7, kBlack, 2);
  Text(img, plot.x_label, {(left + right) / 2 - TextWidth(plot.x_label) / 2, plot.height - 20}, 0.55);
  cv::Mat label(30, TextWidth(plot.y_label, 0.55) + 10, CV_8UC3, kWhite);
  Text(label, plot.y_label, {5, 20}, 0.55);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int ry = std::max(0, (top + bottom) / 2 - rotated.rows / 2);
  if (ry + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(5, ry, rotated.cols, rotated.rows)));
  return EncodedPng(img, png_path);
}

std::array<int, 3> BandColour(std::size_t k, std::size_t n) {
  const cv::Scalar c = Colour(k, n);
  return {static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2])};
}

std::string RenderBands(const BandPlot& plot, const std::string& png_path) {
  const std::size_t K = plot.bands.size();
  // Per panel: its events row, its bands, then its time ticks and the gap to the next one (the last one's ticks and the axis title inside the image).
  const int legend = 30, top_margin = 40, bottom_margin = 40, events = 34, after = 36;
  const int height = top_margin + legend + static_cast<int>(plot.panels.size()) * (events + plot.panel_height + after) + bottom_margin;
  cv::Mat img(height, plot.width, CV_8UC3, kWhite);
  Text(img, plot.title, {20, 28}, 0.7, kBlack, 2);
  const int left = 80, right = plot.width - 30;
  int lx = left;
  for (std::size_t k = 0; k < K; ++k) {  // the legend
    const auto c = BandColour(k, K);
    cv::rectangle(img, cv::Rect(lx, top_margin + 6, 18, 14), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    Text(img, plot.bands[k], {lx + 24, top_margin + 18});
    lx += 40 + TextWidth(plot.bands[k]);
  }
  int y0 = top_margin + legend;
  for (const BandPanel& panel : plot.panels) {
    const int band_top = y0 + events, band_bottom = band_top + plot.panel_height;
    const double xmin = panel.x.empty() ? 0 : panel.x.front();
    double xmax = panel.x.empty() ? 1 : panel.x.back();
    if (xmax <= xmin) xmax = xmin + 1;
    const auto px = [&](double x) { return static_cast<int>(std::lround(left + (x - xmin) / (xmax - xmin) * (right - left))); };
    // Each pixel column shows the frame at or before its time.
    for (int col = left; col < right && !panel.x.empty(); ++col) {
      const double t = xmin + (col - left + 0.5) / (right - left) * (xmax - xmin);
      const auto it = std::upper_bound(panel.x.begin(), panel.x.end(), t);
      const auto frame = static_cast<Eigen::Index>(std::max<std::ptrdiff_t>(0, (it - panel.x.begin()) - 1));
      double acc = 0;
      for (std::size_t k = 0; k < K; ++k) {
        const double v = std::max(0.0, panel.values(frame, static_cast<Eigen::Index>(k)));
        const int ya = band_bottom - static_cast<int>(std::lround(acc * plot.panel_height));
        acc += v;
        const int yb = band_bottom - static_cast<int>(std::lround(std::min(1.0, acc) * plot.panel_height));
        const auto c = BandColour(k, K);
        if (ya > yb) cv::line(img, {col, yb}, {col, ya - 1}, cv::Scalar(c[0], c[1], c[2]));
      }
    }
    cv::rectangle(img, cv::Rect(left, band_top, right - left, plot.panel_height), kBlack);
    Text(img, "0", {left - 20, band_bottom + 5});
    Text(img, "1", {left - 20, band_top + 5});
    Text(img, panel.title, {right - TextWidth(panel.title, 0.45), y0 + 12}, 0.45, kGrey);
    for (const BandSpan& s : panel.spans) {  // events above the bands
      const auto c = BandColour(s.band, K);
      const int a = px(s.from), b = std::max(px(s.to), a + 2), y = y0 + 18;
      cv::rectangle(img, cv::Rect(a, y, b - a, 8), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
      const int apex = px(s.apex);
      cv::line(img, {apex, y - 3}, {apex, y + 11}, kBlack, 2);
      if (TextWidth(s.label, 0.4) < b - a) Text(img, s.label, {a + 2, y - 2}, 0.4);
    }
    // Time ticks.
    const double step = NiceStep(xmax - xmin, 10);
    for (double x = std::ceil(xmin / step) * step; x <= xmax + 1e-9; x += step) {
      cv::line(img, {px(x), band_bottom}, {px(x), band_bottom + 5}, kBlack);
      Text(img, Tick(x), {px(x) - 8, band_bottom + 18}, 0.4);
    }
    y0 = band_bottom + after;
  }
  Text(img, plot.x_label, {plot.width / 2 - TextWidth(plot.x_label) / 2, height - 14});
  return EncodedPng(img, png_path);
}

std::string RenderHeatMap(const HeatMap& map, const std::string& png_path) {
  const int n_rows = static_cast<int>(map.rows.size()), n_cols = static_cast<int>(map.columns.size());
  const int cell = 90, left = 170, top = 130;
  const int width = std::max({left + n_cols * cell + 140, TextWidth(map.subtitle, 0.42) + 40, TextWidth(map.column_label, 0.6) + 40});
  const int height = top + n_rows * cell + 40;
  cv::Mat img(height, width, CV_8UC3, kWhite);
  const auto colour = [](double v) {
    v = std::min(1.0, std::max(0.0, v));
    cv::Mat grey(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(std::lround(255 * v))));
    cv::Mat c;
    cv::applyColorMap(grey, c, cv::COLORMAP_VIRIDIS);
    const auto p = c.at<cv::Vec3b>(0, 0);
    return cv::Scalar(p[0], p[1], p[2]);
  };
  for (int r = 0; r < n_rows; ++r) {
    for (int c = 0; c < n_cols; ++c) {
      const double v = map.values(r, c);
      const cv::Rect box(left + c * cell, top + r * cell, cell, cell);
      cv::rectangle(img, box, colour(v), cv::FILLED);
      cv::rectangle(img, box, kWhite, 1);
      char buf[32];
      std::snprintf(buf, sizeof buf, map.integer_annotations ? "%.0f" : "%.2f", map.annotations(r, c));
      const cv::Scalar ink = v > 0.6 ? kBlack : kWhite;
      Text(img, buf, {box.x + cell / 2 - TextWidth(buf, 0.6) / 2, box.y + cell / 2 + 6}, 0.6, ink, 2);
    }
    Text(img, map.rows[static_cast<std::size_t>(r)], {left - 12 - TextWidth(map.rows[static_cast<std::size_t>(r)], 0.55), top + r * cell + cell / 2 + 6}, 0.55);
  }
  for (int c = 0; c < n_cols; ++c) {
    const std::string& s = map.columns[static_cast<std::size_t>(c)];
    Text(img, s, {left + c * cell + cell / 2 - TextWidth(s, 0.55) / 2, top - 12}, 0.55);
  }
  Text(img, map.title, {20, 32}, 0.7, kBlack, 2);
  if (!map.subtitle.empty()) Text(img, map.subtitle, {20, 56}, 0.42);
  // Centred over the columns, but never cut at the left edge (one column is narrower than its title).
  const int label_x = std::clamp(left + n_cols * cell / 2 - TextWidth(map.column_label, 0.6) / 2, 10, std::max(10, width - TextWidth(map.column_label, 0.6) - 10));
  Text(img, map.column_label, {label_x, top - 45}, 0.6);
  cv::Mat label(30, TextWidth(map.row_label, 0.6) + 10, CV_8UC3, kWhite);
  Text(label, map.row_label, {5, 20}, 0.6);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int ry = top + n_rows * cell / 2 - rotated.rows / 2;
  if (ry >= 0 && ry + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(8, ry, rotated.cols, rotated.rows)));
  // Colour scale.
  const int sx = left + n_cols * cell + 40, sh = n_rows * cell;
  for (int y = 0; y < sh; ++y) cv::line(img, {sx, top + y}, {sx + 24, top + y}, colour(1.0 - static_cast<double>(y) / (sh - 1)), 1);
  cv::rectangle(img, {sx, top}, {sx + 24, top + sh}, kBlack, 1);
  for (double v : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const int y = top + static_cast<int>(std::lround((1.0 - v) * (sh - 1)));
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    Text(img, buf, {sx + 30, y + 5}, 0.45);
  }
  return EncodedPng(img, png_path);
}

std::string RenderReliability(const ReliabilityPlot& plot, const std::string& png_path) {
  // Panels in rows of at most 3, under the title and the protocol.
  const int side = 420, margin = 70, head = 110, top = 50, below = 90;
  const int n = std::max<int>(1, static_cast<int>(plot.panels.size())), columns = std::min(n, 3), rows = (n + columns - 1) / columns;
  const int width = std::max(columns * (side + 2 * margin), TextWidth(plot.subtitle, 0.45) + 40), height = head + rows * (top + side + below);
  cv::Mat img(height, width, CV_8UC3, kWhite);
  Text(img, plot.title, {20, 32}, 0.65, kBlack, 2);
  if (!plot.subtitle.empty()) Text(img, plot.subtitle, {20, 58}, 0.45);
  for (std::size_t k = 0; k < plot.panels.size(); ++k) {
    const ReliabilityPanel& p = plot.panels[k];
    const int column = static_cast<int>(k) % columns, row = static_cast<int>(k) / columns;
    const int panel_top = head + row * (top + side + below) + top;
    const int x0 = column * (side + 2 * margin) + margin, y0 = panel_top + side;
    const auto at = [&](double x, double y) { return cv::Point(x0 + static_cast<int>(std::lround(x * side)), y0 - static_cast<int>(std::lround(y * side))); };
    Text(img, p.title, {x0, panel_top - 14}, 0.55, kBlack, 1);
    for (double v = 0; v <= 1.0001; v += 0.2) {
      cv::line(img, at(0, v), at(1, v), kLight, 1);
      Text(img, Tick(v), {x0 - 38, at(0, v).y + 5}, 0.45);
      Text(img, Tick(v), {at(v, 0).x - 8, y0 + 20}, 0.45);
    }
    const std::size_t bins = p.accuracy.size();
    for (std::size_t b = 0; b < bins; ++b) {
      if (p.count[b] == 0) continue;
      const double lo = static_cast<double>(b) / static_cast<double>(bins), hi = static_cast<double>(b + 1) / static_cast<double>(bins);
      cv::rectangle(img, at(lo, p.accuracy[b]), at(hi, 0), Colour(0, 4), cv::FILLED);
      cv::rectangle(img, at(lo, p.accuracy[b]), at(hi, 0), kWhite, 1);
      cv::circle(img, at((lo + hi) / 2, p.confidence[b]), 4, kBlack, cv::FILLED, cv::LINE_AA);
      const std::string n = std::to_string(p.count[b]);
      Text(img, n, {at((lo + hi) / 2, 0).x - TextWidth(n, 0.35) / 2, y0 + 38}, 0.35, kGrey);
    }
    cv::line(img, at(0, 0), at(1, 1), kGrey, 1, cv::LINE_AA);
    cv::rectangle(img, at(0, 1), at(1, 0), kBlack, 1);
    Text(img, "top posterior (bins; dot: its mean; grey: count)", {x0, y0 + 62}, 0.45);
    Text(img, "accuracy (bars)", {x0 - 60, panel_top - 30}, 0.45);
  }
  return EncodedPng(img, png_path);
}

void DrawCurves(const CurvePlot& plot, const std::string& png_path) { WriteFileAtomically(png_path, RenderCurves(plot, png_path)); }
void DrawHeatMap(const HeatMap& map, const std::string& png_path) { WriteFileAtomically(png_path, RenderHeatMap(map, png_path)); }
void DrawReliability(const ReliabilityPlot& plot, const std::string& png_path) { WriteFileAtomically(png_path, RenderReliability(plot, png_path)); }

}  // namespace fapbayes
