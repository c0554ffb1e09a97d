// Internal: what the explicit-file readers and writers share (PRISM's formats and Storm's DRN): shortest
// round-trip doubles, comment and blank lines, typed fields with "file:line: problem" errors. Not public.
#pragma once

#include "line_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>

namespace carepath::mdp::detail {

// The most entries a header's count reserves up front (of states, choices or transitions each).
inline constexpr std::uint64_t kReserveCap = std::uint64_t{1} << 22;
// The most states or transitions a model may have: its indices are 32-bit.
inline constexpr std::uint64_t kMaxEntries = 0xFFFFFFF0ull;

// A double as PRISM's exports write it: the shortest digits that read back to x, laid out as %g would
// (0.98, 8.000000000000001e-05, 100000), so exported files match PRISM's byte for byte.
inline std::string fmt17(double x) {
  char digits[40];
  const auto [end, ec] = std::to_chars(digits, digits + sizeof digits, x, std::chars_format::scientific);
  if (ec != std::errc{} || !std::isfinite(x)) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    return buffer;
  }
  // digits is "[-]d[.ddd]e[+-]XX": the significant digits and the decimal exponent.
  const std::string_view text(digits, static_cast<std::size_t>(end - digits));
  const std::size_t e = text.find('e');
  int exponent = 0;
  const char* exponent_start = text.data() + e + 1;
  if (*exponent_start == '+') ++exponent_start;  // from_chars takes no '+'
  (void)std::from_chars(exponent_start, end, exponent);
  if (exponent < -4 || exponent >= 17) return std::string(text);
  const bool negative = text.front() == '-';
  std::string significant;
  for (char c : text.substr(negative ? 1 : 0, e - (negative ? 1 : 0))) {
    if (c != '.') significant += c;
  }
  std::string out = negative ? "-" : "";
  if (exponent < 0) {
    out += "0.";
    out.append(static_cast<std::size_t>(-exponent - 1), '0');
    out += significant;
  } else if (significant.size() <= static_cast<std::size_t>(exponent) + 1) {
    out += significant;
    out.append(static_cast<std::size_t>(exponent) + 1 - significant.size(), '0');
  } else {
    out += significant.substr(0, static_cast<std::size_t>(exponent) + 1);
    out += '.';
    out += significant.substr(static_cast<std::size_t>(exponent) + 1);
  }
  return out;
}

inline bool is_comment(std::string_view line) {
  return !line.empty() && line.front() == '#';
}
inline bool is_blank(std::string_view line) {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

// Reads the first non-comment line (the count line), remembering a "# Reward structure "name"" header.
inline std::string_view header_line(LineReader& in, std::string* structure_name) {
  std::string_view line;
  while (in.next(line)) {
    if (is_comment(line)) {
      constexpr std::string_view kTag = "# Reward structure";
      if (structure_name != nullptr && line.substr(0, kTag.size()) == kTag) {
        const auto q1 = line.find('"');
        const auto q2 = line.rfind('"');
        *structure_name =
            (q1 != std::string_view::npos && q2 > q1) ? std::string(line.substr(q1 + 1, q2 - q1 - 1)) : "";
      }
      continue;
    }
    if (is_blank(line)) continue;
    return line;
  }
  in.fail("missing the count line");
}

inline std::uint64_t field_uint(LineReader& in, Fields& f, const char* what) {
  std::string_view s;
  std::uint64_t v = 0;
  if (f.number(v, s)) return v;
  if (s.empty()) in.fail(std::string("missing ") + what);
  in.fail(std::string("expected a non-negative integer for ") + what + ", found '" + std::string(s) + "'");
}

inline double field_double(LineReader& in, Fields& f, const char* what) {
  std::string_view s;
  double v = 0;
  if (f.number(v, s)) return v;
  if (s.empty()) in.fail(std::string("missing ") + what);
  in.fail(std::string("expected a finite number for ") + what + ", found '" + std::string(s) + "'");
}

inline void no_more(LineReader& in, Fields& f) {
  std::string_view s;
  if (f.next(s)) in.fail("unexpected extra field '" + std::string(s) + "'");
}

inline void check_state(LineReader& in, std::uint64_t s, std::uint64_t states, const char* what) {
  if (s >= states)
    in.fail(std::string(what) + " " + std::to_string(s) + " is out of range (" + std::to_string(states) + " states)");
}

}  // namespace carepath::mdp::detail

namespace carepath::mdp {
// The readers' and writers' names for these (explicit_io.cpp, drn.cpp).
using detail::check_state;
using detail::field_double;
using detail::field_uint;
using detail::Fields;
using detail::fmt17;
using detail::header_line;
using detail::is_blank;
using detail::is_comment;
using detail::kMaxEntries;
using detail::kReserveCap;
using detail::LineReader;
using detail::no_more;
using detail::parse_double;
using detail::parse_uint;
}  // namespace carepath::mdp
