// Behaviour profiles: `paper` (what Hamilton et al., FMAS 2022, describe; the default) and `york2022`
// (what the original York_Abstract_Navigation code did, quirk by quirk; see docs/semantics.md).
#pragma once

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

}  // namespace carepath::planner
