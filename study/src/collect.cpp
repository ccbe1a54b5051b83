#include "coop/study/collect.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "coop/io/input_error.hpp"
#include "coop/io/sha256.hpp"
#include "coop/io/text.hpp"
#include "coop/sim/output.hpp"
#include "coop/study/run_directory.hpp"
#include "coop/study/summary_path.hpp"

namespace coop::study {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

struct Row {
  std::size_t index = 0;
  std::vector<std::string> parameters;
  std::string status;  ///< success, failed, incomplete, missing
  bool success = false;
  std::vector<const ordered_json*> values;  ///< per value column (nullptr: none)
  ordered_json summary;
};

std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string jsonCell(const ordered_json* value) {
  if (!value || value->is_null()) return "";
  if (value->is_string()) return value->get<std::string>();
  return value->dump();
}

bool toNumber(const std::string& text, double& x) {
  if (text.empty()) return false;
  char* end = nullptr;
  x = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && std::isfinite(x);
}

bool jsonNumber(const ordered_json* value, double& x) {
  if (!value) return false;
  if (value->is_number()) {
    x = value->get<double>();
    return std::isfinite(x);
  }
  if (value->is_boolean()) {
    x = value->get<bool>() ? 1.0 : 0.0;
    return true;
  }
  return false;
}

std::string fileSafe(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

// ---------------------------------------------------------------------------------------
// SVG plots (hand-written: no process per figure)

struct Series {
  std::vector<std::pair<double, double>> points;
  std::string color;
  bool line = false;
  std::string label;
};

struct Scale {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  double map(double v, double a, double b) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return a + t * (b - a);
  }
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (log) {
      for (double d = std::floor(std::log10(lo)); d <= std::ceil(std::log10(hi)); ++d)
        if (std::pow(10.0, d) >= lo * (1 - 1e-9) && std::pow(10.0, d) <= hi * (1 + 1e-9))
          t.push_back(std::pow(10.0, d));
      if (t.size() < 2) t = {lo, hi};
      return t;
    }
    const double raw = (hi - lo) / 5.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * magnitude >= raw) {
        step = m * magnitude;
        break;
      }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
      t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    return t;
  }
};

Scale makeScale(const std::vector<Series>& series, bool y, bool log,
                std::optional<std::pair<double, double>> fixed) {
  Scale s;
  s.log = log;
  if (fixed) {
    s.lo = fixed->first;
    s.hi = fixed->second;
    return s;
  }
  bool any = false;
  for (const Series& ser : series)
    for (const auto& p : ser.points) {
      const double v = y ? p.second : p.first;
      if (!std::isfinite(v) || (log && v <= 0.0)) continue;
      s.lo = any ? std::min(s.lo, v) : v;
      s.hi = any ? std::max(s.hi, v) : v;
      any = true;
    }
  if (!any) return Scale{log ? 1.0 : 0.0, log ? 10.0 : 1.0, log};
  if (s.hi == s.lo) {
    if (log) {
      s.lo /= 2.0;
      s.hi *= 2.0;
    } else {
      const double pad = s.lo == 0.0 ? 1.0 : std::abs(s.lo) * 0.1;
      s.lo -= pad;
      s.hi += pad;
    }
  } else if (!log) {
    const double pad = 0.05 * (s.hi - s.lo);
    s.lo -= pad;
    s.hi += pad;
  }
  return s;
}

std::string svgPlot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    bool logx, bool logy, const std::vector<Series>& series,
                    std::optional<std::pair<double, double>> yrange = std::nullopt) {
  const double W = 640, H = 400, left = 80, right = 20, top = 40, bottom = 60;
  const Scale sx = makeScale(series, false, logx, std::nullopt);
  const Scale sy = makeScale(series, true, logy, yrange);
  std::ostringstream o;
  o.precision(6);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
    << io::htmlEscape(title) << "</text>\n"
    << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << W - left - right
    << "\" height=\"" << H - top - bottom << "\" fill=\"none\" stroke=\"#000\"/>\n";
  const auto fmt = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  for (double t : sx.ticks()) {
    const double x = sx.map(t, left, W - right);
    o << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << H - bottom
      << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << H - bottom + 16
      << "\" text-anchor=\"middle\">" << fmt(t) << "</text>\n";
  }
  for (double t : sy.ticks()) {
    const double y = sy.map(t, H - bottom, top);
    o << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << W - right << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << fmt(t) << "</text>\n";
  }
  o << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">"
    << io::htmlEscape(xlabel) << (logx ? " (log)" : "") << "</text>\n"
    << "<text transform=\"translate(18," << (top + H - bottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << io::htmlEscape(ylabel) << (logy ? " (log)" : "")
    << "</text>\n";
  double legend_y = top + 14;
  for (const Series& ser : series) {
    std::string path;
    for (const auto& [xv, yv] : ser.points) {
      if (!std::isfinite(xv) || !std::isfinite(yv) || (logx && xv <= 0) || (logy && yv <= 0))
        continue;
      const double x = sx.map(xv, left, W - right), y = sy.map(yv, H - bottom, top);
      if (ser.line) path += (path.empty() ? "M" : " L") + fmt(x) + " " + fmt(y);
      o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"3\" fill=\"" << ser.color
        << "\" fill-opacity=\"0.6\"/>\n";
    }
    if (ser.line && !path.empty())
      o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << ser.color
        << "\" stroke-width=\"1.5\"/>\n";
    if (!ser.label.empty()) {
      o << "<circle cx=\"" << W - right - 110 << "\" cy=\"" << legend_y - 4 << "\" r=\"4\" fill=\""
        << ser.color << "\"/><text x=\"" << W - right - 100 << "\" y=\"" << legend_y << "\">"
        << io::htmlEscape(ser.label) << "</text>\n";
      legend_y += 16;
    }
  }
  o << "</svg>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// Grouping along one parameter

struct Group {
  double x = 0.0;  ///< the value (or a bin's median)
  std::string label;
  std::size_t runs = 0, succeeded = 0;
  double rate() const { return runs ? double(succeeded) / double(runs) : 0.0; }
};

std::vector<Group> groupsAlong(const std::vector<std::pair<double, bool>>& points) {
  std::map<double, Group> by_value;
  for (const auto& [x, ok] : points) {
    Group& g = by_value[x];
    g.x = x;
    ++g.runs;
    if (ok) ++g.succeeded;
  }
  std::vector<Group> groups;
  if (by_value.size() <= 30) {
    for (auto& [x, g] : by_value) {
      g.label = formatNumber(x);
      groups.push_back(g);
    }
    return groups;
  }
  std::vector<std::pair<double, bool>> sorted = points;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t bins = 10;
  for (std::size_t b = 0; b < bins; ++b) {
    const std::size_t from = b * sorted.size() / bins, to = (b + 1) * sorted.size() / bins;
    if (from == to) continue;
    Group g;
    g.x = sorted[(from + to) / 2].first;
    for (std::size_t i = from; i < to; ++i) {
      ++g.runs;
      if (sorted[i].second) ++g.succeeded;
    }
    g.label =
        "[" + formatNumber(sorted[from].first) + ", " + formatNumber(sorted[to - 1].first) + "]";
    groups.push_back(g);
  }
  return groups;
}

std::string boundaryText(const std::vector<Group>& g) {
  if (g.empty()) return "no finished runs";
  std::size_t all_ok = 0;
  for (const Group& x : g) all_ok += x.succeeded == x.runs ? 1 : 0;
  if (all_ok == g.size()) return "every run succeeds over the whole range";
  std::size_t none = 0;
  for (const Group& x : g) none += x.succeeded == 0 ? 1 : 0;
  if (none == g.size()) return "no run succeeds anywhere in the range";
  std::size_t prefix = 0;
  while (prefix < g.size() && g[prefix].succeeded == g[prefix].runs) ++prefix;
  std::size_t suffix = 0;
  while (suffix < g.size() && g[g.size() - 1 - suffix].succeeded == g[g.size() - 1 - suffix].runs)
    ++suffix;
  char buffer[64];
  std::string text;
  const auto rate = [&](const Group& x) {
    std::snprintf(buffer, sizeof buffer, "%.0f %%", 100.0 * x.rate());
    return std::string(buffer);
  };
  if (prefix > 0)
    text += "failure boundary between " + g[prefix - 1].label +
            " (the largest value up to which every run succeeds) and " + g[prefix].label +
            " (success rate " + rate(g[prefix]) + ")";
  if (suffix > 0) {
    if (!text.empty()) text += "; ";
    const Group& in = g[g.size() - suffix];
    const Group& out = g[g.size() - suffix - 1];
    text += "failure boundary between " + out.label + " (success rate " + rate(out) + ") and " +
            in.label + " (the smallest value from which every run succeeds)";
  }
  if (text.empty()) text = "no value at which every run succeeds at the ends of the range";
  return text;
}

}  // namespace

CollectSummary collectSweep(const std::string& directory) {
  const RunDirectory rd = openRunDirectory(directory);
  const Sweep& sweep = rd.sweep;
  const Plan& plan = rd.plan;
  CollectSummary out;
  out.runs = plan.rows.size();

  std::vector<std::string> value_columns = sweep.success;
  for (const std::string& m : sweep.metrics)
    if (std::find(value_columns.begin(), value_columns.end(), m) == value_columns.end())
      value_columns.push_back(m);

  std::vector<Row> rows;
  for (const Plan::Row& p : plan.rows) {
    Row row;
    row.index = p.index;
    row.parameters = p.parameters;
    const std::string file = (fs::path(runFolder(directory, p.index)) / "summary.json").string();
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      row.status = "missing";
      ++out.missing;
    } else {
      try {
        row.summary = ordered_json::parse(io::readInputFile(file));
      } catch (const nlohmann::json::exception& e) {
        throw io::InputError(file, "", std::string("not a summary: ") + e.what());
      }
      const ordered_json* sha = findInSummary(row.summary, "sweep_run.scenario_sha256");
      if (!sha || !sha->is_string() || sha->get<std::string>() != p.sha256)
        throw io::InputError(file, "sweep_run.scenario_sha256",
                             "not the planned run's scenario (sha256 " + p.sha256 + ")");
      ++out.finished;
      const ordered_json* ok = findInSummary(row.summary, "sweep_run.success");
      row.success = ok && ok->is_boolean() && ok->get<bool>();
      const bool complete = row.summary.value("complete", false);
      row.status = row.success ? "success" : complete ? "failed" : "incomplete";
      if (row.success) ++out.succeeded;
    }
    rows.push_back(std::move(row));
  }
  for (Row& row : rows)
    for (const std::string& c : value_columns)
      row.values.push_back(row.status == "missing" ? nullptr : findInSummary(row.summary, c));

  // results.csv
  std::string csv = "index";
  for (const std::string& c : plan.columns) csv += "," + csvCell(c);
  csv += ",status,success";
  for (const std::string& c : value_columns) csv += "," + csvCell(c);
  csv += "\n";
  for (const Row& row : rows) {
    csv += std::to_string(row.index);
    for (const std::string& c : row.parameters) csv += "," + csvCell(c);
    csv += "," + row.status + "," + (row.status == "missing" ? "" : row.success ? "true" : "false");
    for (const ordered_json* v : row.values) csv += "," + csvCell(jsonCell(v));
    csv += "\n";
  }
  sim::writeFileAtomically((fs::path(directory) / "results.csv").string(), csv);
  out.files.push_back("results.csv");

  // The report: per parameter column, the success rate and each numeric value column.
  std::vector<bool> logarithmic;
  for (const Axis& axis : sweep.axes) {
    const std::size_t n =
        axis.distribution != Distribution::None && axis.components > 1 ? axis.components : 1;
    for (std::size_t c = 0; c < n; ++c) logarithmic.push_back(axis.logarithmic);
  }
  const fs::path figures = fs::path(directory) / "figures";
  std::error_code ec;
  fs::create_directories(figures, ec);
  std::ostringstream md, html;
  char line[256];
  std::snprintf(line, sizeof line, "%zu runs: %zu finished, %zu succeeded, %zu missing", out.runs,
                out.finished, out.succeeded, out.missing);
  std::string success_rule = "complete";
  for (const std::string& s : sweep.success) success_rule += " and " + s;
  md << "# Sweep report: " << fs::path(sweep.path).filename().string() << "\n\n"
     << "- sweep sha256 `" << sweep.sha256 << "`, base scenario sha256 `" << sweep.base_sha256
     << "`\n"
     << "- plant " << sim::plantName(sweep.plant) << ", duration "
     << (sweep.duration > 0 ? formatNumber(sweep.duration) + " s" : std::string("the scenario's"))
     << "\n"
     << "- " << line << "\n- a run succeeds when: " << success_rule << "\n\n";
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Sweep report</title>"
       << "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-collapse:"
          "collapse}td,th{border:1px solid #ccc;padding:2px "
          "8px;text-align:right}</style></head><body>\n"
       << "<h1>Sweep report: " << io::htmlEscape(fs::path(sweep.path).filename().string())
       << "</h1>\n<ul>"
       << "<li>sweep sha256 <code>" << sweep.sha256 << "</code>, base scenario sha256 <code>"
       << sweep.base_sha256 << "</code></li><li>plant " << sim::plantName(sweep.plant)
       << "</li><li>" << line << "</li><li>a run succeeds when: " << io::htmlEscape(success_rule)
       << "</li></ul>\n";
  const auto figure = [&](const std::string& name, const std::string& svg,
                          const std::string& caption) {
    sim::writeFileAtomically((figures / name).string(), svg);
    out.files.push_back("figures/" + name);
    md << "![" << caption << "](figures/" << name << ")\n\n";
    html << "<figure>" << svg << "<figcaption>" << io::htmlEscape(caption)
         << "</figcaption></figure>\n";
  };

  for (std::size_t c = 0; c < plan.columns.size(); ++c) {
    const std::string& column = plan.columns[c];
    std::vector<std::pair<double, bool>> points;
    bool numeric = true;
    for (const Row& row : rows) {
      double x = 0.0;
      if (!toNumber(row.parameters[c], x)) numeric = false;
      if (row.status != "missing") points.push_back({x, row.success});
    }
    md << "## " << column << "\n\n";
    html << "<h2>" << io::htmlEscape(column) << "</h2>\n";
    if (!numeric) {
      md << "(not numeric: see results.csv)\n\n";
      html << "<p>(not numeric: see results.csv)</p>\n";
      continue;
    }
    const bool logx = c < logarithmic.size() && logarithmic[c];
    const std::vector<Group> groups = groupsAlong(points);
    const std::string boundary = boundaryText(groups);
    md << "Success: " << boundary << ".\n\n| " << column
       << " | runs | succeeded | rate |\n|---|---|---|---|\n";
    html << "<p>Success: " << io::htmlEscape(boundary) << ".</p>\n<table><tr><th>"
         << io::htmlEscape(column) << "</th><th>runs</th><th>succeeded</th><th>rate</th></tr>\n";
    Series rate{{}, "#1f77b4", true, ""};
    for (const Group& g : groups) {
      std::snprintf(line, sizeof line, "%.3f", g.rate());
      md << "| " << g.label << " | " << g.runs << " | " << g.succeeded << " | " << line << " |\n";
      html << "<tr><td>" << io::htmlEscape(g.label) << "</td><td>" << g.runs << "</td><td>"
           << g.succeeded << "</td><td>" << line << "</td></tr>\n";
      rate.points.push_back({g.x, g.rate()});
    }
    md << "\n";
    html << "</table>\n";
    const std::string stem = fileSafe(column);
    figure(stem + "__success.svg",
           svgPlot("success rate vs " + column, column, "success rate", logx, false, {rate},
                   std::make_pair(-0.05, 1.05)),
           "success rate vs " + column);
    for (std::size_t v = 0; v < value_columns.size(); ++v) {
      Series ok{{}, "#2ca02c", false, "success"}, bad{{}, "#d62728", false, "failure"};
      bool any = false, all_positive = true, boolean = true;
      double lo = 0.0, hi = 0.0;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        double x = 0.0, y = 0.0;
        if (rows[r].status == "missing" || !toNumber(rows[r].parameters[c], x) ||
            !jsonNumber(rows[r].values[v], y))
          continue;
        boolean = boolean && rows[r].values[v]->is_boolean();
        (rows[r].success ? ok : bad).points.push_back({x, y});
        all_positive = all_positive && y > 0.0;
        lo = any ? std::min(lo, y) : y;
        hi = any ? std::max(hi, y) : y;
        any = true;
      }
      if (!any || boolean) continue;
      const bool logy = all_positive && hi > 1e3 * lo;
      figure(stem + "__" + fileSafe(value_columns[v]) + ".svg",
             svgPlot(value_columns[v] + " vs " + column, column, value_columns[v], logx, logy,
                     {ok, bad}),
             value_columns[v] + " vs " + column);
    }
  }
  html << "</body></html>\n";
  sim::writeFileAtomically((fs::path(directory) / "report.md").string(), md.str());
  sim::writeFileAtomically((fs::path(directory) / "report.html").string(), html.str());
  out.files.push_back("report.md");
  out.files.push_back("report.html");
  return out;
}

}  // namespace coop::study
