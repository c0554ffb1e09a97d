// apply_heat: one pass over the directed edges, rules 1-4 of framework-spec §4.
#include <carepath/planner/heat_map.hpp>

#include <cmath>

namespace carepath::planner {

HeatOptions heat_options(Profile profile) {
  HeatOptions o;
  if (profile == Profile::kYork2022) {
    o.numpy_rounding = true;
    o.symmetric_next_block = false;
  }
  return o;
}

void apply_heat(const core::Environment& env, std::span<const core::NodeId> predicted, core::NodeId human,
                const HeatOptions& options, core::HeatOverlay& overlay) {
  overlay.clear();
  const core::NodeId next = predicted.size() > 1 ? predicted[1] : (predicted.empty() ? human : predicted[0]);
  auto on_path = [&](core::NodeId v) {
    for (core::NodeId p : predicted) {
      if (p == v) return true;
    }
    return false;
  };
  const core::OutcomeTriple blocked{0.0, 1.0, 0.0};
  // Rounded triples may miss 1 by up to ~3e-5 (three roundings of 5e-6): accept that, as the original does.
  const double tolerance = options.numpy_rounding ? 1e-4 : core::kOutcomeSumTolerance;
  for (core::EdgeId e = 0; e < env.directed_edge_count(); ++e) {
    const auto& edge = env.edge(e);
    const bool in_u = on_path(edge.from), in_v = on_path(edge.to);
    if (edge.from == human || edge.to == human) {
      overlay.set(e, blocked);
      continue;
    }
    const bool rule4 = options.symmetric_next_block ? (edge.to == next || edge.from == next) : edge.to == next;
    if (rule4 && predicted.size() > 1) {
      overlay.set(e, blocked);
      continue;
    }
    if (!in_u && !in_v) continue;
    const double scale = in_u && in_v ? options.path_scale : options.touch_scale;
    const core::OutcomeTriple& base = edge.outcome;
    core::OutcomeTriple heated;
    if (options.numpy_rounding) {
      heated.success = numpy_round(scale * base.success, 5);
      const double lost = numpy_round((1.0 - scale) * base.success, 5);
      const double third = numpy_round(lost / 3.0, 5);
      heated.retry = base.retry + 2.0 * third;
      heated.fail = base.fail + third;
    } else {
      heated.success = scale * base.success;
      const double lost = base.success - heated.success;
      const double third = lost / 3.0;
      heated.fail = base.fail + third;
      heated.retry = 1.0 - heated.success - heated.fail;  // keeps the sum at 1
    }
    overlay.set(e, heated, tolerance);
  }
}

const Path& heat_from_human(const core::Environment& env, HumanModel& human_model, core::NodeId human,
                            std::optional<core::NodeId> task, const HeatOptions& options, core::HeatOverlay& overlay) {
  const Path& predicted = human_model.predict(human, task);
  apply_heat(env, predicted.nodes, human, options, overlay);
  return predicted;
}

}  // namespace carepath::planner
