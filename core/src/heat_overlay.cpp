// HeatOverlay: a copy of the base triples, overwritten per heated edge, restored by clear().
#include <carepath/core/heat_overlay.hpp>

#include <cmath>

namespace carepath::core {

HeatOverlay::HeatOverlay(const Environment& environment)
    : environment_(&environment),
      outcome_(environment.directed_edge_count()),
      heated_(environment.directed_edge_count(), 0) {
  for (std::size_t i = 0; i < outcome_.size(); ++i) outcome_[i] = environment.edges()[i].outcome;
  touched_.reserve(outcome_.size());
}

bool HeatOverlay::set(EdgeId edge, const OutcomeTriple& outcome, double sum_tolerance) noexcept {
  auto in_unit = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  if (edge >= outcome_.size() || !in_unit(outcome.success) || !in_unit(outcome.retry) || !in_unit(outcome.fail) ||
      !(std::abs(outcome.success + outcome.retry + outcome.fail - 1.0) <= sum_tolerance)) {
    return false;
  }
  if (heated_[edge] == 0) {
    heated_[edge] = 1;
    touched_.push_back(edge);  // capacity reserved: never allocates
  }
  outcome_[edge] = outcome;
  return true;
}

void HeatOverlay::clear() noexcept {
  for (EdgeId e : touched_) {
    outcome_[e] = environment_->edge(e).outcome;
    heated_[e] = 0;
  }
  touched_.clear();
}

}  // namespace carepath::core
