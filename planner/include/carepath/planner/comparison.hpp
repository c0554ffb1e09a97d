// Side-by-side comparison of campaigns on one home and mission (issue 21: redirect vs re-planning): per
// uncertainty level, each run's success with its 99% Wilson interval, steps, redirects, replans, holds, failures.
#pragma once

#include <carepath/planner/campaign.hpp>

#include <string>
#include <vector>

namespace carepath::planner {

struct ComparedRun {
  std::string label;  ///< e.g. the strategy's name
  CampaignResult result;
};

/// Throws std::invalid_argument naming the run (by label) whose environment content, mission, levels or episodes
/// per level differ from the first run's: such results are not comparable level by level.
void check_comparable(const std::vector<ComparedRun>& runs);

/// Labels for runs: the options that differ between them ("replan", "paper", "validate=false" ...), else
/// "run 1", "run 2", ...
[[nodiscard]] std::vector<std::string> distinguishing_labels(const std::vector<CampaignResult>& runs);

/// One row per (level, run): success %, its 99% interval, failures by kind, mean steps, and redirects, replans,
/// holds and waits per episode (estimates from the episodes, not bounds).
[[nodiscard]] std::string comparison_to_csv(const std::vector<ComparedRun>& runs);
/// Two Markdown tables (success % [99% interval] per run, with the paper's Table 1 beside it when the home is the
/// bungalow; then steps, redirects, replans and failures per run), for docs/future-work.md.
[[nodiscard]] std::string comparison_to_markdown(const std::vector<ComparedRun>& runs);
/// Success % with 99% bands (left) and redirects and replans per episode (right) against uncertainty (SVG).
[[nodiscard]] std::string comparison_to_svg(const std::vector<ComparedRun>& runs);

}  // namespace carepath::planner
