// Small text helpers shared by the readers' messages and the reports.
#pragma once

#include <string>

namespace coop::io {

/// A number as the messages and reports print it: `significant_digits` significant digits, the
/// shortest form (std::ostream's default float format).
std::string formatNumber(double x, int significant_digits = 12);

/// Text escaped for HTML element content and attribute values: & < > " become entities.
std::string htmlEscape(const std::string& text);

}  // namespace coop::io
