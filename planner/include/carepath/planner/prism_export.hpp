// PRISM-language text of a validation model in the original framework's shape (framework-spec §3.2,
// Prism.py Create_Model): one command per directed move guarded by a fixed action constant a_s<i>, the
// [end] step, and the "distance" rewards — so a user can run real PRISM on what carepath validated.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace carepath::planner {

/// One action per node 1..N (index 0 unused): the 1-based position of the chosen neighbour in the node's
/// ascending neighbour list. For a path: each path node points to its successor; every other node takes
/// action 1 (the original drew these at random; they are unreachable under the policy and change nothing).
[[nodiscard]] std::vector<std::uint32_t> policy_from_path(const core::Environment& environment,
                                                          std::span<const core::NodeId> path);

/// Writes the model. Probabilities and distances are printed in the shortest form that reads back to the
/// same double (Python's repr for these values: 0.995, 7e-05). `overlay` (optional) supplies the triples.
void write_prism_model(std::ostream& out, const core::Environment& environment, const core::HeatOverlay* overlay,
                       core::NodeId start, core::NodeId final_node, std::span<const std::uint32_t> actions,
                       const std::string& comment = {});

}  // namespace carepath::planner
