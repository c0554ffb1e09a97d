// Held–Karp over (visited set, last task): forward products in the original's left-to-right order, so the
// maximum equals the brute force's exactly (rounding is monotone); the same DP on distances gives the
// shortest order.
#include <carepath/planner/mission.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace carepath::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Leg {
  double success = 1.0, tie = 1.0, distance = 0.0;
  bool skip = false;  // equal nodes: no leg
};

/// The first permutation of the m tasks (list positions 1..m; start at 0, the end at k - 1 when there is one),
/// in itertools.permutations order, whose left-to-right product of leg successes — skipped legs left out —
/// equals `target` exactly (the maximum, so one exists). Depth-first in that order; a prefix is dropped when
/// even the best real-valued completion of it (a backward Held–Karp over the remaining tasks, widened by a
/// relative 1e-12, far above the rounding of 2 x 21 products) stays below the target.
std::vector<std::size_t> first_maximiser(std::size_t m, std::size_t k, bool has_end, double target,
                                         const std::vector<Leg>& leg) {
  auto leg_of = [&](std::size_t from, std::size_t to) -> const Leg& { return leg[from * k + to]; };
  auto factor = [](const Leg& l) { return l.skip ? 1.0 : l.success; };
  const std::size_t full = (std::size_t{1} << m) - 1;
  // bound[mask * m + t]: the best product of the legs from task t (the last of `mask`) through the other tasks
  // and to the end.
  std::vector<double> bound((full + 1) * m, 0.0);
  for (std::size_t t = 0; t < m; ++t) bound[full * m + t] = has_end ? factor(leg_of(t + 1, k - 1)) : 1.0;
  for (std::size_t mask = full; mask-- > 1;) {
    for (std::size_t t = 0; t < m; ++t) {
      if (!(mask >> t & 1u)) continue;
      double best = 0.0;
      for (std::size_t next = 0; next < m; ++next) {
        if (mask >> next & 1u) continue;
        best = std::max(best, factor(leg_of(t + 1, next + 1)) * bound[(mask | std::size_t{1} << next) * m + next]);
      }
      bound[mask * m + t] = best;
    }
  }
  constexpr double kMargin = 1.0 + 1e-12;
  std::vector<std::size_t> chosen;
  chosen.reserve(m);
  auto search = [&](auto& self, std::size_t mask, std::size_t from, double value) -> bool {
    if (mask == full) {
      const double product = has_end && !leg_of(from, k - 1).skip ? value * leg_of(from, k - 1).success : value;
      return product == target;
    }
    for (std::size_t t = 0; t < m; ++t) {
      if (mask >> t & 1u) continue;
      const Leg& l = leg_of(from, t + 1);
      const double next = l.skip ? value : value * l.success;
      const std::size_t next_mask = mask | std::size_t{1} << t;
      if (next * bound[next_mask * m + t] * kMargin < target) continue;
      chosen.push_back(t);
      if (self(self, next_mask, t + 1, next)) return true;
      chosen.pop_back();
    }
    return false;
  };
  if (!search(search, 0, 0, 1.0)) {
    throw std::logic_error("mission: no permutation reaches the Held–Karp maximum (a bug: please report it)");
  }
  return chosen;
}

}  // namespace

MissionPlanner::MissionPlanner(const core::Environment& environment, const ProfileRules& rules)
    : env_(&environment), rules_(rules), finder_(environment) {}

std::vector<core::MissionPhase> MissionSpec::all_phases() const {
  if (!phases.empty()) return phases;
  return {core::MissionPhase{tasks, {}, end, core::WaitAt::kStart}};
}

MissionSpec mission_spec(const core::Mission& mission) {
  if (mission.phases.empty() && !mission.end) {
    throw std::invalid_argument("mission '" + mission.name + "' has neither phases nor an end node");
  }
  MissionSpec spec;
  spec.name = mission.name;
  if (mission.phases.empty()) {
    spec.tasks = mission.unordered_tasks;
    spec.end = *mission.end;
  } else {
    spec.phases = mission.phases;
  }
  spec.events = mission.events;
  return spec;
}

MissionSpec choose_mission(const core::Environment& env, std::string_view file, std::string_view name,
                           Profile profile) {
  const core::Mission* m = nullptr;
  if (!name.empty()) {
    m = env.find_mission(name);
    if (m == nullptr) {
      std::vector<std::string> names;
      for (const auto& x : env.missions()) names.push_back(x.name);
      throw std::invalid_argument(
          fmt::format("{}: no mission '{}' (missions: {})", file, name, fmt::join(names, ", ")));
    }
  } else {
    // The profile's own mission when the file has it (the bungalow's), else the first with tasks and an end.
    m = env.find_mission(profile == Profile::kYork2022 ? "code_mission_one" : "paper_evaluation");
    for (const auto& candidate : env.missions()) {
      if (m != nullptr) break;
      if ((!candidate.unordered_tasks.empty() && candidate.end) || !candidate.phases.empty()) m = &candidate;
    }
    if (m == nullptr)
      throw std::invalid_argument(
          fmt::format("{}: no mission with tasks and an end; name one (the CLI's --mission)", file));
  }
  if (m->phases.empty() && (m->unordered_tasks.empty() || !m->end)) {
    throw std::invalid_argument(
        fmt::format("{}: mission '{}' needs unordered tasks and an end node, or phases", file, m->name));
  }
  return mission_spec(*m);
}

double MissionPlanner::leg_success(const Path& path) const noexcept {
  if (!path.found) return 0.0;
  return rules_.legs_by_rounded_product ? numpy_round(path.success_product, rules_.leg_success_digits)
                                        : path.reach_probability;
}

MissionPlan MissionPlanner::plan(core::NodeId start, std::span<const core::NodeId> tasks,
                                 std::optional<core::NodeId> end, const core::HeatOverlay* heat) {
  const std::size_t m = tasks.size();
  if (m > kMaxTasks)
    throw std::invalid_argument("mission: " + std::to_string(m) + " tasks; at most " + std::to_string(kMaxTasks));
  auto check = [&](core::NodeId v, const char* what) {
    if (!env_->has_node(v))
      throw std::invalid_argument(std::string("mission: ") + what + " " + std::to_string(v) + " is not a node");
  };
  check(start, "start");
  for (core::NodeId t : tasks) check(t, "task");
  if (end) check(*end, "end");

  // The task list as Mission.py writes it: start, tasks..., end. Legs between list positions.
  std::vector<core::NodeId> list{start};
  list.insert(list.end(), tasks.begin(), tasks.end());
  if (end) list.push_back(*end);
  const std::size_t k = list.size();
  std::vector<Leg> leg(k * k);
  Path path;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      Leg& l = leg[i * k + j];
      if (list[i] == list[j]) {
        l.skip = true;
        continue;
      }
      // york2022: the later write wins, so a pair carries the values of the later-listed node's search.
      const bool later_wins = rules_.later_leg_write_wins;
      const std::size_t a = later_wins ? std::max(i, j) : i, b = later_wins ? std::min(i, j) : j;
      finder_.max_probability(list[a], list[b], heat, rules_.probability_search, path);
      if (rules_.legs_by_rounded_product) {
        l.success = numpy_round(path.success_product, rules_.leg_success_digits);
        l.distance = numpy_round(path.length, rules_.leg_distance_digits);
      } else {
        l.success = path.found ? path.reach_probability : 0.0;
        l.tie = path.found ? path.success_product : 0.0;
        l.distance = path.found ? path.length : std::numeric_limits<double>::infinity();
      }
    }
  }
  auto leg_of = [&](std::size_t from, std::size_t to) -> const Leg& { return leg[from * k + to]; };
  const std::size_t end_pos = k - 1;

  // value[mask * m + last]: best (success, tie) of a prefix from start through the tasks in mask ending at
  // task `last` (list position last + 1); parent_ the previous task (m = none).
  const std::size_t states = (std::size_t{1} << m) * m;
  MissionPlan result;
  result.order.push_back(start);
  result.shortest_order.push_back(start);
  if (m == 0) {
    if (end) {
      const Leg& l = leg_of(0, end_pos);
      result.order.push_back(*end);
      result.shortest_order.push_back(*end);
      result.success_product = l.skip ? 1.0 : l.success;
      result.distance = result.shortest_distance = l.skip ? 0.0 : l.distance;
    } else {
      result.success_product = 1.0;
    }
    return result;
  }
  constexpr std::uint8_t kNone = 0xFF;
  // An order's product of leg successes, or its distance, over list positions (start, tasks..., end), left to
  // right, legs between equal nodes skipped.
  auto measure = [&](const std::vector<std::size_t>& positions, bool product) {
    double value = product ? 1.0 : 0.0;
    for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
      const Leg& l = leg_of(positions[i], positions[i + 1]);
      if (l.skip) continue;
      value = product ? value * l.success : value + l.distance;
    }
    return value;
  };
  auto solve = [&](bool by_distance, std::vector<core::NodeId>& order, double& objective, double& other) {
    value_.assign(states, 0.0);
    tie_.assign(states, 0.0);
    parent_.assign(states, kNone);
    reached_.assign(states, 0);
    auto better = [&](double v, double t, double bv, double bt) {
      if (by_distance) return v < bv;
      return v > bv || (v == bv && t > bt);
    };
    auto combine = [&](double acc, const Leg& l) {
      if (l.skip) return acc;
      return by_distance ? acc + l.distance : acc * l.success;
    };
    auto combine_tie = [&](double acc, const Leg& l) { return l.skip || by_distance ? acc : acc * l.tie; };
    for (std::size_t t = 0; t < m; ++t) {
      const Leg& l = leg_of(0, t + 1);
      value_[(std::size_t{1} << t) * m + t] = combine(by_distance ? 0.0 : 1.0, l);
      tie_[(std::size_t{1} << t) * m + t] = combine_tie(1.0, l);
      reached_[(std::size_t{1} << t) * m + t] = 1;
    }
    // Masks in increasing order; the predecessors of a state are tried in increasing position and only a
    // strict improvement replaces: ties go to the smaller position of the previous task.
    for (std::size_t mask = 1; mask < (std::size_t{1} << m); ++mask) {
      for (std::size_t last = 0; last < m; ++last) {
        const std::size_t s = mask * m + last;
        if (!(mask >> last & 1u) || reached_[s] == 0) continue;
        const double v = value_[s], tv = tie_[s];
        for (std::size_t next = 0; next < m; ++next) {
          if (mask >> next & 1u) continue;
          const Leg& l = leg_of(last + 1, next + 1);
          const std::size_t ns = (mask | std::size_t{1} << next) * m + next;
          const double nv = combine(v, l), nt = combine_tie(tv, l);
          if (reached_[ns] == 0 || better(nv, nt, value_[ns], tie_[ns])) {
            value_[ns] = nv;
            tie_[ns] = nt;
            parent_[ns] = static_cast<std::uint8_t>(last);
            reached_[ns] = 1;
          }
        }
      }
    }
    const std::size_t full = (std::size_t{1} << m) - 1;
    std::size_t best_last = 0;
    double best = by_distance ? std::numeric_limits<double>::infinity() : -1.0, best_tie = -kInf;
    for (std::size_t last = 0; last < m; ++last) {
      const std::size_t s = full * m + last;
      double v = value_[s], t = tie_[s];
      if (end) {
        v = combine(v, leg_of(last + 1, end_pos));
        t = combine_tie(t, leg_of(last + 1, end_pos));
      }
      if (better(v, t, best, best_tie)) {
        best = v;
        best_tie = t;
        best_last = last;
      }
    }
    std::vector<core::NodeId> reversed;
    for (std::size_t mask = full, last = best_last;;) {
      reversed.push_back(tasks[last]);
      const std::uint8_t p = parent_[mask * m + last];
      if (p == kNone) break;
      mask &= ~(std::size_t{1} << last);
      last = p;
    }
    order.assign(reversed.rbegin(), reversed.rend());
    order.insert(order.begin(), start);
    if (end) order.push_back(*end);
    objective = best;
    // The other measure of the chosen order, in the same left-to-right order.
    std::vector<std::size_t> positions{0};
    for (std::size_t i = 0, mask = 0; i + 1 < order.size() - (end ? 1 : 0); ++i) {
      for (std::size_t t = 0; t < m; ++t) {
        if (!(mask >> t & 1u) && tasks[t] == order[i + 1]) {
          positions.push_back(t + 1);
          mask |= std::size_t{1} << t;
          break;
        }
      }
    }
    if (end) positions.push_back(end_pos);
    other = measure(positions, by_distance);
  };
  solve(false, result.order, result.success_product, result.distance);
  if (rules_.first_maximum_in_permutation_order) {
    // Mission.py keeps the first permutation (itertools order) whose product equals the maximum exactly.
    // Held–Karp's value is that maximum (left-to-right products, and rounding is monotone), but not that
    // permutation: search the permutations in order, pruned by the best real-valued completion of a prefix.
    std::vector<std::size_t> positions{0};
    result.order.assign(1, start);
    for (std::size_t t : first_maximiser(m, k, end.has_value(), result.success_product, leg)) {
      positions.push_back(t + 1);
      result.order.push_back(tasks[t]);
    }
    if (end) {
      positions.push_back(end_pos);
      result.order.push_back(*end);
    }
    result.distance = measure(positions, false);
  }
  double ignored = 0.0;
  solve(true, result.shortest_order, result.shortest_distance, ignored);
  return result;
}

}  // namespace carepath::planner
