#include "coop/verification/check.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "coop/io/progress.hpp"

#ifndef COOP_BUILD_TYPE
#define COOP_BUILD_TYPE "unknown"
#endif
#ifndef COOP_GIT_REVISION
#define COOP_GIT_REVISION "unknown"
#endif

namespace coop::verification {

void CheckResult::judge() {
  passed = std::isfinite(worst_error) && worst_error <= tolerance;
}

std::string CheckResult::verdict() const {
  if (not_applicable) return "not_applicable";
  if (changed_input) return "changed";
  if (informational) return passed ? "info" : "fail";
  return passed ? "pass" : "fail";
}

std::uint64_t CheckContext::seedFor(const std::string& name) const {
  // FNV-1a of the name, mixed with the base seed (splitmix64 finalizer).
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  std::uint64_t z = h + seed * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Figure histogramFigure(const std::string& id, const std::string& title, const std::string& x_label,
                       const std::vector<std::pair<std::string, std::vector<double>>>& groups,
                       bool log10_values, int bins) {
  Figure f;
  f.id = id;
  f.title = title;
  f.x_label = x_label;
  f.y_label = "count";
  f.kind = Figure::Kind::Histogram;
  std::vector<std::vector<double>> transformed;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& group : groups) {
    std::vector<double> v;
    for (const double x : group.second) {
      if (!std::isfinite(x)) continue;
      v.push_back(log10_values ? std::log10(std::max(std::abs(x), 1e-18)) : x);
      lo = std::min(lo, v.back());
      hi = std::max(hi, v.back());
    }
    transformed.push_back(std::move(v));
  }
  if (!(lo <= hi)) lo = hi = 0.0;
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double width = (hi - lo) / bins;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    FigureSeries s;
    s.label = groups[g].first;
    std::vector<double> counts(bins, 0.0);
    for (const double x : transformed[g]) {
      const int b = static_cast<int>((x - lo) / width);
      counts[std::clamp(b, 0, bins - 1)] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      s.x.push_back(lo + (b + 0.5) * width);
      s.y.push_back(counts[b]);
    }
    f.series.push_back(std::move(s));
  }
  return f;
}

FigureSeries thinned(const FigureSeries& series, std::size_t max_points) {
  const std::size_t n = std::min(series.x.size(), series.y.size());
  if (n <= max_points || max_points < 2) return series;
  FigureSeries out;
  out.label = series.label;
  for (std::size_t k = 0; k < max_points; ++k) {
    const std::size_t i = k * (n - 1) / (max_points - 1);
    out.x.push_back(series.x[i]);
    out.y.push_back(series.y[i]);
  }
  return out;
}

void CheckRegistry::add(Check check) {
  checks_.push_back(std::move(check));
}

CheckRegistry CheckRegistry::filtered(const std::vector<std::string>& filters) const {
  if (filters.empty()) return *this;
  CheckRegistry out;
  for (const Check& c : checks_) {
    for (const std::string& f : filters) {
      if (c.name.find(f) != std::string::npos) {
        out.add(c);
        break;
      }
    }
  }
  return out;
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown";
  int cpus = 0;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon));
    if (key == "processor") ++cpus;
    if (key == "model name" && model == "unknown") model = trim(line.substr(colon + 1));
  }
  return model + " (" + std::to_string(cpus) + " logical CPUs)";
}

std::string machine() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return std::string(u.sysname) + " " + u.release + " " + u.machine + " (host " + u.nodename + ")";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buffer;
}

}  // namespace

RunMetadata collectRunMetadata(const CheckContext& context, const std::string& command) {
  RunMetadata m;
  m.date_utc = utcNow();
  m.machine = machine();
  m.cpu_model = cpuModel();
  m.build_type = COOP_BUILD_TYPE;
  m.git_revision = COOP_GIT_REVISION;  // configure time: no program is run to find it
  if (m.git_revision.empty()) m.git_revision = "unknown";
  m.command = command;
  m.seed = context.seed;
  m.quick = context.quick;
  return m;
}

bool VerificationRun::allPassed() const {
  return failedChecks().empty();
}

std::vector<std::string> VerificationRun::failedChecks() const {
  std::vector<std::string> failed;
  for (const CheckResult& r : results)
    if (!r.passed) failed.push_back(r.name);
  return failed;
}

namespace {

/// One check, timed; an exception becomes a failed result carrying its message.
CheckResult runOneCheck(const Check& check, const CheckContext& context) {
  const auto start = std::chrono::steady_clock::now();
  CheckResult r;
  try {
    r = check.run(context);
  } catch (const std::exception& e) {
    r = CheckResult();
    r.passed = false;
    r.worst_error = std::nan("");
    r.notes.push_back(std::string("the check stopped with an error: ") + e.what());
  }
  if (r.name.empty()) r.name = check.name;
  if (r.title.empty()) r.title = check.title;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

int defaultCheckJobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

std::vector<CheckResult> runChecks(const CheckRegistry& registry, const CheckContext& context,
                                   const CheckRunOptions& options) {
  const std::vector<Check>& checks = registry.checks();
  const std::size_t n = checks.size();
  std::vector<CheckResult> results(n);
  io::ProgressReporter progress("coop verify", static_cast<double>(n), "checks", options.progress);
  std::mutex progress_mutex;
  std::size_t done = 0;
  std::atomic<std::size_t> next{0};
  // Each worker takes the next check in registry order; results keep that order, and every
  // check draws from its own seed (CheckContext::seedFor), so any number of jobs gives the
  // serial run's results.
  auto worker = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      results[k] = runOneCheck(checks[k], context);
      const std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      progress.update(static_cast<double>(done),
                      results[k].name + (results[k].passed ? " passed" : " FAILED"));
    }
  };
  const std::size_t jobs =
      std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, options.jobs)));
  std::vector<std::thread> threads;
  for (std::size_t j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  progress.finish();
  return results;
}

}  // namespace coop::verification
