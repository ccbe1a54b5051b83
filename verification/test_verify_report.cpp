// The report writers and the reader of the printed-equation records (verification/lib):
// report.md and report.html carry the verdicts, the metadata, the printed-equation table
// (own rows and records of other suites) and the figures (inline SVG in the HTML).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "coop/verification/check.hpp"
#include "coop/verification/report.hpp"

using namespace coop::verification;
namespace fs = std::filesystem;

namespace {

fs::path freshDirectory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("coop-verify-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool gnuplotAvailable() {
  return std::system("gnuplot --version > /dev/null 2>&1") == 0;
}

VerificationRun sampleRun() {
  VerificationRun run;
  CheckContext context;
  context.seed = 7;
  run.metadata = collectRunMetadata(context, "coop verify --seed 7");
  CheckResult good;
  good.name = "good_check";
  good.title = "a check that passes";
  good.compared = "a with b";
  good.metric = "relative error";
  good.tolerance = 1e-9;
  good.worst_error = 1e-12;
  good.samples = 10;
  good.judge();
  good.addRow("extra quantity", "42 W");
  Figure f;
  f.id = "trace";
  f.title = "a trace";
  f.x_label = "t [s]";
  f.y_label = "e";
  f.log_y = true;
  f.series.push_back({"error", {0, 1, 2, 3}, {1, 0.1, 0.01, 0.001}});
  good.figures.push_back(f);
  good.figures.push_back(histogramFigure("hist", "errors", "log10(e)",
                                         {{"a", {1e-15, 2e-15, 1e-14}}, {"b", {1e-3}}}, true));
  PrintedEquationResult p;
  p.equation = "Eq. 15";
  p.spot = "is Hdot - 2C skew?";
  p.printed_form = "C as printed";
  p.holding_form = "Christoffel C";
  p.printed_error = 0.5;
  p.holding_error = 1e-12;
  p.samples = 10;
  p.metric = "sym part";
  good.printed_equations.push_back(p);
  CheckResult bad;
  bad.name = "bad_check";
  bad.title = "a check that fails";
  bad.tolerance = 1e-9;
  bad.worst_error = 1e-3;
  bad.samples = 3;
  bad.judge();
  run.results = {good, bad};
  return run;
}

}  // namespace

TEST_CASE("report: metadata names the machine, the build type and a revision", "[verify][report]") {
  CheckContext context;
  context.seed = 99;
  context.quick = true;
  const RunMetadata m = collectRunMetadata(context, "x");
  CHECK(m.seed == 99);
  CHECK(m.quick);
  CHECK(m.date_utc.find("UTC") != std::string::npos);
  CHECK_FALSE(m.machine.empty());
  CHECK(m.cpu_model.find("logical CPUs") != std::string::npos);
  CHECK_FALSE(m.build_type.empty());
  CHECK_FALSE(m.git_revision.empty());
}

TEST_CASE("report: printed-equation records of other suites are read, other JSON skipped",
          "[verify][report]") {
  const fs::path dir = freshDirectory("records");
  PrintedEquationResult p;
  p.equation = "Eq. 19";
  p.spot = "orientation part of h_r";
  p.printed_form = "printed";
  p.holding_form = "holding";
  p.printed_error = 0.25;
  p.holding_error = 3e-15;
  p.samples = 100;
  p.metric = "vs reference";
  std::ofstream(dir / "eq19.json") << p.toJson().dump(2);
  std::ofstream(dir / "other.json") << R"({"check": "something else", "samples": 3})";
  std::ofstream(dir / "broken.json") << "{ not json";
  std::ofstream(dir / "notes.txt") << "ignored";
  const auto records = loadPrintedEquationRecords(dir.string());
  REQUIRE(records.size() == 1);
  CHECK(records[0].first == "eq19.json");
  CHECK(records[0].second.equation == "Eq. 19");
  CHECK(records[0].second.printed_error == 0.25);
  CHECK(records[0].second.holding_error == 3e-15);
  CHECK(records[0].second.samples == 100);
  CHECK(loadPrintedEquationRecords((dir / "missing").string()).empty());
}

TEST_CASE("report: markdown and HTML carry verdicts, tables and figures", "[verify][report]") {
  VerificationRun run = sampleRun();
  PrintedEquationResult external;
  external.equation = "Eq. 6";
  external.spot = "sign of p_ot x";
  external.printed_form = "+";
  external.holding_form = "-";
  external.printed_error = 1.0;
  external.holding_error = 1e-15;
  external.samples = 5;
  external.metric = "vs reference";
  run.external_printed_equations.push_back({"eq6.json", external});
  CHECK_FALSE(run.allPassed());
  REQUIRE(run.failedChecks() == std::vector<std::string>{"bad_check"});

  const fs::path dir = freshDirectory("report");
  writeReports(run, (dir / "out").string());
  const std::string md = readAll(dir / "out" / "report.md");
  const std::string html = readAll(dir / "out" / "report.html");
  for (const std::string* text : {&md, &html}) {
    CHECK(text->find("FAIL") != std::string::npos);
    CHECK(text->find("bad_check") != std::string::npos);
    CHECK(text->find("good_check") != std::string::npos);
    CHECK(text->find("Eq. 15") != std::string::npos);
    CHECK(text->find("reference suite: eq6.json") != std::string::npos);
    CHECK(text->find("extra quantity") != std::string::npos);
    CHECK(text->find(run.metadata.git_revision) != std::string::npos);
    CHECK(text->find("seed") != std::string::npos);
  }
  // Eq. 6 sorts before Eq. 15 in the table.
  CHECK(md.find("| Eq. 6 |") < md.find("| Eq. 15 |"));
  // No temporary file is left behind.
  for (const auto& entry : fs::recursive_directory_iterator(dir / "out"))
    CHECK(entry.path().extension() != ".tmp");
  // Self-contained HTML: no external style sheet, script or image.
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("<script src") == std::string::npos);
  CHECK(html.find("<img") == std::string::npos);
  if (gnuplotAvailable()) {
    CHECK(html.find("<svg") != std::string::npos);
    CHECK(fs::exists(dir / "out" / "figures" / "good_check-trace.svg"));
    CHECK(fs::exists(dir / "out" / "figures" / "good_check-hist.svg"));
    CHECK(md.find("figures/good_check-trace.svg") != std::string::npos);
  }
}

TEST_CASE("report: histograms count every finite value once", "[verify][report]") {
  const Figure f = histogramFigure(
      "h", "t", "x", {{"a", {1e-3, 1e-6, 0.0, std::nan("")}}, {"b", {1e-9}}}, true, 8);
  REQUIRE(f.series.size() == 2);
  double a = 0, b = 0;
  for (double c : f.series[0].y) a += c;
  for (double c : f.series[1].y) b += c;
  CHECK(a == 3);  // NaN dropped, exact zero kept (as 1e-18)
  CHECK(b == 1);
  CHECK(f.series[0].x.size() == 8);
}

TEST_CASE("report: informational rows, pre-rendered figures and records measured twice",
          "[verify][report]") {
  VerificationRun run = sampleRun();
  CheckResult info;
  info.name = "info_check";
  info.title = "reported, not judged";
  info.informational = true;
  info.worst_error = 0.03;
  info.tolerance = std::numeric_limits<double>::infinity();
  info.passed = true;
  Figure drawn;
  drawn.id = "drawn";
  drawn.title = "drawn elsewhere";
  drawn.svg = "<?xml version=\"1.0\"?>\n<svg id=\"gnuplot_canvas\"><g id=\"gpPt0\"/>MARKER</svg>\n";
  info.figures.push_back(drawn);
  run.results.push_back(info);
  // The reference suite's record of a spot a check measured itself is shown once.
  run.external_printed_equations.push_back({"eq15.json", run.results[0].printed_equations[0]});
  CHECK(run.failedChecks() == std::vector<std::string>{"bad_check"});

  const fs::path dir = freshDirectory("report-info");
  writeReports(run, (dir / "out").string());
  const std::string md = readAll(dir / "out" / "report.md");
  const std::string html = readAll(dir / "out" / "report.html");
  CHECK(md.find("**INFO**") != std::string::npos);
  CHECK(html.find("class=\"info\"") != std::string::npos);
  // Inlined as given (without the XML prolog), its gnuplot ids prefixed with the figure key.
  CHECK(html.find("MARKER") != std::string::npos);
  CHECK(html.find("<?xml") == std::string::npos);
  CHECK(html.find("info_check_drawn_gnuplot_canvas") != std::string::npos);
  CHECK(fs::exists(dir / "out" / "figures" / "info_check-drawn.svg"));
  CHECK(md.find("reference suite: eq15.json") == std::string::npos);
}
