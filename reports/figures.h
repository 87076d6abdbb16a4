// Line figures for validation reports, drawn by PLplot's SVG device and returned as SVG
// text ready to be inlined into HTML (no XML prologue, scalable: width 100%, viewBox
// kept). PLplot rather than hand-drawn SVG: axes, tick labelling and legends from a kept
// library (docs/report-format.md).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace cablefit {

enum class SeriesStyle {
  kData,      // measured history: thick black
  kHandbook,  // model with the case file's coefficients: orange (named for metrics.json's key)
  kFitted,    // model with fitted coefficients: blue
  kZero,      // a reference line (zero residual): thin grey
};

struct FigureSeries {
  std::string label;  // legend text
  SeriesStyle style = SeriesStyle::kData;
  std::vector<double> x, y;  // same length; non-finite points break the line
  // A marker at every point (sparse data: a digitized curve, a slow logger), and the line
  // drawn thinner so that the markers show.
  bool markers = false;
  // A shaded band of +-band around the series, drawn behind every line (the data's noise
  // sigma, in y's unit); NaN or <= 0: none.
  double band = std::numeric_limits<double>::quiet_NaN();
  std::string band_label{};  // the band's legend text (none if empty)
};

struct Figure {
  std::string title;
  std::string x_label;  // with its unit: "time (s)"
  std::string y_label;  // "top tension (N)"
  std::vector<FigureSeries> series;
};

// The figure as SVG text (PLplot svg device, 720 x 320 points). Throws InputError for a
// figure with no finite point or mismatched x/y lengths, IoError when PLplot cannot write
// its temporary file (in the system temporary directory, removed afterwards).
std::string RenderSvg(const Figure& figure);

// Where RenderSvg puts the legend: the inside corner whose legend-sized box (a third of the
// plot's width, a line per labelled series) covers the fewest points; the top right on a tie.
enum class LegendCorner { kTopRight, kTopLeft, kBottomRight, kBottomLeft };
LegendCorner BestLegendCorner(const Figure& figure);

// svg with every element id X (and its references url(#X), href="#X") renamed prefix-X, so
// that several inline SVGs in one HTML page keep their ids unique (PLplot numbers its clip
// paths from 0 in every file).
std::string SvgWithUniqueIds(const std::string& svg, const std::string& prefix);

}  // namespace cablefit
