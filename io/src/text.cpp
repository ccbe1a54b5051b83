#include "coop/io/text.hpp"

#include <sstream>

namespace coop::io {

std::string formatNumber(double x, int significant_digits) {
  std::ostringstream out;
  out.precision(significant_digits);
  out << x;
  return out.str();
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace coop::io
