// Writers of the verification report: report.md and report.html (self-contained: CSS inline,
// every figure inline as SVG rendered by gnuplot, opens offline), and the reader of the
// printed-equation records other suites write (reference_results.hpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "coop/verification/check.hpp"

namespace coop::verification {

/// Reads every *.json in `directory` that holds a printed-equation record (keys equation,
/// spot, printed_form, holding_form, printed_error, holding_error, samples, metric); returns
/// (file name, record) pairs sorted by file name. A missing directory gives an empty list;
/// files without those keys are skipped.
std::vector<std::pair<std::string, PrintedEquationResult>> loadPrintedEquationRecords(
    const std::string& directory);

/// Renders a figure with gnuplot (`set terminal svg`) from data files in `work_directory`;
/// returns the `<svg>` element. Throws std::runtime_error when gnuplot fails.
std::string renderFigureSvg(const Figure& figure, const std::string& work_directory);

/// The `<svg>` element of an SVG file's text, its gnuplot element ids prefixed with `figure_id`
/// so that many figures can be inline in one HTML page. Throws when there is no `<svg>`.
std::string inlineSvg(const std::string& svg_file_text, const std::string& figure_id);

/// The report as Markdown (figures referenced as `figures/<id>.svg`) and as HTML (figures
/// inline). `svgs` maps figure ids to their rendered SVG (missing ids: a note instead).
std::string markdownReport(const VerificationRun& run,
                           const std::vector<std::pair<std::string, std::string>>& svgs);
/// The report as HTML (self-contained: CSS and figures inline), with the same `svgs` as
/// markdownReport.
std::string htmlReport(const VerificationRun& run,
                       const std::vector<std::pair<std::string, std::string>>& svgs);

/// The results as JSON (`--json`): the run's command, revision, date and verdict, and per check
/// name, system, verdict (pass, fail, info, not_applicable, changed), metric, unit, value
/// (worst error; null when not measured), tolerance (null when not judged), samples, worst_at,
/// seconds, notes.
std::string resultsJson(const std::vector<CheckResult>& results, const RunMetadata& metadata);

/// The results as JUnit XML (`--junit FILE`): one `<testcase>` per check (classname: the system),
/// `<failure>` when it failed, `<skipped>` when not applicable.
std::string junitXml(const std::string& suite, const std::vector<CheckResult>& results);

/// Renders every figure, then writes `<dir>/report.md`, `<dir>/report.html` and
/// `<dir>/figures/<id>.svg` (each through a temporary name). Creates `out_directory`.
void writeReports(const VerificationRun& run, const std::string& out_directory);

}  // namespace coop::verification
