// ProgressReporter: the line formats and the rate limits, with an injected clock.
#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

#include "coop/io/progress.hpp"

using coop::io::ProgressMode;
using coop::io::ProgressReporter;

namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text.push_back(static_cast<char>(c));
  return text;
}

int count(const std::string& text, char c) {
  int n = 0;
  for (char x : text) n += (x == c);
  return n;
}

}  // namespace

TEST_CASE("progress: plain mode prints at most one line per interval, and the end") {
  std::FILE* f = std::tmpfile();
  double now = 100.0;
  {
    ProgressReporter progress("simulate", 200.0, "s", ProgressMode::Plain, f, [&] { return now; });
    for (int k = 0; k <= 2000; ++k) {  // 25 s of wall time in 12.5 ms steps
      now = 100.0 + 0.0125 * k;
      progress.update(0.1 * k);
    }
    progress.finish();
  }
  const std::string text = contents(f);
  std::fclose(f);
  // Lines at 10 s and 20 s of wall time, then the closing line.
  CHECK(count(text, '\n') == 3);
  CHECK(count(text, '\r') == 0);
  CHECK(text.find("simulate: 80 / 200 s ( 40 %), ETA 15 s") != std::string::npos);
  CHECK(text.find("simulate: done, 200 s in 25 s") != std::string::npos);
}

TEST_CASE("progress: terminal mode rewrites one line and ends it once") {
  std::FILE* f = std::tmpfile();
  double now = 0.0;
  ProgressReporter progress("verify", 4.0, "checks", ProgressMode::Terminal, f,
                            [&] { return now; });
  progress.update(0.0, "a long check name");
  now = 0.05;  // within the redraw interval: not drawn
  progress.update(1.0, "skipped");
  now = 1.0;
  progress.update(2.0, "b");
  now = 2.0;
  progress.finish();
  const std::string text = contents(f);
  std::fclose(f);
  CHECK(count(text, '\r') == 3);
  CHECK(count(text, '\n') == 1);
  CHECK(text.find("skipped") == std::string::npos);
  CHECK(text.find("verify: 2 / 4 checks ( 50 %), ETA 1 s: b") != std::string::npos);
  // The shorter line is padded so nothing of the longer one stays on the screen.
  const auto second = text.find("\rverify: 2");
  const auto third = text.find('\r', second + 1);
  CHECK(third - second >=
        std::string("\rverify: 0 / 4 checks (  0 %), ETA ?: a long check name").size());
}

TEST_CASE("progress: plain work shorter than one interval prints nothing, not even the end") {
  std::FILE* f = std::tmpfile();
  double now = 0.0;
  {
    ProgressReporter progress("x", 10.0, "s", ProgressMode::Plain, f, [&] { return now; });
    for (int k = 0; k <= 10; ++k) {
      now = 0.5 * k;
      progress.update(k);
    }
    progress.finish();
  }
  CHECK(contents(f).empty());
  std::fclose(f);
}

TEST_CASE("progress: quiet prints nothing, and a pipe is not a terminal") {
  std::FILE* f = std::tmpfile();
  {
    ProgressReporter progress("x", 1.0, "s", ProgressMode::Quiet, f);
    progress.update(0.5);
    progress.finish();
  }
  CHECK(contents(f).empty());
  ProgressReporter automatic("x", 1.0, "s", ProgressMode::Automatic, f);
  CHECK(automatic.mode() == ProgressMode::Plain);
  std::fclose(f);
}
