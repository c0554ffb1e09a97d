// Internal: builds the reachable state space of a checked PRISM model with PRISM's explicit-engine semantics
// (simulator/Updater.calculateTransitions, explicit/ConstructModel): parallel composition, the DTMC's
// normalisation, duplicate MDP choices dropped, deadlocks fixed, states numbered in PRISM's sorted order.
#pragma once

#include "model_definition.hpp"

#include <carepath/mdp/prism_language.hpp>

#include <vector>

namespace carepath::mdp::prism::detail {

/// The values of every constant of `model` (file order): defined ones evaluated, undefined ones taken from
/// `given` (cast to the declared type: an int for a double constant). Throws LanguageError or
/// std::invalid_argument (a missing or mistyped value).
[[nodiscard]] std::vector<Value> constant_values(const ModelDefinition& model, const ConstantValues& given);

[[nodiscard]] BuiltModel build_model(const ModelDefinition& model, const ConstantValues& given,
                                     const BuildOptions& options);

}  // namespace carepath::mdp::prism::detail
