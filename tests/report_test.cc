// The report's building blocks: SHA-256 digests (FIPS 180-2 appendix B test vectors),
// PLplot figures as inlinable SVG, and the HTML / Markdown / JSON renderings of a small
// constructed report (escaping, nulls for missing numbers, no script, atomic writing).
#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "reports/figures.h"
#include "reports/handbook_comparison.h"
#include "reports/report.h"
#include "reports/reynolds.h"
#include "src/collocation.h"
#include "src/error.h"
#include "src/sha256.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace report_test {

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Reference: FIPS 180-2, appendix B.1 and B.2 ("abc" and the 448-bit message), and the
// digest of the empty string.
TEST(Sha256Test, StandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// A file's digest is its contents' (a file larger than the 64 KiB read buffer).
TEST(Sha256Test, FileEqualsContents) {
  const auto path = std::filesystem::temp_directory_path() / ("cablefit_sha256_test_" + std::to_string(::getpid()) + ".bin");
  std::string contents;
  for (int i = 0; i < 200000; ++i) contents += static_cast<char>(i * 7919 % 251);
  std::ofstream(path, std::ios::binary) << contents;
  EXPECT_EQ(Sha256File(path.string()), Sha256Hex(contents));
  std::filesystem::remove(path);
  try {
    Sha256File(path.string());
    FAIL() << "no error for a missing file";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
  }
}

Figure SineFigure() {
  Figure f;
  f.title = "a <sine> & co";
  f.x_label = "time (s)";
  f.y_label = "value (N)";
  FigureSeries data{"data", SeriesStyle::kData, {}, {}}, model{"model", SeriesStyle::kFitted, {}, {}};
  for (int i = 0; i <= 100; ++i) {
    data.x.push_back(0.01 * i);
    data.y.push_back(std::sin(6.0 * 0.01 * i));
    model.x.push_back(0.01 * i);
    model.y.push_back(i == 50 ? NAN : 1.1 * std::sin(6.0 * 0.01 * i));  // a NaN breaks the line
  }
  f.series = {data, model};
  return f;
}

// A chain is compared with the chain's entries only, and a Cm on another area than the
// case's is converted so that the added mass Cm rho A stays: Lindahl's chain (d = 2.2 mm,
// the disc 3.801e-6 m^2, its steel 0.0818 / 7800 = 1.0487e-5 m^2) with its Cm on the disc
// reads OrcaFlex's 1.0 on the displaced area as 1.0 x 1.0487e-5 / 3.801e-6 = 2.759. A round
// cable sees the cylinder's entries, its Cm unconverted (its displaced area is the disc).
TEST(HandbookComparisonTest, ChainEntriesAndTheAddedMassArea) {
  Handbook handbook;
  auto entry = [](HandbookCoefficient c, const std::string& construction, double value, const std::string& area) {
    HandbookEntry e;
    e.coefficient = c;
    e.body = "cable";
    e.kind = "constant";
    e.name = construction + " " + area;
    e.citation = "test";
    e.value = value;
    e.construction = construction;
    e.added_mass_area = area;
    return e;
  };
  handbook.entries = {entry(HandbookCoefficient::kCm, "round", 1.0, "displaced"),
                      entry(HandbookCoefficient::kCm, "studless_chain", 1.0, "displaced"),
                      entry(HandbookCoefficient::kCm, "studless_chain", 3.8, "diameter"),
                      entry(HandbookCoefficient::kCn, "studless_chain", 2.4, "")};
  CableConventions chain;
  chain.construction = "studless_chain";
  chain.added_mass_area = "diameter";
  chain.diameter_m = 0.0022;
  chain.disc_area_m2 = std::numbers::pi * 0.0022 * 0.0022 / 4.0;
  chain.displaced_area_m2 = 0.0818 / 7800.0;
  const std::vector<HandbookComparison> cm = CompareWithHandbook(handbook, "Cm", {}, chain);
  ASSERT_EQ(cm.size(), 2u);
  EXPECT_NEAR(cm[0].value, 2.759, 5e-4);
  EXPECT_DOUBLE_EQ(cm[0].value, chain.displaced_area_m2 / chain.disc_area_m2);
  EXPECT_NE(cm[0].source.find("on the displaced area, times 2.76"), std::string::npos) << cm[0].source;
  EXPECT_DOUBLE_EQ(cm[1].value, 3.8);
  EXPECT_EQ(cm[1].source, "studless_chain diameter");
  EXPECT_EQ(CompareWithHandbook(handbook, "Cn", {}, chain).size(), 1u);
  CableConventions round;
  round.diameter_m = 0.004;
  round.disc_area_m2 = round.displaced_area_m2 = std::numbers::pi * 0.004 * 0.004 / 4.0;
  const std::vector<HandbookComparison> round_cm = CompareWithHandbook(handbook, "Cm", {}, round);
  ASSERT_EQ(round_cm.size(), 1u);
  EXPECT_DOUBLE_EQ(round_cm[0].value, 1.0);
  EXPECT_TRUE(CompareWithHandbook(handbook, "Cn", {}, round).empty());
  EXPECT_NE(DescribeConventions(chain).find("2.76 times smaller"), std::string::npos) << DescribeConventions(chain);
  EXPECT_NE(DescribeConventions(round).find("which is the displaced area"), std::string::npos);
}

// The SVG inlines: no XML prologue, scalable width, the drawn lines and the escaped title.
// The handbook beside a fitted coefficient (reports/handbook_comparison.h). References:
// a Ct given per diameter is cablefit's per-surface Ct times pi, so 0.03 per d is
// 0.03 / pi here, said in the source; a per-surface one is as given; a correlation is
// evaluated at the run's typical Reynolds number (Schiller-Naumann at Re = 1e4 is its
// Newton regime, 0.44), and without one it is listed as not evaluated; a time shift has
// no handbook value.
TEST(HandbookComparisonTest, CtConventionReynoldsAndUnknownNames) {
  Handbook handbook;
  auto entry = [](HandbookCoefficient c, const std::string& kind, double value, const std::string& convention) {
    HandbookEntry e;
    e.coefficient = c;
    e.kind = kind;
    e.name = kind + " " + convention;
    e.citation = "test";
    e.value = value;
    e.convention = convention;
    return e;
  };
  handbook.entries = {entry(HandbookCoefficient::kCt, "constant", 0.03, "diameter"),
                      entry(HandbookCoefficient::kCt, "constant", 0.01, "surface_area")};
  HandbookEntry sphere = entry(HandbookCoefficient::kCD, "correlation", 0.0, "");
  sphere.correlation = "schiller_naumann";
  sphere.re_min = 0.1;
  sphere.re_max = 2e5;
  handbook.entries.push_back(sphere);
  const std::vector<ReynoldsRange> reynolds = {{"sphere", 5e3, 1e4, 2e4}};
  const std::vector<HandbookComparison> ct = CompareWithHandbook(handbook, "Ct", reynolds, {});
  ASSERT_EQ(ct.size(), 2u);
  EXPECT_DOUBLE_EQ(ct[0].value, 0.03 / std::numbers::pi);
  EXPECT_NE(ct[0].source.find("divided by pi"), std::string::npos) << ct[0].source;
  EXPECT_DOUBLE_EQ(ct[1].value, 0.01);
  const std::vector<HandbookComparison> cd = CompareWithHandbook(handbook, "CD", reynolds, {});
  ASSERT_EQ(cd.size(), 1u);
  EXPECT_DOUBLE_EQ(cd[0].reynolds, 1e4);
  EXPECT_NEAR(cd[0].value, 0.44, 1e-12);
  const std::vector<HandbookComparison> no_flow = CompareWithHandbook(handbook, "CD", {}, {});
  ASSERT_EQ(no_flow.size(), 1u);
  EXPECT_TRUE(std::isnan(no_flow[0].value));
  EXPECT_NE(no_flow[0].note.find("not evaluated"), std::string::npos);
  EXPECT_TRUE(CompareWithHandbook(handbook, "shift:top", reynolds, {}).empty());
}

TEST(FigureTest, SvgIsInlinableAndDrawn) {
  const std::string svg = RenderSvg(SineFigure());
  EXPECT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  EXPECT_EQ(svg.find("<?xml"), std::string::npos);
  EXPECT_NE(svg.find("width=\"100%\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox"), std::string::npos);
  EXPECT_EQ(svg.substr(0, svg.find('>')).find("height="), std::string::npos) << "the viewBox sets the height";
  size_t lines = 0;  // subpaths: CompactSvg joins a style's polylines into one path
  for (size_t at = svg.find("<path "); at != std::string::npos; at = svg.find("<path ", at + 1))
    for (size_t m = svg.find('M', svg.find(" d=\"", at)); m < svg.find("/>", at); m = svg.find('M', m + 1)) ++lines;
  EXPECT_GT(lines, 10u);  // axes, ticks, three data runs, the legend's samples
  // The title "a <sine> & co" is there, its '<' escaped ("&#x3c;" as PLplot writes it), never raw.
  EXPECT_NE(svg.find("a &#x3c;sine&#x3e; &#x26; co"), std::string::npos) << "the title";
  EXPECT_NE(svg.find("&#x3c;"), std::string::npos);
  EXPECT_EQ(svg.find("<sine>"), std::string::npos);
}

// PLplot reads '#' as an escape (#u: superscript): a label's '#' must come out literally.
// The legend goes to the corner with the fewest points under it: a rising ramp fills the
// bottom left and top right, a falling one the top left and bottom right (reference: where
// the points are, by construction).
TEST(FigureTest, LegendAvoidsTheCurves) {
  auto ramp = [](double slope) {
    Figure f;
    FigureSeries data{"data", SeriesStyle::kData, {}, {}}, model{"model", SeriesStyle::kFitted, {}, {}};
    for (int i = 0; i <= 200; ++i) {
      data.x.push_back(i);
      data.y.push_back(slope * i);
    }
    model = data;
    model.label = "model";
    f.series = {data, model};
    return f;
  };
  EXPECT_EQ(BestLegendCorner(ramp(1.0)), LegendCorner::kTopLeft);
  EXPECT_EQ(BestLegendCorner(ramp(-1.0)), LegendCorner::kTopRight);
  Figure top_heavy = ramp(0.0);  // a flat line in the middle: every corner is free
  EXPECT_EQ(BestLegendCorner(top_heavy), LegendCorner::kTopRight);
}

TEST(FigureTest, HashInALabelIsLiteral) {
  Figure f = SineFigure();
  f.title = "load #2";
  const std::string svg = RenderSvg(f);
  EXPECT_NE(svg.find("load #2"), std::string::npos) << "'#2' drawn as text";
}

// A sparse series with markers and a +-sigma band (reports/figures.h): the band is a grey
// filled shape behind the lines, each of the 40 points gets a marker (an octagon, a
// subpath of its own in the series' black at width 1), and the legend names the band.
// Reference: the same figure without markers and band has neither.
TEST(FigureTest, SparseDataGetMarkersAndABand) {
  auto figure = [](bool sparse) {
    Figure f;
    f.x_label = "time (s)";
    f.y_label = "value (N)";
    FigureSeries data{"data", SeriesStyle::kData, {}, {}};
    for (int i = 0; i < 40; ++i) {
      data.x.push_back(0.1 * i);
      data.y.push_back(std::sin(0.5 * i));
    }
    if (sparse) {
      data.markers = true;
      data.band = 0.2;
      data.band_label = "data ± sigma";
    }
    f.series = {data};
    return RenderSvg(f);
  };
  auto black_subpaths = [](const std::string& svg) {
    size_t n = 0;
    for (size_t at = svg.find("<path stroke-width=\"1\" stroke=\"#000\""); at != std::string::npos;
         at = svg.find("<path stroke-width=\"1\" stroke=\"#000\"", at + 1))
      for (size_t m = svg.find('M', at); m < svg.find("/>", at); m = svg.find('M', m + 1)) ++n;
    return n;
  };
  const std::string plain = figure(false), sparse = figure(true);
  EXPECT_EQ(plain.find("fill=\"#D7D7D7\""), std::string::npos);
  EXPECT_NE(sparse.find("fill=\"#D7D7D7\""), std::string::npos) << "the band";
  EXPECT_GE(black_subpaths(sparse), black_subpaths(plain) + 40) << "a marker at each point";
  EXPECT_NE(sparse.find("data &#xb1; sigma"), std::string::npos) << "the band's legend entry";
}

TEST(FigureTest, BadFiguresAreErrors) {
  Figure empty;
  empty.title = "empty";
  empty.series.push_back({"nothing", SeriesStyle::kData, {0.0, 1.0}, {NAN, NAN}});
  EXPECT_THROW(RenderSvg(empty), InputError);
  Figure mismatched = SineFigure();
  mismatched.series[0].y.pop_back();
  EXPECT_THROW(RenderSvg(mismatched), InputError);
  // A constant signal still gets a valid window (PLplot would end the process otherwise).
  Figure flat;
  flat.series.push_back({"flat", SeriesStyle::kData, {0.0, 1.0}, {2.0, 2.0}});
  EXPECT_NE(RenderSvg(flat).find("<svg"), std::string::npos);
}

// Weighted quantiles. Reference: the definition in reynolds.h worked by hand: equal
// weights on {1, 2, 3} give the median 2; weights {1, 1, 2} put the midpoints of the sorted
// values' weight intervals at 1/8, 3/8, 3/4, so q = 1/2 lies a third of the way from 2 to
// 3. Exact to round-off.
TEST(ReynoldsTest, WeightedPercentile) {
  EXPECT_DOUBLE_EQ(WeightedPercentile({{3, 1}, {1, 1}, {2, 1}}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(WeightedPercentile({{1, 1}, {2, 1}, {3, 2}}, 0.5), 2.0 + 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(WeightedPercentile({{1, 1}, {2, 1}, {3, 2}}, 0.0), 1.0);
  EXPECT_TRUE(std::isnan(WeightedPercentile({}, 0.5)));
  EXPECT_TRUE(std::isnan(WeightedPercentile({{1, 0}}, 0.5)));
}

// A constructed run: a straight horizontal cable (d = 1.5 mm, 5 nodes over 1 m at y = -1)
// and its sphere (D = 50.8 mm) sinking together. Reference: Re = u d / nu by hand, nu =
// 1e-6: at 0.2 m/s the cable's normal Re is 300 at every node and the sphere's 10160, so
// every percentile is that (to round-off, 1e-12). With a current equal to the motion the
// relative flow vanishes: no Reynolds number (NaN), not zero. And a run that is fast for
// one sample and slow for nine has its drag-weighted median near the fast value, where an
// unweighted median would sit at the slow one.
TEST(ReynoldsTest, ConstructedRunsByHand) {
  const int nodes = 5;
  auto run = [&](const std::vector<double>& speeds, double current_y) {
    SimulationResult sim;
    sim.spec.cable.diameter_m = 0.0015;
    sim.spec.sphere.diameter_m = 0.0508;
    sim.spec.water.current_m_s = {0.0, current_y};
    const int samples = static_cast<int>(speeds.size());
    sim.node_weight = MakeLglCollocation(nodes).weight;  // one element of degree 4
    sim.node_x_m.resize(samples, nodes);
    sim.node_y_m = Eigen::MatrixXd::Constant(samples, nodes, -1.0);
    sim.node_vx_m_s = Eigen::MatrixXd::Zero(samples, nodes);
    sim.node_vy_m_s.resize(samples, nodes);
    for (int k = 0; k < samples; ++k) {
      sim.time_s.push_back(0.1 * k);
      sim.unstretched_length_m.push_back(1.0);
      sim.sphere_vx_m_s.push_back(0.0);
      sim.sphere_vy_m_s.push_back(-speeds[k]);
      for (int j = 0; j < nodes; ++j) {
        sim.node_x_m(k, j) = 0.25 * j;
        sim.node_vy_m_s(k, j) = -speeds[k];
      }
    }
    return ReynoldsNumbers(sim, 1e-6);
  };
  const std::vector<ReynoldsRange> uniform = run({0.2, 0.2, 0.2}, 0.0);
  ASSERT_EQ(uniform.size(), 2u);
  EXPECT_EQ(uniform[0].what, "sphere");
  EXPECT_EQ(uniform[1].what, "cable normal");
  for (double v : {uniform[0].low, uniform[0].typical, uniform[0].high}) EXPECT_NEAR(v, 10160.0, 1e-8);
  for (double v : {uniform[1].low, uniform[1].typical, uniform[1].high}) EXPECT_NEAR(v, 300.0, 1e-9);
  const std::vector<ReynoldsRange> carried = run({0.2, 0.2}, -0.2);
  EXPECT_TRUE(std::isnan(carried[0].typical));
  EXPECT_TRUE(std::isnan(carried[1].typical));
  std::vector<double> tail(9, 0.02);
  tail.push_back(0.2);
  const std::vector<ReynoldsRange> weighted = run(tail, 0.0);
  EXPECT_GT(weighted[1].typical, 0.9 * 300.0);
  EXPECT_GT(weighted[0].typical, 0.9 * 10160.0);
}

Report SmallReport() {
  Report r;
  r.title = "test <report>";
  r.created_utc = "2026-12-13T00:00:00Z";
  r.cablefit_version = "0";
  r.git_commit = "abc";
  r.command_line = "cablefit report x";
  r.kinematic_viscosity_m2_s = 1e-6;
  r.water_temperature_C = 20;
  FitReport f;
  f.title = "one";
  f.fit_dir = "fit";
  f.converged = false;
  f.iterations = 3;
  f.final_cost = NAN;
  f.warnings = {"Ct is not identifiable & fixed"};
  f.correlation_names = {"EA", "CD"};
  f.correlation = {{1.0, 0.97}, {0.97, 1.0}};
  CoefficientRow c;
  c.name = "CD [sphere]";
  c.coefficient = "CD";
  c.unit = "1";
  c.free = true;
  c.value = 0.45;
  c.std_error = NAN;
  c.ci95_low = c.ci95_high = NAN;
  c.handbook.push_back({"Clift-Gauvin", "Clift & Gauvin (1971)", 2.5e4, 0.467, 0.467, 0.467, false, ""});
  f.coefficients.push_back(c);
  ExperimentReport e;
  e.name = "exp";
  HistoryReport h;
  h.label = "top tension";
  h.quantity = "top_tension";
  h.unit = "N";
  h.comparison_svg = RenderSvg(SineFigure());
  h.residual_svg = RenderSvg(SineFigure());
  h.fitted.lag_s = -0.1;
  h.handbook.lag_s = NAN;
  e.histories.push_back(h);
  e.files.push_back({"data", "d.csv", std::string(64, 'a')});
  f.experiments.push_back(e);
  r.fits.push_back(f);
  return r;
}

// Several SVGs in one page: each one's ids (PLplot numbers its clip paths from 0 in every
// file; CompactSvg removes those that clip to the page, not others) and their references
// carry the figure's prefix, so no id repeats in the HTML.
TEST(FigureTest, InlineSvgsKeepTheirIdsUnique) {
  const std::string svg =
      "<svg viewBox=\"0 0 10 10\"><clipPath id=\"text-clipping0\"><polygon points=\"1,1 1,2 2,2\"/></clipPath>"
      "<g clip-path=\"url(#text-clipping0)\"><use href=\"#text-clipping0\"/></g></svg>";
  const std::string a = SvgWithUniqueIds(svg, "figure1"), b = SvgWithUniqueIds(svg, "figure2");
  EXPECT_EQ(a.find(" id=\"text-clipping0\""), std::string::npos);
  EXPECT_NE(a.find(" id=\"figure1-text-clipping0\""), std::string::npos);
  EXPECT_EQ(a.find("url(#text-clipping0)"), std::string::npos);
  EXPECT_NE(a.find("href=\"#figure1-text-clipping0\""), std::string::npos);
  EXPECT_NE(b.find("url(#figure2-text-clipping0)"), std::string::npos);
  const std::string html = ReportHtml(SmallReport());  // two figures of one history
  std::map<std::string, int> ids;
  for (size_t at = html.find(" id=\""); at != std::string::npos; at = html.find(" id=\"", at + 1))
    ++ids[html.substr(at + 5, html.find('"', at + 5) - at - 5)];
  for (const auto& [id, count] : ids) EXPECT_EQ(count, 1) << id;
}

// A long series is drawn at the figure's resolution (each of 1440 slices by its first,
// lowest, highest and last point): 150 000 points cost about what 6000 do, and a
// one-sample spike still moves the drawing (reference: the same figure without it).
TEST(FigureTest, LongSeriesAreDrawnAtScreenResolution) {
  auto figure = [](int n, bool spike) {
    Figure f;
    f.x_label = "time (s)";
    f.y_label = "value (N)";
    FigureSeries data{"data", SeriesStyle::kData, {}, {}};
    for (int i = 0; i < n; ++i) {
      data.x.push_back(15.0 * i / n);
      data.y.push_back(std::sin(20.0 * i / n) + (spike && i == n / 3 ? 0.5 : 0.0) + 0.01 * std::sin(1.3 * i));
    }
    // A line across the whole range fixes the axes: the spike moves only the data's line.
    f.series = {data, FigureSeries{"", SeriesStyle::kZero, {0.0, 15.0}, {-2.0, 2.0}}};
    return f;
  };
  const size_t small = RenderSvg(figure(6000, false)).size(), large = RenderSvg(figure(150000, false)).size();
  EXPECT_LT(large, 1.5 * small) << small << " " << large;
  EXPECT_NE(RenderSvg(figure(150000, true)), RenderSvg(figure(150000, false)));
  // A smooth curve (no ripple) keeps only the points a line needs to stay within 0.2 pt:
  // far fewer than the rippled one's.
  Figure smooth = figure(150000, false);
  for (size_t i = 0; i < smooth.series[0].y.size(); ++i) smooth.series[0].y[i] = std::sin(20.0 * i / 150000.0);
  const size_t smooth_size = RenderSvg(smooth).size();
  EXPECT_LT(smooth_size, 0.5 * large) << smooth_size << " " << large;
}

TEST(ReportTest, HtmlIsSelfContainedAndEscaped) {
  const std::string html = ReportHtml(SmallReport());
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"));  // only SVG namespaces
  EXPECT_NE(html.find("test &lt;report&gt;"), std::string::npos);
  EXPECT_NE(html.find("Ct is not identifiable &amp; fixed"), std::string::npos);
  EXPECT_NE(html.find("did not converge"), std::string::npos);
  EXPECT_NE(html.find("class=\"bad\">0.97"), std::string::npos) << "|correlation| > 0.95 is flagged";
  size_t figures = 0;
  for (size_t at = html.find("<figure>"); at != std::string::npos; at = html.find("<figure>", at + 1)) ++figures;
  EXPECT_EQ(figures, 2u);
}

// The overview opens the page (before the first fit's section) in HTML and Markdown, with
// each history's verdict and reason, and metrics.json carries the verdicts and the
// tolerance. Reference: the verdicts set here, rendered as given.
TEST(ReportTest, OverviewOpensThePageWithTheVerdicts) {
  Report r = SmallReport();
  r.tolerance = 0.02;
  HistoryReport& h = r.fits[0].experiments[0].histories[0];
  h.sigma = 0.1;
  h.fitted.signal_to_noise = 1.5;  // below kLowSignalToNoise
  h.fitted.measured_settling_noise_limited = true;
  VerdictInputs in;
  in.rms_at_samples = 0.3;
  in.amplitude_reference = 10.0;
  in.reference_name = "steady tension 10 N";
  in.sigma = 0.1;
  in.samples = 1000;
  h.fitted_verdict_inputs = h.handbook_verdict_inputs = in;
  h.fitted_verdict = JudgeHistory(in, r.tolerance);
  h.handbook_verdict = JudgeHistory(in, 0.5);
  ASSERT_EQ(h.fitted_verdict.kind, VerdictKind::kOutside);  // e 3%, b 2.83% +- little: outside 2%
  const std::string html = ReportHtml(r), md = ReportMarkdown(r);
  const size_t overview = html.find("<h2 id=\"overview\">Overview</h2>");
  ASSERT_NE(overview, std::string::npos);
  EXPECT_LT(overview, html.find("<h2 id=\"fit0\">"));
  EXPECT_NE(html.find("Of 1 history, the fitted (or, in a prediction, the predicted) model is within the tolerance "
                      "of 2% on 0 and outside it on 1"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=\"l bad\">outside</td><td class=\"l ok\">within</td>"), std::string::npos);
  EXPECT_NE(html.find("of the steady tension 10 N"), std::string::npos) << "the reason names the reference";
  EXPECT_NE(html.find("The data's signal is near its noise"), std::string::npos)
      << "a low signal-to-noise ratio is called out";
  EXPECT_NE(html.find("(band set by the noise, 2 sigma: when the noise last crossed it)"), std::string::npos)
      << "a settling time that the noise set says so";
  EXPECT_NE(md.find("(band set by the noise, 2 sigma: when the noise last crossed it) |"), std::string::npos);
  EXPECT_LT(md.find("## Overview"), md.find("## one"));
  EXPECT_NE(md.find("| outside | within |"), std::string::npos) << md;
  const nlohmann::json j = nlohmann::json::parse(ReportJson(r));
  EXPECT_EQ(j["tolerance"], 0.02);
  const nlohmann::json& verdict = j["fits"][0]["experiments"][0]["histories"][0]["fitted_verdict"];
  EXPECT_EQ(verdict["verdict"], "outside");
  EXPECT_NEAR(verdict["error"].get<double>(), 0.03, 1e-15);
  EXPECT_EQ(j["fits"][0]["experiments"][0]["histories"][0]["fitted"]["signal_to_noise"], 1.5);
}

TEST(ReportTest, JsonHasNullsForMissingNumbers) {
  const nlohmann::json j = nlohmann::json::parse(ReportJson(SmallReport()));
  EXPECT_EQ(j["format"], "cablefit-metrics");
  EXPECT_TRUE(j["fits"][0]["final_cost"].is_null());
  EXPECT_TRUE(j["fits"][0]["coefficients"][0]["std_error"].is_null());
  EXPECT_TRUE(j["fits"][0]["experiments"][0]["histories"][0]["handbook"]["lag_s"].is_null());
  EXPECT_DOUBLE_EQ(j["fits"][0]["experiments"][0]["histories"][0]["fitted"]["lag_s"].get<double>(), -0.1);
}

TEST(ReportTest, WritesThreeFiles) {
  const auto dir = std::filesystem::temp_directory_path() / ("cablefit_report_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  WriteReport(dir.string(), SmallReport());
  for (const char* name : {"index.html", "report.md", "metrics.json"})
    EXPECT_FALSE(ReadFile(dir / name).empty()) << name;
  // A dimensionless coefficient is named without a unit: "(1)" reads as a footnote.
  EXPECT_NE(ReadFile(dir / "report.md").find("| CD [sphere] |"), std::string::npos);
  for (const char* name : {"index.html", "report.md"})
    EXPECT_EQ(ReadFile(dir / name).find("(1)"), std::string::npos) << name;
  std::filesystem::remove_all(dir);
}

// A coefficient whose fit allowed for autocorrelated residuals: every table shows the
// wider, honest error (marked *) and names the independent-noise one below it; metrics.json
// carries both (reference: the values put in).
TEST(ReportTest, TablesShowTheErrorsThatAllowForAutocorrelation) {
  Report r = SmallReport();
  CoefficientRow c;
  c.name = "Cn [chain]";
  c.coefficient = "Cn";
  c.unit = "1";
  c.free = true;
  c.value = 2.25;
  c.std_error = 0.0042;
  c.ci95_low = 2.242;
  c.ci95_high = 2.258;
  c.std_error_autocorrelated = 0.15;
  c.ci95_autocorrelated_low = 1.95;
  c.ci95_autocorrelated_high = 2.55;
  r.fits[0].coefficients.push_back(c);
  const std::string md = ReportMarkdown(r), html = ReportHtml(r);
  for (const std::string& text : {md, html}) {
    EXPECT_NE(text.find("0.15*"), std::string::npos) << text;
    EXPECT_NE(text.find("[1.95, 2.55]*"), std::string::npos);
    EXPECT_NE(text.find("assuming independent noise instead: Cn 0.0042 [2.242, 2.258]."), std::string::npos);
  }
  EXPECT_EQ(md.find("| 0.0042 |"), std::string::npos) << "the narrow error is not the table's";
  const nlohmann::json j = nlohmann::json::parse(ReportJson(r));
  const nlohmann::json& row = j["fits"][0]["coefficients"][1];
  EXPECT_DOUBLE_EQ(row["std_error"].get<double>(), 0.0042);
  EXPECT_DOUBLE_EQ(row["std_error_autocorrelated"].get<double>(), 0.15);
  EXPECT_DOUBLE_EQ(row["ci95_autocorrelated"][1].get<double>(), 2.55);
  EXPECT_TRUE(j["fits"][0]["coefficients"][0]["std_error_autocorrelated"].is_null());
  // Without autocorrelated errors there is no note.
  EXPECT_EQ(ReportMarkdown(SmallReport()).find("assuming independent noise"), std::string::npos);
}

// A periodic history's cycles in all three renderings: JSON as given, a table row in the
// HTML and the Markdown with handbook / fitted in each cell.
TEST(ReportTest, CyclesAreRenderedInAllThree) {
  Report r = SmallReport();
  HistoryReport& h = r.fits[0].experiments[0].histories[0];
  CycleErrors c;
  c.maximum = true;
  c.t_start = 1.5;
  c.t_end = 5.0;
  c.measured_time_s = 3.25;
  c.measured = 51.5;
  c.computed_time_s = 3.2;
  c.computed = 52.0;
  c.error = 0.5;
  c.error_pct = 0.98;
  c.time_error_s = -0.05;
  c.rms_error = 1.25;
  h.fitted.cycles = {c};
  c.error_pct = -1.43;
  h.handbook.cycles = {c};
  const nlohmann::json j = nlohmann::json::parse(ReportJson(r));
  const nlohmann::json& cycle = j["fits"][0]["experiments"][0]["histories"][0]["fitted"]["cycles"][0];
  EXPECT_EQ(cycle["kind"], "maximum");
  EXPECT_DOUBLE_EQ(cycle["error_pct"].get<double>(), 0.98);
  EXPECT_DOUBLE_EQ(cycle["window_s"][1].get<double>(), 5.0);
  EXPECT_TRUE(j["fits"][0]["experiments"][0]["histories"][0]["handbook"]["cycles"].is_array());
  EXPECT_NE(ReportHtml(r).find("<td>-1.43 / 0.98</td>"), std::string::npos);
  EXPECT_NE(ReportMarkdown(r).find("| maximum 1 | 1.5 - 5 | 51.5 | -1.43 / 0.98 |"), std::string::npos)
      << ReportMarkdown(r);
}

}  // namespace report_test
}  // namespace cablefit
