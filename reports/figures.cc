// Line figures through PLplot's SVG device (reports/figures.h). PLplot writes a file, so
// each figure is drawn into a uniquely named temporary file, read back, and stripped of
// its XML prologue and fixed size for inlining.
#include "reports/figures.h"

#include <plstream.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "reports/svg_compact.h"
#include "src/error.h"

namespace cablefit {

namespace {

constexpr int kWidthPt = 720, kHeightPt = 320;
// The plot's own size inside the page (RenderSvg's viewport, 0.10-0.97 by 0.16-0.90).
constexpr double kPlotWidthPt = 0.87 * kWidthPt, kPlotHeightPt = 0.74 * kHeightPt;
// PLplot's positions of LegendCorner, in its order.
constexpr PLINT kCornerFlags[4] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                                   PL_POSITION_BOTTOM | PL_POSITION_RIGHT, PL_POSITION_BOTTOM | PL_POSITION_LEFT};
// PLplot keeps global state: figures are drawn one at a time (from one thread).

// cmap0 indices set up in RenderSvg.
enum Colour { kBackground = 0, kBlack = 1, kOrange = 2, kBlue = 3, kGrey = 4, kBand = 5 };
constexpr double kMarkerRadiusPt = 1.8;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
  // A non-degenerate window with a 4% margin: PLplot ends the process (plexit) on
  // invalid window limits, so they are made valid here.
  void Pad() {
    double span = hi - lo;
    if (!(span > 0)) span = std::max(std::fabs(hi), 1.0) * 1e-3;
    lo -= 0.04 * span;
    hi += 0.04 * span;
  }
};

// PLplot reads '#' as the start of an escape sequence (#u superscript, #d subscript...):
// a literal one is "##".
std::string PlplotText(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

std::string InlineSvg(const std::string& svg) {
  const size_t start = svg.find("<svg");
  if (start == std::string::npos) throw IoError("PLplot wrote no <svg> element");
  std::string out = CompactSvg(svg.substr(start));
  // Scalable: width 100% of the page, no height (the viewBox keeps the aspect ratio).
  auto replace_attribute = [&](const std::string& name, const std::string& replacement) {
    const size_t at = out.find(" " + name + "=\"");
    if (at == std::string::npos || at > out.find('>')) return;
    const size_t end = out.find('"', at + name.size() + 3);
    out.replace(at, end + 1 - at, replacement);
  };
  replace_attribute("width", " width=\"100%\"");
  replace_attribute("height", "");
  return out;
}

}  // namespace

namespace {

// A run of points cut to what the figure can show: in each of `buckets` consecutive slices
// its first, lowest, highest and last point, in their order (the line drawn through them
// covers the same pixels as through all: the plot is 720 pt wide, two buckets per point).
// A 1 kHz record's 15 000 points per series made the validation report 6 MB.
void ReduceToScreen(std::vector<PLFLT>* xs, std::vector<PLFLT>* ys, size_t buckets) {
  const size_t n = xs->size();
  if (n <= 4 * buckets) return;
  std::vector<PLFLT> rx, ry;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;  // [lo, hi)
    size_t low = lo, high = lo;
    for (size_t i = lo; i < hi; ++i) {
      if ((*ys)[i] < (*ys)[low]) low = i;
      if ((*ys)[i] > (*ys)[high]) high = i;
    }
    size_t keep[4] = {lo, std::min(low, high), std::max(low, high), hi - 1};
    for (int k = 0; k < 4; ++k) {
      if (k > 0 && keep[k] == keep[k - 1]) continue;
      rx.push_back((*xs)[keep[k]]);
      ry.push_back((*ys)[keep[k]]);
    }
  }
  *xs = std::move(rx);
  *ys = std::move(ry);
}

// Douglas-Peucker in the plot's own units (points, pt): drops every point that lies within
// tolerance_pt of the line drawn through those kept, so a smooth curve costs a few hundred
// points however finely it was sampled (the model's 4001-point grids made the bundled
// validation's page 6 MB).
void SimplifyWithin(std::vector<PLFLT>* xs, std::vector<PLFLT>* ys, const Range& x, const Range& y,
                    double tolerance_pt) {
  const size_t n = xs->size();
  if (n < 3) return;
  const double su = kPlotWidthPt / (x.hi - x.lo), sv = kPlotHeightPt / (y.hi - y.lo);
  auto u = [&](size_t i) { return ((*xs)[i] - x.lo) * su; };
  auto v = [&](size_t i) { return ((*ys)[i] - y.lo) * sv; };
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<size_t, size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const double du = u(b) - u(a), dv = v(b) - v(a), length = std::hypot(du, dv);
    double worst = -1.0;
    size_t at = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double distance = length > 0 ? std::fabs(du * (v(i) - v(a)) - dv * (u(i) - u(a))) / length
                                         : std::hypot(u(i) - u(a), v(i) - v(a));
      if (distance > worst) {
        worst = distance;
        at = i;
      }
    }
    if (worst <= tolerance_pt) continue;
    keep[at] = 1;
    stack.push_back({a, at});
    stack.push_back({at, b});
  }
  size_t m = 0;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) {
      (*xs)[m] = (*xs)[i];
      (*ys)[m] = (*ys)[i];
      ++m;
    }
  xs->resize(m);
  ys->resize(m);
}

}  // namespace

namespace {

bool HasBand(const FigureSeries& s) { return std::isfinite(s.band) && s.band > 0; }

// draw(xs, ys) for each run of a series' finite points: a NaN breaks a line.
template <typename Draw>
void ForEachFiniteRun(const FigureSeries& s, Draw draw) {
  std::vector<PLFLT> xs, ys;
  for (size_t i = 0; i <= s.x.size(); ++i) {
    if (i < s.x.size() && std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
      xs.push_back(s.x[i]);
      ys.push_back(s.y[i]);
      continue;
    }
    if (!xs.empty()) draw(xs, ys);
    xs.clear();
    ys.clear();
  }
}

}  // namespace

LegendCorner BestLegendCorner(const Figure& figure) {
  Range x, y;
  size_t entries = 0;
  for (const FigureSeries& s : figure.series) {
    entries += (s.label.empty() ? 0 : 1) + (HasBand(s) && !s.band_label.empty() ? 1 : 0);
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        x.Add(s.x[i]);
        y.Add(s.y[i]);
      }
  }
  if (!x.Valid()) return LegendCorner::kTopRight;
  x.Pad();
  y.Pad();
  // The legend's share of the plot: about a third of its width, a line per entry.
  const double width = 0.32, height = std::min(0.9, 0.06 + 0.075 * static_cast<double>(entries));
  size_t covered[4] = {0, 0, 0, 0};  // in LegendCorner's order
  for (const FigureSeries& s : figure.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double u = (s.x[i] - x.lo) / (x.hi - x.lo), v = (s.y[i] - y.lo) / (y.hi - y.lo);
      const bool right = u > 1.0 - width, left = u < width, top = v > 1.0 - height, bottom = v < height;
      covered[0] += top && right;
      covered[1] += top && left;
      covered[2] += bottom && right;
      covered[3] += bottom && left;
    }
  }
  size_t best = 0;
  for (size_t k = 1; k < 4; ++k)
    if (covered[k] < covered[best]) best = k;
  return static_cast<LegendCorner>(best);
}

std::string SvgWithUniqueIds(const std::string& svg, const std::string& prefix) {
  std::vector<std::string> ids;
  for (size_t at = svg.find(" id=\""); at != std::string::npos; at = svg.find(" id=\"", at + 1)) {
    const size_t begin = at + 5, end = svg.find('"', begin);
    if (end == std::string::npos) break;
    ids.push_back(svg.substr(begin, end - begin));
  }
  std::string out = svg;
  for (const std::string& id : ids) {
    for (const auto& [from, to] : {std::pair{" id=\"" + id + "\"", " id=\"" + prefix + "-" + id + "\""},
                                   std::pair{"url(#" + id + ")", "url(#" + prefix + "-" + id + ")"},
                                   std::pair{"href=\"#" + id + "\"", "href=\"#" + prefix + "-" + id + "\""}}) {
      for (size_t at = out.find(from); at != std::string::npos; at = out.find(from, at + to.size()))
        out.replace(at, from.size(), to);
    }
  }
  return out;
}

std::string RenderSvg(const Figure& figure) {
  Range x, y;
  for (const FigureSeries& s : figure.series) {
    if (s.x.size() != s.y.size())
      throw InputError("figure '" + figure.title + "': series '" + s.label + "' has " + std::to_string(s.x.size()) +
                       " x values and " + std::to_string(s.y.size()) + " y values");
    const double band = HasBand(s) ? s.band : 0.0;
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        x.Add(s.x[i]);
        y.Add(s.y[i] - band);
        y.Add(s.y[i] + band);
      }
  }
  if (!x.Valid()) throw InputError("figure '" + figure.title + "' has no finite point");
  x.Pad();
  y.Pad();

  // A private directory (mkdtemp, mode 0700) for PLplot's file: no predictable name in a
  // shared /tmp, no symlink to follow.
  std::string pattern = (std::filesystem::temp_directory_path() / "cablefit-figure-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw IoError("cannot create a temporary directory for a figure in " +
                  std::filesystem::temp_directory_path().string() + ": " + std::strerror(errno));
  const std::filesystem::path directory = pattern;
  const std::filesystem::path file = directory / "figure.svg";
  struct RemoveDirectory {
    std::filesystem::path path;
    ~RemoveDirectory() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } cleanup{directory};
  const std::string title = PlplotText(figure.title), x_label = PlplotText(figure.x_label),
                    y_label = PlplotText(figure.y_label);
  std::vector<std::string> legend_texts, band_texts;
  for (const FigureSeries& s : figure.series) {
    legend_texts.push_back(PlplotText(s.label));
    band_texts.push_back(PlplotText(s.band_label));
  }
  {
    plstream pls;
    pls.sdev("svg");
    pls.sfnam(file.c_str());
    pls.spage(72, 72, kWidthPt, kHeightPt, 0, 0);
    pls.scmap0n(8);
    pls.scol0(kBackground, 255, 255, 255);
    pls.scol0(kBlack, 0, 0, 0);
    pls.scol0(kOrange, 230, 120, 20);
    pls.scol0(kBlue, 31, 100, 180);
    pls.scol0(kGrey, 150, 150, 150);
    pls.scol0(kBand, 215, 215, 215);
    pls.init();
    pls.adv(0);
    pls.schr(0, 0.85);
    pls.vpor(0.10, 0.97, 0.16, 0.90);
    pls.wind(x.lo, x.hi, y.lo, y.hi);
    pls.col0(kBlack);
    pls.width(1.0);
    pls.box("bcnst", 0, 0, "bcnstv", 0, 0);
    pls.lab(x_label.c_str(), y_label.c_str(), title.c_str());

    // The bands first, behind every line: a polygon along y + band and back along y - band
    // for each finite run.
    pls.col0(kBand);
    for (const FigureSeries& s : figure.series) {
      if (!HasBand(s)) continue;
      ForEachFiniteRun(s, [&](std::vector<PLFLT>& xs, std::vector<PLFLT>& ys) {
        const size_t n = xs.size();
        if (n < 2) return;
        std::vector<PLFLT> px(xs), py(ys);
        for (size_t i = 0; i < n; ++i) py[i] += s.band;
        for (size_t i = n; i-- > 0;) {
          px.push_back(xs[i]);
          py.push_back(ys[i] - s.band);
        }
        pls.fill(static_cast<PLINT>(px.size()), px.data(), py.data());
      });
    }

    // The legend's entries: PLplot takes one array per property, each entry's own.
    std::vector<PLINT> opts, colours, styles, box_colours, box_patterns, symbol_colours, symbol_numbers;
    std::vector<PLFLT> widths, box_scales, box_line_widths, symbol_scales;
    std::vector<const char*> texts, symbols;
    auto add_entry = [&](PLINT opt, PLINT colour, PLFLT width, const char* text) {
      opts.push_back(opt);
      colours.push_back(colour);
      styles.push_back(1);
      widths.push_back(width);
      box_colours.push_back(kBand);
      box_patterns.push_back(0);
      box_scales.push_back(0.8);
      box_line_widths.push_back(1.0);
      symbol_colours.push_back(colour);
      symbol_scales.push_back(0.55);
      symbol_numbers.push_back(1);
      symbols.push_back("\u25cb");  // a white circle, like the markers
      texts.push_back(text);
    };
    for (size_t index = 0; index < figure.series.size(); ++index) {
      const FigureSeries& s = figure.series[index];
      PLINT colour = kBlack, style = 1;
      PLFLT width = 1.0;
      switch (s.style) {
        case SeriesStyle::kData: colour = kBlack; width = 2.2; break;
        // Solid, not dashed: PLplot draws each dash as its own element (a page of MB).
        case SeriesStyle::kHandbook: colour = kOrange; width = 1.4; break;
        case SeriesStyle::kFitted: colour = kBlue; width = 1.4; break;
        case SeriesStyle::kZero: colour = kGrey; width = 0.6; break;
      }
      if (s.markers) width = std::min<PLFLT>(width, 1.0);
      pls.col0(colour);
      pls.lsty(style);
      pls.width(width);
      ForEachFiniteRun(s, [&](std::vector<PLFLT>& xs, std::vector<PLFLT>& ys) {
        ReduceToScreen(&xs, &ys, 2 * kWidthPt);
        SimplifyWithin(&xs, &ys, x, y, 0.2);
        if (xs.size() >= 2) pls.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      });
      // Markers as small octagons drawn with lines, not PLplot's symbols: its SVG device
      // writes each symbol as a <text> element of ~150 bytes, where CompactSvg joins lines
      // into one path at ~40 bytes a marker.
      if (s.markers) {
        const double rx = kMarkerRadiusPt * (x.hi - x.lo) / kPlotWidthPt, ry = kMarkerRadiusPt * (y.hi - y.lo) / kPlotHeightPt;
        for (size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          PLFLT ox[9], oy[9];
          for (int k = 0; k <= 8; ++k) {
            const double angle = std::numbers::pi / 8.0 + k * std::numbers::pi / 4.0;
            ox[k] = s.x[i] + rx * std::cos(angle);
            oy[k] = s.y[i] + ry * std::sin(angle);
          }
          pls.line(9, ox, oy);
        }
      }
      if (!s.label.empty())
        add_entry(PL_LEGEND_LINE | (s.markers ? PL_LEGEND_SYMBOL : 0), colour, width, legend_texts[index].c_str());
      if (HasBand(s) && !s.band_label.empty()) add_entry(PL_LEGEND_COLOR_BOX, kBand, 1.0, band_texts[index].c_str());
    }
    pls.lsty(1);
    if (!texts.empty()) {
      PLFLT legend_width = 0, legend_height = 0;
      const std::vector<PLINT> text_colours(texts.size(), kBlack);
      pls.legend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
                 kCornerFlags[static_cast<int>(BestLegendCorner(figure))] | PL_POSITION_INSIDE, 0.01, 0.01, 0.06,
                 kBackground, kGrey, 1, 0,
                 0, static_cast<PLINT>(texts.size()), opts.data(), 0.8, 0.75, 1.6, 0.0, text_colours.data(),
                 texts.data(), box_colours.data(), box_patterns.data(), box_scales.data(), box_line_widths.data(),
                 colours.data(), styles.data(), widths.data(), symbol_colours.data(), symbol_scales.data(),
                 symbol_numbers.data(), symbols.data());
    }
  }  // ~plstream ends the stream and closes the file

  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  if (text.str().empty()) throw IoError("PLplot wrote nothing to " + file.string());
  return InlineSvg(text.str());
}

}  // namespace cablefit
