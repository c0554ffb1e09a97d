// Behaviour profiles: `paper` (what Hamilton et al., FMAS 2022, describe; the default) and `york2022`
// (what the original York_Abstract_Navigation code did, quirk by quirk; see docs/semantics.md).
#pragma once

#include <cmath>
#include <optional>
#include <string_view>

namespace carepath::planner {

enum class Profile { kPaper, kYork2022 };

[[nodiscard]] constexpr std::string_view profile_name(Profile p) noexcept {
  return p == Profile::kPaper ? "paper" : "york2022";
}

[[nodiscard]] constexpr std::optional<Profile> parse_profile(std::string_view name) noexcept {
  if (name == "paper") return Profile::kPaper;
  if (name == "york2022") return Profile::kYork2022;
  return std::nullopt;
}

/// numpy.round(x, digits): rint(x * 10^digits) / 10^digits, ties to even — how the original code rounds its
/// heat-map triples, mission legs and validation values (they are numpy floats; Python's correctly rounded
/// round() differs on ties such as 0.97 * 0.995 * 0.97 at 6 digits).
[[nodiscard]] inline double numpy_round(double x, int digits) noexcept {
  const double scale = std::pow(10.0, digits);
  return std::nearbyint(x * scale) / scale;
}

}  // namespace carepath::planner
