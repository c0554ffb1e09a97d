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

/// How the highest-probability path is searched (PathFinder::max_probability).
enum class ProbabilitySearch {
  kDijkstra,        ///< paper: Dijkstra maximising prod Ps/(Ps+Pf), prod Ps the tie-break; blocked edges unused
  kLabelCorrecting  ///< york2022: Graph.Dijkstra(method="Probability"), a label-correcting search on prod Ps
                    ///< with a min-heap, strict >, and Ps = 0 counted as 0.05
};

/// The planner's rules that differ between the profiles (framework-spec §3.4, §5, §6), in one place: built
/// from the profile as heat_options and executive_options are, and reached by `--set` by their JSON names
/// (ExecutiveOptions::rules). The defaults are the paper's.
struct ProfileRules {
  /// york2022 (§3.4 b): Algorithm 1 validates both paths on the base map, whatever map they came from.
  bool validate_on_base_map = false;
  /// york2022: the two validated probabilities are compared rounded to this many digits (numpy's rounding,
  /// 5); negative: unrounded.
  int selection_rounding_digits = -1;
  /// york2022: the distance path is kept when its value is at least the other's (>=); paper: when strictly
  /// better, when the probability path does not exist, or on a tie by shorter_path_on_ties.
  bool keep_distance_on_ties = false;
  /// paper (carepath's reading): when keep_distance_on_ties is off and the two validated probabilities are
  /// equal, the shorter path wins (the distance path unless both are as long); off (york2022 with
  /// keep_distance_on_ties turned off): the probability path wins ties.
  bool shorter_path_on_ties = true;
  /// york2022: a task pair's leg carries the search of the later-listed node (Mission.py's later write wins).
  bool later_leg_write_wins = false;
  /// york2022: a leg is worth round(prod Ps, leg_success_digits) over round(length, leg_distance_digits), as
  /// Mission.py; paper: its reach probability prod Ps/(Ps+Pf), prod Ps the tie-break, unrounded.
  bool legs_by_rounded_product = false;
  /// york2022: of several orders with the maximum product, the mission plan is the first in
  /// itertools.permutations order (Mission.py's brute force), found by a pruned search in that order; paper:
  /// Held–Karp's own tie rule (documented in mission.hpp).
  bool first_maximum_in_permutation_order = false;
  int leg_success_digits = 6;
  int leg_distance_digits = 2;
  ProbabilitySearch probability_search = ProbabilitySearch::kDijkstra;
};

[[nodiscard]] constexpr ProfileRules profile_rules(Profile profile) noexcept {
  ProfileRules r;
  if (profile == Profile::kYork2022) {
    r.validate_on_base_map = true;
    r.selection_rounding_digits = 5;
    r.keep_distance_on_ties = true;
    r.shorter_path_on_ties = false;
    r.later_leg_write_wins = true;
    r.legs_by_rounded_product = true;
    r.first_maximum_in_permutation_order = true;
    r.probability_search = ProbabilitySearch::kLabelCorrecting;
  }
  return r;
}

[[nodiscard]] constexpr std::string_view probability_search_name(ProbabilitySearch s) noexcept {
  return s == ProbabilitySearch::kDijkstra ? "dijkstra" : "label-correcting";
}
[[nodiscard]] constexpr std::optional<ProbabilitySearch> parse_probability_search(std::string_view name) noexcept {
  if (name == "dijkstra") return ProbabilitySearch::kDijkstra;
  if (name == "label-correcting") return ProbabilitySearch::kLabelCorrecting;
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
