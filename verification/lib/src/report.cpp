#include "coop/verification/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "coop/io/process.hpp"
#include "coop/io/text.hpp"
#include "coop/sim/output.hpp"

namespace coop::verification {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Files

using io::writeFileAtomically;  // one implementation (coop/io/safe_write.hpp)

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string formatNumber(double v) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

/// Number of an equation label "Eq. 15" (for sorting), or a large number.
double equationNumber(const std::string& equation) {
  const auto digit = equation.find_first_of("0123456789");
  if (digit == std::string::npos) return 1e9;
  return std::atof(equation.c_str() + digit);
}

struct PrintedRow {
  PrintedEquationResult record;
  std::string source;
};

std::vector<PrintedRow> printedRows(const VerificationRun& run) {
  std::vector<PrintedRow> rows;
  for (const CheckResult& r : run.results)
    for (const PrintedEquationResult& p : r.printed_equations)
      rows.push_back({p, "coop verify: " + r.name});
  // A record of the reference suite that coop verify measured itself (same equation and spot,
  // the same computation: printed_equations.hpp) is shown once, as coop verify's.
  for (const auto& [file, p] : run.external_printed_equations) {
    const bool measured_here = std::any_of(rows.begin(), rows.end(), [&](const PrintedRow& row) {
      return row.record.equation == p.equation && row.record.spot == p.spot;
    });
    if (!measured_here) rows.push_back({p, "reference suite: " + file});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const PrintedRow& a, const PrintedRow& b) {
    return equationNumber(a.record.equation) < equationNumber(b.record.equation);
  });
  return rows;
}

std::string figureKey(const CheckResult& r, const Figure& f) {
  return r.name + "-" + f.id;
}

const std::string* findSvg(const std::vector<std::pair<std::string, std::string>>& svgs,
                           const std::string& key) {
  for (const auto& [k, svg] : svgs)
    if (k == key) return &svg;
  return nullptr;
}

std::string gnuplotString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string mdEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string passText(const CheckResult& r) {
  const std::string v = r.verdict();
  if (v == "not_applicable") return "N/A";
  std::string upper = v;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

std::string passClass(const CheckResult& r) {
  const std::string v = r.verdict();
  return v == "pass" || v == "fail" || v == "info" ? v : "info";
}

/// The id of a check's section: its name, and the system's file name when there is one.
std::string anchor(const CheckResult& r) {
  std::string a = r.name + (r.system.empty() ? "" : "-" + r.system);
  for (char& c : a)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '-';
  return a;
}

/// The summary's measured value with its unit ("not applicable" or "not measured" instead of
/// a number that says nothing).
std::string summaryValue(const CheckResult& r) {
  if (r.not_applicable) return "not applicable";
  if (r.changed_input) return "input changed, not compared";
  if (!std::isfinite(r.worst_error)) return "not measured (see the check)";
  return formatNumber(r.worst_error) + (r.unit.empty() ? "" : " " + r.unit);
}

std::string summaryTolerance(const CheckResult& r) {
  if (r.not_applicable || r.changed_input) return "-";
  if (r.informational || !std::isfinite(r.tolerance)) return "not judged";
  return formatNumber(r.tolerance) + (r.unit.empty() ? "" : " " + r.unit);
}

std::string summaryReason(const CheckResult& r) {
  return r.not_applicable && !r.notes.empty() ? r.notes.front() : r.metric;
}

std::string xmlEscape(const std::string& s) {
  std::string out = io::htmlEscape(s);
  std::string clean;
  for (const char c : out)  // XML 1.0 has no control characters but tab and newline
    if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') clean += c;
  return clean;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Printed-equation records of other suites

std::vector<std::pair<std::string, PrintedEquationResult>> loadPrintedEquationRecords(
    const std::string& directory) {
  std::vector<std::pair<std::string, PrintedEquationResult>> out;
  std::error_code ec;
  if (directory.empty() || !fs::is_directory(directory, ec)) return out;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(directory, ec))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  const char* keys[] = {"equation",      "spot",          "printed_form", "holding_form",
                        "printed_error", "holding_error", "samples",      "metric"};
  for (const fs::path& file : files) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(readFile(file.string()));
    } catch (const std::exception&) {
      continue;  // not ours to judge: only well-formed records go into the table
    }
    auto add = [&](const nlohmann::json& record) {
      if (!record.is_object()) return;
      for (const char* key : keys)
        if (!record.contains(key)) return;
      PrintedEquationResult p;
      p.equation = record["equation"].get<std::string>();
      p.spot = record["spot"].get<std::string>();
      p.printed_form = record["printed_form"].get<std::string>();
      p.holding_form = record["holding_form"].get<std::string>();
      p.printed_error = record["printed_error"].is_number() ? record["printed_error"].get<double>()
                                                            : std::nan("");
      p.holding_error = record["holding_error"].is_number() ? record["holding_error"].get<double>()
                                                            : std::nan("");
      p.samples = record["samples"].is_number() ? record["samples"].get<long>() : 0;
      p.metric = record["metric"].get<std::string>();
      out.emplace_back(file.filename().string(), p);
    };
    if (j.is_array()) {
      for (const auto& record : j) add(record);
    } else {
      add(j);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Figures

std::string renderFigureSvg(const Figure& figure, const std::string& work_directory) {
  fs::create_directories(work_directory);
  const fs::path dir(work_directory);
  std::ostringstream plot;
  int drawn = 0;
  for (std::size_t k = 0; k < figure.series.size(); ++k) {
    const FigureSeries& s = figure.series[k];
    const fs::path data = dir / (figure.id + "_" + std::to_string(k) + ".dat");
    std::ofstream out(data);
    out << std::setprecision(12);
    int points = 0;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (figure.log_y && s.y[i] <= 0.0) continue;
      out << s.x[i] << ' ' << s.y[i] << '\n';
      ++points;
    }
    if (points == 0) continue;
    plot << (drawn++ ? ", " : "plot ") << gnuplotString(data.filename().string()) << " using 1:2 ";
    switch (figure.kind) {
      case Figure::Kind::Lines:
        plot << "with lines lw 1.5";
        break;
      case Figure::Kind::Points:
        plot << "with points pt 7 ps 0.4";
        break;
      case Figure::Kind::Histogram:
        plot << "with boxes";
        break;
    }
    plot << " title " << gnuplotString(s.label);
  }
  if (drawn == 0) throw std::runtime_error("figure " + figure.id + " has no finite data");
  const fs::path svg = dir / (figure.id + ".svg");
  const fs::path script = dir / (figure.id + ".gp");
  {
    std::ofstream gp(script);
    gp << "set terminal svg size 760,440 font 'sans,11' background rgb 'white'\n"
       << "set termoption noenhanced\n"
       << "set output " << gnuplotString(svg.filename().string()) << "\n"
       << "set title " << gnuplotString(figure.title) << "\n"
       << "set xlabel " << gnuplotString(figure.x_label) << "\n"
       << "set ylabel " << gnuplotString(figure.y_label) << "\n"
       << "set grid\nset key below\nset format y '%g'\n";
    if (figure.log_y) gp << "set logscale y\nset format y '%.0e'\n";
    if (figure.kind == Figure::Kind::Histogram)
      gp << "set style fill transparent solid 0.5 border -1\nset boxwidth 0.9 relative\nset yrange "
            "[0:*]\n";
    gp << plot.str() << "\n";
  }
  // gnuplot runs in the work directory on file names only: no path reaches its parser or a
  // shell.
  io::ProcessOptions in_directory;
  in_directory.working_directory = dir.string();
  const io::ProcessResult run =
      io::runProcess({"gnuplot", script.filename().string()}, in_directory);
  if (run.exit_code != 0)
    throw std::runtime_error("gnuplot failed on figure " + figure.id + ": " + run.out + run.err);
  return inlineSvg(readFile(svg.string()), figure.id);
}

std::string inlineSvg(const std::string& svg_file_text, const std::string& figure_id) {
  const auto start = svg_file_text.find("<svg");
  if (start == std::string::npos)
    throw std::runtime_error("figure " + figure_id + ": no <svg> element");
  std::string text = svg_file_text.substr(start);
  // gnuplot gives every SVG the same element ids; prefix them with the figure id so that many
  // figures can be inline in one HTML page.
  std::string prefix;
  for (const char c : figure_id) prefix += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  for (const char* id :
       {"gpPt", "gpDot", "greybox", "textbox", "gnuplot_canvas", "gnuplot_plot_"}) {
    const std::string from(id), to = prefix + "_" + id;
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  }
  return text;
}

// ---------------------------------------------------------------------------------------
// Markdown

std::string markdownReport(const VerificationRun& run,
                           const std::vector<std::pair<std::string, std::string>>& svgs) {
  const RunMetadata& m = run.metadata;
  std::ostringstream md;
  const auto failed = run.failedChecks();
  md << "# coop verification report\n\n";
  md << "**Result: " << (failed.empty() ? "PASS" : "FAIL") << "** ("
     << run.results.size() - failed.size() << " of " << run.results.size() << " checks passed";
  if (!failed.empty()) {
    md << "; failed:";
    for (const auto& f : failed) md << " `" << f << "`";
  }
  md << ")\n\n";
  md << "| | |\n|---|---|\n"
     << "| date | " << m.date_utc << " |\n"
     << "| machine | " << mdEscape(m.machine) << " |\n"
     << "| CPU | " << mdEscape(m.cpu_model) << " |\n"
     << "| build type | " << m.build_type << " |\n"
     << "| git revision | " << m.git_revision << " |\n"
     << "| seed | " << m.seed << " |\n"
     << "| mode | " << (m.quick ? "quick (reduced samples)" : "full") << " |\n"
     << "| command | `" << mdEscape(m.command) << "` |\n"
     << "| wall time | " << formatNumber(m.seconds) << " s |\n\n";

  if (!run.systems.empty()) {
    md << "## Systems\n\n| scenario file | sha256 | N (arms) | checks run |\n|---|---|---|---|\n";
    for (const SystemSummary& s : run.systems)
      md << "| `" << mdEscape(s.path) << "` | `" << s.sha256 << "` | " << s.arms << " | "
         << mdEscape(s.checks_run) << " |\n";
    md << "\n";
  }
  md << "## Summary\n\nvalue: the worst measured error of the check in the unit given (a "
        "relative error, an absolute error in m or N, or a fraction of the tolerance); what it "
        "measures is in the last column and under the check.\n\n"
     << "| check | system | result | value | tolerance | samples | time [s] | what the value "
        "is |\n|---|---|---|---|---|---|---|---|\n";
  for (const CheckResult& r : run.results)
    md << "| [" << r.name << "](#" << anchor(r) << ") | "
       << mdEscape(r.system.empty() ? "built-in" : r.system) << " | **" << passText(r) << "** | "
       << mdEscape(summaryValue(r)) << " | " << mdEscape(summaryTolerance(r)) << " | " << r.samples
       << " | " << formatNumber(r.seconds) << " | " << mdEscape(summaryReason(r)) << " |\n";

  const auto printed = printedRows(run);
  md << "\n## Printed equations (design §4)\n\n"
     << "Each suspect spot of the print, evaluated as printed and in the form that holds, "
        "against the truth named in the metric column.\n\n"
     << "| equation | spot | printed form | error as printed | form that holds | error of the "
        "form that holds | samples | metric | source |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const PrintedRow& row : printed) {
    const PrintedEquationResult& p = row.record;
    md << "| " << p.equation << " | " << mdEscape(p.spot) << " | " << mdEscape(p.printed_form)
       << " | " << formatNumber(p.printed_error) << " | " << mdEscape(p.holding_form) << " | "
       << formatNumber(p.holding_error) << " | " << p.samples << " | " << mdEscape(p.metric)
       << " | " << mdEscape(row.source) << " |\n";
  }

  if (run.external_printed_equations.empty())
    md << "\nNo records of the reference suites were read (coop verify --results DIR, or "
          "COOP_RESULTS_DIR): the rows above are the ones coop verify measures itself.\n";
  md << "\n## Checks\n";
  for (const CheckResult& r : run.results) {
    md << "\n<a id=\"" << anchor(r) << "\"></a>\n### " << r.name
       << (r.system.empty() ? "" : " (" + r.system + ")") << ": " << passText(r) << "\n\n"
       << r.title << "\n\n"
       << "- compared: " << r.compared << "\n"
       << "- metric: " << r.metric << "\n"
       << "- tolerance: " << formatNumber(r.tolerance)
       << "; worst error: " << formatNumber(r.worst_error);
    if (!r.worst_at.empty()) md << " (at " << r.worst_at << ")";
    md << "\n- samples: " << r.samples << "; time: " << formatNumber(r.seconds) << " s\n";
    if (!r.rows.empty()) {
      md << "\n| quantity | value |\n|---|---|\n";
      for (const ResultRow& row : r.rows)
        md << "| " << mdEscape(row.quantity) << " | " << mdEscape(row.value) << " |\n";
    }
    for (const std::string& note : r.notes) md << "\n> " << note << "\n";
    for (const Figure& f : r.figures) {
      const std::string key = figureKey(r, f);
      if (findSvg(svgs, key) != nullptr) {
        md << "\n![" << f.title << "](figures/" << key << ".svg)\n";
      } else {
        md << "\n(figure " << key << " not rendered)\n";
      }
      if (!f.caption.empty()) md << "\n*" << f.caption << "*\n";
    }
  }
  return md.str();
}

// ---------------------------------------------------------------------------------------
// HTML

std::string htmlReport(const VerificationRun& run,
                       const std::vector<std::pair<std::string, std::string>>& svgs) {
  const RunMetadata& m = run.metadata;
  const auto failed = run.failedChecks();
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>coop verification report</title>\n<style>\n"
    << "body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
       "color:#222;line-height:1.4}\n"
    << "table{border-collapse:collapse;margin:0.8em 0;font-size:0.92em}\n"
    << "th,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;vertical-align:top}\n"
    << "th{background:#eee}\n.pass{color:#fff;background:#2a7d2a;font-weight:bold}\n"
    << ".fail{color:#fff;background:#b22;font-weight:bold}\n"
    << ".info{color:#fff;background:#2a5d9d;font-weight:bold}\n"
    << "td.num{font-family:monospace;text-align:right}\n"
    << ".figure{margin:1em 0}\n.figure svg{max-width:100%;height:auto}\n"
    << ".caption{font-style:italic;font-size:0.9em}\n.note{background:#fff6d5;padding:0.4em;"
       "border-left:4px solid #e0b000}\n"
    << "</style></head><body>\n<h1>coop verification report</h1>\n";
  h << "<p>Result: <span class=\"" << (failed.empty() ? "pass" : "fail") << "\">&nbsp;"
    << (failed.empty() ? "PASS" : "FAIL") << "&nbsp;</span> (" << run.results.size() - failed.size()
    << " of " << run.results.size() << " checks passed";
  if (!failed.empty()) {
    h << "; failed:";
    for (const auto& f : failed) h << " <code>" << io::htmlEscape(f) << "</code>";
  }
  h << ")</p>\n<table>\n";
  auto meta = [&](const std::string& k, const std::string& v) {
    h << "<tr><th>" << k << "</th><td>" << io::htmlEscape(v) << "</td></tr>\n";
  };
  meta("date", m.date_utc);
  meta("machine", m.machine);
  meta("CPU", m.cpu_model);
  meta("build type", m.build_type);
  meta("git revision", m.git_revision);
  meta("seed", std::to_string(m.seed));
  meta("mode", m.quick ? "quick (reduced samples)" : "full");
  meta("command", m.command);
  meta("wall time", formatNumber(m.seconds) + " s");
  h << "</table>\n";
  if (!run.systems.empty()) {
    h << "<h2>Systems</h2>\n<table><tr><th>scenario file</th><th>sha256</th><th>N "
         "(arms)</th><th>checks run</th></tr>\n";
    for (const SystemSummary& s : run.systems)
      h << "<tr><td><code>" << io::htmlEscape(s.path) << "</code></td><td><code>" << s.sha256
        << "</code></td><td class=\"num\">" << s.arms << "</td><td>" << io::htmlEscape(s.checks_run)
        << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<h2>Summary</h2>\n<p>value: the worst measured error of the check in the unit given (a "
       "relative error, an absolute error in m or N, or a fraction of the tolerance); what it "
       "measures is in the last column and under the check.</p>\n<table><tr><th>check</th>"
       "<th>system</th><th>result</th><th>value</th><th>tolerance</th><th>samples</th><th>time "
       "[s]</th><th>what the value is</th></tr>\n";
  for (const CheckResult& r : run.results)
    h << "<tr><td><a href=\"#" << anchor(r) << "\">" << io::htmlEscape(r.name) << "</a></td><td>"
      << io::htmlEscape(r.system.empty() ? "built-in" : r.system) << "</td><td class=\""
      << passClass(r) << "\">" << passText(r) << "</td><td class=\"num\">"
      << io::htmlEscape(summaryValue(r)) << "</td><td class=\"num\">"
      << io::htmlEscape(summaryTolerance(r)) << "</td><td class=\"num\">" << r.samples
      << "</td><td class=\"num\">" << formatNumber(r.seconds) << "</td><td>"
      << io::htmlEscape(summaryReason(r)) << "</td></tr>\n";
  h << "</table>\n<h2>Printed equations (design §4)</h2>\n<p>Each suspect spot of the print, "
       "evaluated as printed and in the form that holds, against the truth named in the metric "
       "column.</p>\n<table><tr><th>equation</th><th>spot</th><th>printed form</th><th>error "
       "as printed</th><th>form that holds</th><th>error of the form that holds</th>"
       "<th>samples</th><th>metric</th><th>source</th></tr>\n";
  for (const PrintedRow& row : printedRows(run)) {
    const PrintedEquationResult& p = row.record;
    h << "<tr><td>" << io::htmlEscape(p.equation) << "</td><td>" << io::htmlEscape(p.spot)
      << "</td><td>" << io::htmlEscape(p.printed_form) << "</td><td class=\"num\">"
      << formatNumber(p.printed_error) << "</td><td>" << io::htmlEscape(p.holding_form)
      << "</td><td class=\"num\">" << formatNumber(p.holding_error) << "</td><td class=\"num\">"
      << p.samples << "</td><td>" << io::htmlEscape(p.metric) << "</td><td>"
      << io::htmlEscape(row.source) << "</td></tr>\n";
  }
  h << "</table>\n";
  if (run.external_printed_equations.empty())
    h << "<p>No records of the reference suites were read (<code>coop verify --results "
         "DIR</code>, or <code>COOP_RESULTS_DIR</code>): the rows above are the ones coop verify "
         "measures itself.</p>\n";
  h << "<h2>Checks</h2>\n";
  for (const CheckResult& r : run.results) {
    h << "<h3 id=\"" << anchor(r) << "\">" << io::htmlEscape(r.name)
      << io::htmlEscape(r.system.empty() ? "" : " (" + r.system + ")") << " <span class=\""
      << passClass(r) << "\">&nbsp;" << passText(r) << "&nbsp;</span></h3>\n"
      << "<p>" << io::htmlEscape(r.title) << "</p>\n<table>\n";
    meta("compared", r.compared);
    meta("metric", r.metric);
    meta("tolerance", formatNumber(r.tolerance));
    meta("worst error", formatNumber(r.worst_error) +
                            (r.worst_at.empty() ? std::string() : " (at " + r.worst_at + ")"));
    meta("samples", std::to_string(r.samples));
    meta("time", formatNumber(r.seconds) + " s");
    for (const ResultRow& row : r.rows) meta(io::htmlEscape(row.quantity), row.value);
    h << "</table>\n";
    for (const std::string& note : r.notes)
      h << "<p class=\"note\">" << io::htmlEscape(note) << "</p>\n";
    for (const Figure& f : r.figures) {
      const std::string key = figureKey(r, f);
      h << "<div class=\"figure\">";
      if (const std::string* svg = findSvg(svgs, key)) {
        h << *svg;
      } else {
        h << "<p>(figure " << io::htmlEscape(key) << " not rendered)</p>";
      }
      if (!f.caption.empty()) h << "<p class=\"caption\">" << io::htmlEscape(f.caption) << "</p>";
      h << "</div>\n";
    }
  }
  h << "</body></html>\n";
  return h.str();
}

// ---------------------------------------------------------------------------------------

void writeReports(const VerificationRun& run, const std::string& out_directory) {
  fs::create_directories(fs::path(out_directory) / "figures");
  char pattern[] = "/tmp/coop-verify-XXXXXX";
  const char* tmp = mkdtemp(pattern);
  if (tmp == nullptr) throw std::runtime_error("cannot create a temporary directory in /tmp");
  const std::string work(tmp);
  std::vector<std::pair<std::string, std::string>> svgs;
  VerificationRun annotated = run;
  for (CheckResult& r : annotated.results) {
    for (const Figure& f : r.figures) {
      const std::string key = figureKey(r, f);
      try {
        Figure named = f;
        named.id = key;
        std::string svg = f.svg.empty() ? renderFigureSvg(named, work) : inlineSvg(f.svg, key);
        writeFileAtomically((fs::path(out_directory) / "figures" / (key + ".svg")).string(), svg);
        svgs.emplace_back(key, std::move(svg));
      } catch (const std::exception& e) {
        r.notes.push_back(std::string("figure not rendered: ") + e.what());
      }
    }
  }
  std::error_code ec;
  fs::remove_all(work, ec);
  writeFileAtomically((fs::path(out_directory) / "report.md").string(),
                      markdownReport(annotated, svgs));
  writeFileAtomically((fs::path(out_directory) / "report.html").string(),
                      htmlReport(annotated, svgs));
}

// ---------------------------------------------------------------------------------------
// Machine-readable results

std::string resultsJson(const std::vector<CheckResult>& results, const RunMetadata& metadata) {
  using json = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json checks = json::array();
  bool failed = false;
  for (const CheckResult& r : results) {
    failed = failed || !r.passed;
    json c{{"name", r.name},
           {"system", r.system},
           {"verdict", r.verdict()},
           {"metric", r.metric},
           {"unit", r.unit},
           {"value", r.not_applicable || r.changed_input ? json(nullptr) : number(r.worst_error)},
           {"tolerance", r.informational || r.not_applicable ? json(nullptr) : number(r.tolerance)},
           {"samples", r.samples},
           {"worst_at", r.worst_at},
           {"seconds", r.seconds},
           {"notes", r.notes}};
    checks.push_back(c);
  }
  json j{{"tool", "coop"},
         {"command", metadata.command},
         {"revision", metadata.git_revision},
         {"date", metadata.date_utc},
         {"verdict", failed ? "fail" : "pass"},
         {"checks", checks}};
  return j.dump(1) + "\n";
}

std::string junitXml(const std::string& suite, const std::vector<CheckResult>& results) {
  int failures = 0, skipped = 0;
  double seconds = 0.0;
  for (const CheckResult& r : results) {
    failures += r.passed ? 0 : 1;
    skipped += r.not_applicable ? 1 : 0;
    seconds += r.seconds;
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\""
    << xmlEscape(suite) << "\" tests=\"" << results.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"" << seconds << "\">\n";
  for (const CheckResult& r : results) {
    x << " <testcase classname=\"" << xmlEscape(r.system.empty() ? "coop" : r.system)
      << "\" name=\"" << xmlEscape(r.name) << "\" time=\"" << r.seconds << "\">\n";
    const std::string summary = r.verdict() + ": " + summaryValue(r) + " (tolerance " +
                                summaryTolerance(r) + "); " + r.metric;
    if (r.not_applicable)
      x << "  <skipped message=\"" << xmlEscape(summaryReason(r)) << "\"/>\n";
    else if (!r.passed)
      x << "  <failure message=\"" << xmlEscape(summary) << "\">"
        << xmlEscape(r.worst_at + (r.notes.empty() ? "" : "; " + r.notes.front()))
        << "</failure>\n";
    x << "  <system-out>" << xmlEscape(summary) << "</system-out>\n </testcase>\n";
  }
  x << "</testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace coop::verification
