// CompactSvg (reports/svg_compact.h) keeps the picture. Reference: the input's own
// geometry: every polyline's points read back from the compacted <path>'s relative moves
// (decoded here independently) to the 0.05-unit rounding half-step, in the input's order;
// attributes, texts and filled shapes as they were, less the documented defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "reports/figures.h"
#include "reports/svg_compact.h"
#include "src/error.h"

namespace cablefit {
namespace {

struct Point {
  double x, y;
};

// The subpaths of a path's d written as "Mx,y" then "l" relative pairs (all CompactSvg
// writes), as absolute points.
std::vector<std::vector<Point>> DecodePath(const std::string& d) {
  std::vector<std::vector<Point>> subpaths;
  const char* p = d.c_str();
  char command = 0;
  Point pen{0, 0};
  auto number = [&]() {
    while (*p == ',' || *p == ' ') ++p;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    EXPECT_NE(end, p) << "a number expected at '" << p << "'";
    p = end;
    return v;
  };
  while (*p) {
    if (*p == 'M' || *p == 'l') {
      command = *p++;
      if (command == 'l') continue;
      pen = {number(), 0};
      pen.y = number();
      subpaths.push_back({pen});
      continue;
    }
    EXPECT_EQ(command, 'l') << "coordinates after M must follow an l";
    const double dx = number(), dy = number();
    pen = {pen.x + dx, pen.y + dy};
    subpaths.back().push_back(pen);
  }
  return subpaths;
}

std::vector<std::string> Attributes(const std::string& svg, const std::string& element, const std::string& name) {
  std::vector<std::string> out;
  for (size_t at = svg.find("<" + element + " "); at != std::string::npos; at = svg.find("<" + element + " ", at + 1)) {
    const size_t end = svg.find('>', at);
    const size_t key = svg.find(" " + name + "=\"", at);
    if (key == std::string::npos || key > end) continue;
    const size_t begin = key + name.size() + 3;
    out.push_back(svg.substr(begin, svg.find('"', begin) - begin));
  }
  return out;
}

const char* kPlplotLike = R"svg(<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<svg
  xmlns="http://www.w3.org/2000/svg"
  version="1.1"
  viewBox="0 0 720 320"
  >
  <!-- a comment -->
  <g
    transform="matrix(1.000000 0.000000 0.000000 -1.000000 0.000000 320.000000)"
    >
    <polyline
      stroke-width="1.000000e+00"
      stroke="#000000"
      stroke-opacity="1.000000"
      fill="none"
      points="72.01,51.20 698.40,51.20"
      />
    <polyline
      stroke-width="1.000000e+00"
      stroke="#000000"
      stroke-opacity="1.000000"
      fill="none"
      points="95.21,51.20 95.21,59.00"
      />
    <polyline
      stroke-width="1.400000e+00"
      stroke="#1F64B4"
      stroke-opacity="1.000000"
      fill="none"
      points="100.00,100.00 100.04,100.04 101.26,99.01 102.51,98.76"
      />
    <polyline
      stroke-width="1.400000e+00"
      stroke="#1F64B4"
      stroke-opacity="1.000000"
      fill="none"
      points="102.51,98.76 110.00,120.00 "
      />
    <polyline
      stroke-width="1.400000e+00"
      stroke="#FFFFFF"
      stroke-opacity="1.000000"
      fill="#FFFFFF"
      fill-opacity="1.000000"
      fill-rule="nonzero"
      points="437.86,96.00 437.86,53.57 692.12,53.57 692.12,96.00 437.86,96.00 "
      />
    <clipPath
      id="text-clipping0"
      >
      <polygon
        points="0.000000,0.000000 0.000000,319.997559 720.000000,319.997559 720.000000,0.000000"
        />
    </clipPath>
    <clipPath
      id="inner"
      >
      <polygon
        points="100,100 100,200 200,200 200,100"
        />
    </clipPath>
    <g
      clip-path="url(#text-clipping0)"
      >
      <text
        dominant-baseline="no-change"
        fill="#000000"
        fill-opacity="1.000000"
        xml:space="preserve"
        font-size="11"
        transform="matrix(1.000000 0.000000 0.000000 -1.000000 95.210425 37.947935)"
        text-anchor="middle"
        x="0.000000"
        y="4.675564"
><tspan font-family="sans-serif" font-style="normal" font-weight="normal">&#x61;&#x20;&#x3c;&#x73;&#x3e; &#x26; &#x2212;</tspan></text>
    </g>
    <g
      clip-path="url(#inner)"
      >
      <polyline
        stroke-width="1.000000e+00"
        stroke="#000000"
        fill="none"
        points="150,150 160,160"
        />
    </g>
  </g>
</svg>
)svg";

TEST(SvgCompact, KeepsTheGeometryAndDropsOnlyDefaults) {
  const std::string svg = CompactSvg(kPlplotLike);
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u) << svg.substr(0, 60);
  EXPECT_EQ(svg.find("<?xml"), std::string::npos);
  EXPECT_EQ(svg.find("<!--"), std::string::npos);
  EXPECT_EQ(svg.find("stroke-opacity"), std::string::npos);
  EXPECT_EQ(svg.find("no-change"), std::string::npos);
  // The page-sized clip and its group are gone; the inner clip stays and still applies.
  EXPECT_EQ(svg.find("text-clipping0"), std::string::npos) << svg;
  EXPECT_NE(svg.find("<clipPath id=\"inner\">"), std::string::npos) << svg;
  EXPECT_NE(svg.find("<g clip-path=\"url(#inner)\">"), std::string::npos) << svg;

  // Two black polylines became one path of two subpaths; the blue ones one path of one
  // subpath (the second starts where the first ended), its 0.04-unit step rounded away.
  const std::vector<std::string> d = Attributes(svg, "path", "d");
  const std::vector<std::string> stroke = Attributes(svg, "path", "stroke");
  ASSERT_EQ(d.size(), 4u) << svg;  // black, blue, the filled box, the clipped line
  ASSERT_EQ(stroke.size(), 4u);
  EXPECT_EQ(stroke[0], "#000");
  EXPECT_EQ(stroke[1], "#1F64B4");
  EXPECT_EQ(Attributes(svg, "path", "stroke-width")[1], "1.4");
  const std::vector<std::vector<Point>> black = DecodePath(d[0]), blue = DecodePath(d[1]);
  const std::vector<std::vector<Point>> black_in = {{{72.01, 51.2}, {698.4, 51.2}}, {{95.21, 51.2}, {95.21, 59.0}}};
  const std::vector<Point> blue_in = {{100, 100}, {101.26, 99.01}, {102.51, 98.76}, {110, 120}};
  ASSERT_EQ(black.size(), 2u);
  for (size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(black[s].size(), black_in[s].size());
    for (size_t i = 0; i < black[s].size(); ++i) {
      EXPECT_NEAR(black[s][i].x, black_in[s][i].x, 0.05 + 1e-9);
      EXPECT_NEAR(black[s][i].y, black_in[s][i].y, 0.05 + 1e-9);
    }
  }
  ASSERT_EQ(blue.size(), 1u) << d[1];
  ASSERT_EQ(blue[0].size(), blue_in.size()) << d[1];
  for (size_t i = 0; i < blue_in.size(); ++i) {
    EXPECT_NEAR(blue[0][i].x, blue_in[i].x, 0.05 + 1e-9);
    EXPECT_NEAR(blue[0][i].y, blue_in[i].y, 0.05 + 1e-9);
  }
  // A filled polyline is a path of its own (a fill's winding depends on its neighbours)
  // and keeps its fill and fill rule.
  EXPECT_EQ(Attributes(svg, "path", "fill"), (std::vector<std::string>{"none", "none", "#FFF", "none"}));
  EXPECT_EQ(Attributes(svg, "path", "fill-rule"), std::vector<std::string>{"nonzero"});
  const std::vector<std::vector<Point>> box = DecodePath(d[2]);
  ASSERT_EQ(box.size(), 1u);
  ASSERT_EQ(box[0].size(), 5u);
  EXPECT_NEAR(box[0][2].x, 692.12, 0.05 + 1e-9);
  EXPECT_NEAR(box[0][2].y, 53.57, 0.05 + 1e-9);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
  // The text: ASCII references as characters, < > & still escaped, U+2212 as written.
  EXPECT_NE(svg.find(">a &#x3c;s&#x3e; &#x26; &#x2212;</tspan>"), std::string::npos) << svg;
  EXPECT_EQ(Attributes(svg, "text", "transform"), std::vector<std::string>{"matrix(1 0 0 -1 95.21 37.95)"});
  EXPECT_EQ(Attributes(svg, "text", "y"), std::vector<std::string>{"4.68"});
  EXPECT_TRUE(Attributes(svg, "text", "x").empty());
  EXPECT_NE(svg.find("style=\"font-family:sans-serif\""), std::string::npos);
  EXPECT_LT(svg.size(), std::string(kPlplotLike).size() / 2);
}

TEST(SvgCompact, UnreadableMarkupIsAnError) {
  for (const char* bad : {"", "<svg", "<svg a=1></svg>", "<svg><g></svg>", "<g></g>", "<svg><!DOCTYPE x></svg>",
                          "<svg><polyline fill=\"none\" points=\"1,2 3\"/></svg>",
                          "<svg><polyline fill=\"none\" points=\"1,2 nan,4\"/></svg>"})
    EXPECT_THROW(CompactSvg(bad), IoError) << bad;
}

// PLplot's own output, through RenderSvg: every drawn series survives as a path with the
// series' colour, and the page is a fraction of PLplot's (whose polylines are ~6 points
// of ~150 bytes each).
TEST(SvgCompact, PlplotFiguresKeepEverySeries) {
  Figure f;
  f.title = "sine";
  f.x_label = "time (s)";
  f.y_label = "value (N)";
  FigureSeries data{"data", SeriesStyle::kData, {}, {}}, fitted{"fitted", SeriesStyle::kFitted, {}, {}};
  for (int i = 0; i <= 2000; ++i) {
    data.x.push_back(i * 1e-3);
    data.y.push_back(std::sin(12.0 * i * 1e-3));
  }
  fitted.x = data.x;
  fitted.y = data.y;
  for (double& y : fitted.y) y *= 0.9;
  f.series = {data, fitted};
  const std::string svg = RenderSvg(f);
  const std::vector<std::string> strokes = Attributes(svg, "path", "stroke");
  EXPECT_NE(std::find(strokes.begin(), strokes.end(), "#000"), strokes.end());
  EXPECT_NE(std::find(strokes.begin(), strokes.end(), "#1F64B4"), strokes.end());
  EXPECT_EQ(svg.find("<polyline stroke-width=\"2.2\""), std::string::npos) << "merged into paths";
  EXPECT_LT(svg.size(), 20000u);
}

}  // namespace
}  // namespace cablefit
