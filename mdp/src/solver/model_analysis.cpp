// ModelAnalysis: the per-model state the solver keeps across queries (analysis_state.hpp).
#include <carepath/mdp/model_analysis.hpp>

#include "analysis_state.hpp"

namespace carepath::mdp {

ModelAnalysis::ModelAnalysis(const Model& model) : model_(&model), state_(std::make_unique<detail::AnalysisState>()) {}
ModelAnalysis::~ModelAnalysis() = default;
ModelAnalysis::ModelAnalysis(ModelAnalysis&&) noexcept = default;
ModelAnalysis& ModelAnalysis::operator=(ModelAnalysis&&) noexcept = default;

const ModelAnalysis::Counters& ModelAnalysis::counters() const noexcept {
  return state_->counters;
}

void ModelAnalysis::clear() {
  state_->clear();
}

}  // namespace carepath::mdp
