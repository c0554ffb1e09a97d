// Table 1 of Hamilton et al. (FMAS 2022) as printed, and the original runs' counts with the paper's typos
// corrected (framework-spec §8-§9.14, from Results.txt), plus the two-proportion test used to compare with them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

namespace carepath::planner {

struct Table1Row {
  double uncertainty;
  double success_percent;                ///< as printed
  std::uint32_t success;                 ///< "Success Rate" (a count)
  std::uint32_t failed;                  ///< "Fail Rate" (a count)
  std::uint32_t episodes_with_redirect;  ///< "Total Redirects": episodes with at least one redirect
  double redirect_percent;               ///< as printed
  std::uint32_t max_redirects;           ///< "Max Redirect Requests"
};

/// Table 1 exactly as printed (typos included: 0.2 success 24 872, 1.0 success 22 104).
inline constexpr std::array<Table1Row, 11> kPaperTable1{{
    {0.0, 99.82, 24955, 45, 11369, 45.48, 5},
    {0.1, 99.77, 24942, 58, 12799, 51.20, 5},
    {0.2, 99.31, 24872, 173, 13193, 52.68, 5},
    {0.3, 98.63, 24657, 343, 13391, 53.56, 6},
    {0.4, 97.58, 24396, 604, 13113, 52.45, 6},
    {0.5, 95.92, 23981, 1019, 12672, 50.69, 6},
    {0.6, 94.13, 23533, 1467, 12080, 48.31, 5},
    {0.7, 91.75, 22937, 2063, 11138, 44.55, 4},
    {0.8, 89.17, 22293, 2707, 9863, 39.45, 3},
    {0.9, 88.44, 22109, 2891, 8338, 33.35, 2},
    {1.0, 88.54, 22104, 2860, 6077, 24.34, 1},
}};

/// The original runs' counts (25 000 episodes each) from Results.txt: success 24 827 at 0.2 and 22 140 at 1.0,
/// and the per-episode redirect maxima of Results.txt (0.2: 6, 0.3: 7, 0.7: 5, 0.8: 4, 0.9: 3).
inline constexpr std::array<Table1Row, 11> kOriginalRuns{{
    {0.0, 99.82, 24955, 45, 11369, 45.48, 5},
    {0.1, 99.77, 24942, 58, 12799, 51.20, 5},
    {0.2, 99.31, 24827, 173, 13193, 52.68, 6},
    {0.3, 98.63, 24657, 343, 13391, 53.56, 7},
    {0.4, 97.58, 24396, 604, 13113, 52.45, 6},
    {0.5, 95.92, 23981, 1019, 12672, 50.69, 6},
    {0.6, 94.13, 23533, 1467, 12080, 48.31, 5},
    {0.7, 91.75, 22937, 2063, 11138, 44.55, 5},
    {0.8, 89.17, 22293, 2707, 9863, 39.45, 4},
    {0.9, 88.44, 22109, 2891, 8338, 33.35, 3},
    {1.0, 88.56, 22140, 2860, 6077, 24.31, 1},
}};

inline constexpr std::uint32_t kOriginalEpisodesPerLevel = 25000;

/// What Table 1 was run on: the bungalow, and the original code's mission (Simulate.py's mission one: tasks
/// 3 6 9 12 16 24 28 29, end 22; the bungalow file's `code_mission_one`), with validation off.
inline constexpr const char* kTable1Environment = "bungalow";
struct Table1Mission {
  std::array<std::uint32_t, 8> tasks;  ///< ascending
  std::uint32_t end;
};
inline constexpr Table1Mission kTable1Mission{{3, 6, 9, 12, 16, 24, 28, 29}, 22};

/// The row of `table` for an uncertainty level (to 1e-9), if the table has one.
[[nodiscard]] inline std::optional<Table1Row> table1_row(const std::array<Table1Row, 11>& table, double uncertainty) {
  for (const auto& row : table) {
    if (std::abs(row.uncertainty - uncertainty) < 1e-9) return row;
  }
  return std::nullopt;
}

/// z statistic of the pooled two-proportion test of k1/n1 against k2/n2 (0 when both proportions are 0 or 1).
/// |z| < 2.576: indistinguishable at the 99% level (two-sided).
[[nodiscard]] inline double two_proportion_z(double k1, double n1, double k2, double n2) noexcept {
  const double p1 = k1 / n1, p2 = k2 / n2, pooled = (k1 + k2) / (n1 + n2);
  const double se = std::sqrt(pooled * (1.0 - pooled) * (1.0 / n1 + 1.0 / n2));
  return se > 0.0 ? (p1 - p2) / se : 0.0;
}
inline constexpr double kZ99 = 2.5758293035489004;  ///< two-sided 99% critical value of the normal
inline constexpr double kZ95 = 1.959963984540054;   ///< two-sided 95% critical value of the normal

/// Wilson score interval [low, high] of a proportion k/n at critical value z (a sampling estimate's bounds,
/// not sound bounds): what a success rate from n episodes is worth. [0, 1] for n = 0.
[[nodiscard]] inline std::pair<double, double> wilson_interval(double k, double n, double z = kZ95) noexcept {
  if (!(n > 0.0)) return {0.0, 1.0};
  const double p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace carepath::planner
