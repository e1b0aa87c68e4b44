// write_report on a hand-built VerificationResult (verify/report_fixture.hpp): the three files
// exist and parse, the settling-time map has one cell per grid point, every condition id is in
// both human-readable files, the HTML is self-contained and escaped, the SVGs are whole, slices
// for n > 2, and a gnuplot failure names the script and writes nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "uchosma/report/gnuplot.hpp"
#include "uchosma_verify/report_writer.hpp"
#include "verify/report_fixture.hpp"

namespace uchosma::verifier {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = hay.find(needle); pos != std::string::npos; pos = hay.find(needle, pos + 1)) ++n;
  return n;
}

std::vector<fs::path> files_with(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Cells {
  std::vector<std::vector<double>> xy;
  std::vector<std::string> status;
};

// The rows of a heatmap .dat file: x y half_x half_y settling_time status.
Cells read_cells(const fs::path& p) {
  Cells c;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double x = 0, y = 0, hx = 0, hy = 0;
    std::string t, status;
    ls >> x >> y >> hx >> hy >> t >> status;
    EXPECT_TRUE(ls) << "malformed row in " << p << ": " << line;
    c.xy.push_back({x, y});
    c.status.push_back(status);
  }
  return c;
}

// "e3 = 1" as the heatmap data header names a fixed coordinate.
std::string fmt_fixed(std::size_t i, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "e%zu = %.4g", i + 1, v);
  return buf;
}

class ReportTest : public ::testing::Test {
 protected:
  void write(const std::string& name, const VerificationResult& r) {
    dir_ = fixture::report_dir(name);
    files_ = write_report(fixture::problem(), r, dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (std::getenv("UCHOSMA_REPORT_OUT") == nullptr && !dir_.empty()) fs::remove_all(dir_, ec);
  }
  fs::path dir_;
  ReportFiles files_;
};

TEST_F(ReportTest, WritesThreeFilesThatParse) {
  const VerificationResult r = fixture::result();
  write("files", r);
  EXPECT_EQ(files_.json, dir_ / "report.json");
  EXPECT_EQ(files_.markdown, dir_ / "report.md");
  EXPECT_EQ(files_.html, dir_ / "report.html");
  ASSERT_TRUE(fs::exists(files_.json));
  ASSERT_TRUE(fs::exists(files_.markdown));
  ASSERT_TRUE(fs::exists(files_.html));

  const nlohmann::json j = nlohmann::json::parse(slurp(files_.json));
  EXPECT_EQ(j, nlohmann::json::parse(to_json(r).dump()));  // report.json is to_json(result)
  EXPECT_EQ(j.at("verdict"), "violated");
  EXPECT_EQ(j.at("lemma1_test").at("verdict"), "violated");

  const std::string md = slurp(files_.markdown);
  EXPECT_EQ(md.rfind("# Verification report: fixture", 0), 0u);
  EXPECT_NE(md.find("Verdict: violated"), std::string::npos);
  for (const auto& reason : r.reasons) EXPECT_NE(md.find(reason.substr(0, 10)), std::string::npos) << reason;
  // Every plot is referenced from the Markdown as a separate file that exists.
  for (const auto& svg : files_with(dir_, ".svg"))
    EXPECT_NE(md.find("](" + svg.filename().string() + ")"), std::string::npos) << svg;

  const std::string html = slurp(files_.html);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_NE(html.find("<p class=\"verdict verdict-violated\">Verdict: violated</p>"), std::string::npos);
  // The Lemma 1 witness and the worst case are in the text.
  EXPECT_NE(html.find("δ = Δ·sign(Ξ)"), std::string::npos);
  EXPECT_NE(html.find("[1e+06, -1e+06]"), std::string::npos);
  EXPECT_NE(html.find("not settled (not_settled)"), std::string::npos);
  EXPECT_NE(html.find("T_max does not scale like a time"), std::string::npos);
}

TEST_F(ReportTest, HeatmapHasOneCellPerGridPoint) {
  const VerificationResult r = fixture::result({3, 4});
  write("heatmap", r);
  const auto dats = files_with(dir_, ".dat");
  ASSERT_TRUE(std::count(dats.begin(), dats.end(), dir_ / "heatmap_e1_e2.dat")) << "no heatmap_e1_e2.dat";
  const Cells c = read_cells(dir_ / "heatmap_e1_e2.dat");
  ASSERT_EQ(c.xy.size(), 12u);
  std::set<double> xs, ys;
  std::set<std::vector<double>> cells;
  for (const auto& p : c.xy) {
    xs.insert(p[0]);
    ys.insert(p[1]);
    cells.insert(p);
  }
  EXPECT_EQ(xs.size(), 3u);
  EXPECT_EQ(ys.size(), 4u);
  EXPECT_EQ(cells.size(), 12u);  // every grid point exactly once
  for (const auto& g : r.worst_case.grid) EXPECT_TRUE(cells.count(g.ic)) << g.ic[0] << "," << g.ic[1];
  EXPECT_EQ(std::count(c.status.begin(), c.status.end(), "settled"), 10);
  EXPECT_EQ(std::count(c.status.begin(), c.status.end(), "not_settled"), 1);
  EXPECT_EQ(std::count(c.status.begin(), c.status.end(), "diverged"), 1);
  const std::string svg = slurp(dir_ / "heatmap_e1_e2.svg");
  EXPECT_NE(svg.find("not settled"), std::string::npos);  // the unsettled cells have their own key entry
}

TEST_F(ReportTest, EveryConditionIdIsInMarkdownAndHtml) {
  const VerificationResult r = fixture::result();
  write("ids", r);
  const std::string md = slurp(files_.markdown), html = slurp(files_.html);
  int ids = 0;
  for (const auto& loop : r.conditions.loops) {
    ASSERT_TRUE(loop.report.has_value());
    for (const auto& c : loop.report->conditions) {
      ++ids;
      EXPECT_NE(md.find("`" + c.id + "`"), std::string::npos) << c.id;
      EXPECT_NE(html.find("<code>" + c.id + "</code>"), std::string::npos) << c.id;
    }
    EXPECT_NE(md.find("Loop " + loop.loop), std::string::npos);
    EXPECT_NE(html.find("Loop " + loop.loop), std::string::npos);
  }
  EXPECT_EQ(ids, 9);
}

TEST_F(ReportTest, HtmlIsSelfContainedAndEscaped) {
  write("selfcontained", fixture::result());
  const std::string html = slurp(files_.html);
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // Every reference is local to the page (#id).
  for (const std::string attr : {"href='", "href=\""}) {
    for (std::size_t pos = html.find(attr); pos != std::string::npos; pos = html.find(attr, pos + 1))
      EXPECT_EQ(html[pos + attr.size()], '#') << html.substr(pos, 40);
  }
  // The condition text with markup in it is shown, not interpreted (in the Markdown too).
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"), std::string::npos);
  const std::string md = slurp(files_.markdown);
  EXPECT_NE(md.find("\\<script>alert(1)\\</script> & co"), std::string::npos);
  EXPECT_EQ(count(md, "<script>"), count(md, "\\<script>"));
  EXPECT_NE(md.find("| `sta_gain_1` | NO |"), std::string::npos);  // ids unescaped in code spans
  // One inline <svg> per plot file, and the plots' ids are made unique per figure.
  const auto svgs = files_with(dir_, ".svg");
  EXPECT_EQ(svgs.size(), 3u);  // heatmap, T(R), worst trajectory
  EXPECT_EQ(count(html, "<svg"), svgs.size());
  EXPECT_EQ(count(html, "id='f1_gpPt0'"), 1u);
  EXPECT_EQ(count(html, "id='f2_gpPt0'"), 1u);
  EXPECT_EQ(count(html, "id='gpPt0'"), 0u);
}

TEST_F(ReportTest, SvgFilesAreWholeDocuments) {
  write("svg", fixture::result());
  const auto svgs = files_with(dir_, ".svg");
  ASSERT_FALSE(svgs.empty());
  for (const auto& p : svgs) {
    std::string s = slurp(p);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    const std::size_t start = s.find("<svg");
    ASSERT_NE(start, std::string::npos) << p;
    // Only the XML prologue may come before <svg.
    const std::string before = s.substr(0, start);
    EXPECT_TRUE(before.empty() || before.rfind("<?xml", 0) == 0) << p;
    EXPECT_GE(s.size(), 6u);
    EXPECT_EQ(s.substr(s.size() - 6), "</svg>") << p;
    EXPECT_EQ(count(s, "<svg"), 1u) << p;
  }
}

TEST_F(ReportTest, ThreeCoordinatesGiveOneSlicePerPairThroughTheWorstCell) {
  const VerificationResult r = fixture::result({2, 3, 2});
  write("slices", r);
  const auto& worst = r.worst_case.worst.ic;  // the largest corner (1 of 2, 2 of 3, 1 of 2)
  struct Slice {
    const char* file;
    std::size_t cells, fixed;
  };
  for (const Slice s : {Slice{"heatmap_e1_e2.dat", 6, 2}, Slice{"heatmap_e1_e3.dat", 4, 1},
                        Slice{"heatmap_e2_e3.dat", 6, 0}}) {
    ASSERT_TRUE(fs::exists(dir_ / s.file)) << s.file;
    EXPECT_EQ(read_cells(dir_ / s.file).xy.size(), s.cells) << s.file;
    // The header names the fixed coordinate at the worst case's value.
    const std::string head = slurp(dir_ / s.file).substr(0, 200);
    EXPECT_NE(head.find(fmt_fixed(s.fixed, worst[s.fixed])), std::string::npos) << head;
  }
  EXPECT_EQ(files_with(dir_, ".svg").size(), 3u + 2u);
}

TEST_F(ReportTest, NoGridAndNoUniformityStillGiveAReport) {
  VerificationResult r = fixture::result();
  r.worst_case.grid_shape.clear();
  r.worst_case.grid.clear();
  r.uniformity.reset();
  write("nogrid", r);
  EXPECT_TRUE(files_with(dir_, ".dat") == std::vector<fs::path>{dir_ / "worst_trajectory.dat"});
  const std::string md = slurp(files_.markdown);
  EXPECT_NE(md.find("no initial-condition grid"), std::string::npos);
  EXPECT_NE(md.find("The uniformity study was not run."), std::string::npos);
  EXPECT_EQ(count(slurp(files_.html), "<svg"), 1u);
}

// The gap to any controller: its own section with u_max's source, both bounds and the worst
// case's own time; a bound not computed says why; no section when the stage did not run.
TEST_F(ReportTest, TheGapToAnyControllerHasItsSection) {
  VerificationResult r = fixture::result();
  write("nogap", r);
  EXPECT_EQ(slurp(files_.markdown).find("The gap to any controller"), std::string::npos);
  MinimumTimeGap g;
  g.computed = true;
  g.u_max = 12.5;
  g.u_max_source = "the gains' peak |u|";
  g.rate_bounds = {13.0};
  g.rate_sources = {"state-independent"};
  g.methods = {"closed form"};
  g.worst_ic = r.worst_case.worst.ic;
  g.at_worst_ic = 0.4321;
  g.hardest_ic = {2.0, 3.0};
  g.over_scenario = 0.5432;
  r.minimum_time = g;
  write("gap", r);
  const std::string md = slurp(files_.markdown), html = slurp(files_.html);
  EXPECT_NE(md.find("## The gap to any controller"), std::string::npos);
  EXPECT_NE(md.find("| u_max (the gains' peak \\|u\\|) | 12.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("≥ 0.4321 s"), std::string::npos);
  EXPECT_NE(md.find("≥ 0.5432 s"), std::string::npos);
  EXPECT_NE(html.find("<h2>The gap to any controller</h2>"), std::string::npos);
  EXPECT_NE(html.find("no controller whose input stays within what these gains used settles faster"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(files_.json));
  EXPECT_EQ(j.at("minimum_time").at("u_max_source"), "the gains' peak |u|");
  EXPECT_EQ(j.at("minimum_time").at("at_worst_ic"), 0.4321);

  MinimumTimeGap none;
  none.why = "plant 'x' states no bound";
  none.u_max_source = "tuning.u_max";
  r.minimum_time = none;
  write("gap_none", r);
  EXPECT_NE(slurp(files_.markdown).find("Not computed: plant 'x' states no bound."), std::string::npos);
}

TEST_F(ReportTest, GnuplotFailureNamesTheScriptAndWritesNothing) {
  ASSERT_EQ(::setenv("UCHOSMA_GNUPLOT", "false", 1), 0);
  dir_ = fs::temp_directory_path() / ("uchosma-report-fail-" + std::to_string(::getpid()));
  fs::remove_all(dir_);
  std::string what;
  try {
    write_report(fixture::problem(), fixture::result(), dir_);
  } catch (const GnuplotError& e) {
    what = e.what();
  }
  ::unsetenv("UCHOSMA_GNUPLOT");
  EXPECT_NE(what.find("heatmap_e1_e2.gp"), std::string::npos) << what;
  EXPECT_NE(what.find("exit status 1"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir_ / "report.json"));
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));
  // The failed script's folder is kept for inspection: remove it.
  const std::size_t at = what.find("/uchosma-gnuplot-");
  if (at != std::string::npos) {
    const std::size_t start = what.rfind(' ', at) + 1;
    fs::remove_all(fs::path(what.substr(start, what.find("heatmap_e1_e2.gp") - start)));
  }
}

}  // namespace
}  // namespace uchosma::verifier
