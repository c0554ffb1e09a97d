// Simulation campaigns: the paper's evaluation (Section 3, Table 1) — episodes of one mission over a list
// of uncertainty levels, multi-threaded, with each episode's stream derived from (seed, level, episode) alone
// so that results are bit-identical for any thread count and any sharding; shards merge into the whole.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/planner/executive.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/mission_generator.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::planner {

/// Slice `index` (0-based) of `count`: level by level, episodes [E*index/count, E*(index+1)/count).
struct Shard {
  std::uint32_t index = 0;
  std::uint32_t count = 1;
};

/// The most episodes per level run_campaign accepts (more is refused, naming the figure: at a million
/// episodes a second it would run for 11 days).
inline constexpr std::uint64_t kMaxEpisodes = 1'000'000'000'000;

struct CampaignOptions {
  std::vector<double> uncertainties{0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  std::uint64_t episodes = 25000;  ///< per level, before sharding
  std::uint64_t seed = 2022;
  unsigned threads = 0;  ///< 0: all hardware threads
  Shard shard;
  ExecutiveOptions executive;
  /// Called on the calling thread about five times a second while the campaign runs (episodes done, total).
  std::function<void(std::uint64_t, std::uint64_t)> progress;
};

/// Per-level counts (integers: sums and maxima over episodes, so independent of threads and order) and time.
struct LevelResult {
  double uncertainty = 0.0;
  std::uint64_t episodes = 0;
  std::uint64_t success = 0;
  std::uint64_t catastrophic = 0, stuck = 0, returns = 0, step_limit = 0;  ///< causes of failure
  std::uint64_t wait_limit = 0;  ///< cause of failure: waited wait_limit steps for the human's phase tasks
  std::uint64_t replans = 0, waits = 0, events = 0;  ///< re-orderings around the human, wait steps, task events
  std::uint64_t episodes_with_redirect = 0;          ///< Table 1's "Total Redirects"
  std::uint64_t redirects = 0;                       ///< redirect requests in all episodes
  std::uint64_t max_redirects = 0;                   ///< Table 1's "Max Redirect Requests"
  std::uint64_t steps = 0, holds = 0, validations = 0, distance_chosen = 0;
  /// Episodes and successes by number of redirects (index = redirects in the episode).
  std::vector<std::uint64_t> episodes_by_redirects, success_by_redirects;
  /// kSafeListPerRun: episodes 0..k-1 began with entries left in the run's safe list (played in order).
  std::uint64_t safe_list_episodes = 0;
  double seconds = 0.0;  ///< thread time spent on this level (not reproducible; not compared by merge)

  [[nodiscard]] std::uint64_t failed() const noexcept { return episodes - success; }
  [[nodiscard]] double success_percent() const noexcept { return percent(success); }
  [[nodiscard]] double redirect_percent() const noexcept { return percent(episodes_with_redirect); }
  [[nodiscard]] double failure_percent() const noexcept { return percent(failed()); }
  [[nodiscard]] double mean_steps() const noexcept {
    return episodes == 0 ? 0.0 : static_cast<double>(steps) / static_cast<double>(episodes);
  }
  /// Adds another slice of the same level (counts summed, maxima taken).
  void add(const LevelResult& other);

 private:
  [[nodiscard]] double percent(std::uint64_t k) const noexcept {
    return episodes == 0 ? 0.0 : 100.0 * static_cast<double>(k) / static_cast<double>(episodes);
  }
};

struct CampaignResult {
  std::string environment;       ///< the environment's name
  std::string environment_hash;  ///< core::environment_content_hash: SHA-256 of its canonical text
  std::string version;           ///< carepath's version (kVersion) and source commit that ran the campaign
  std::string commit;
  /// Where the environment came from, for citing (the CLI sets them; not compared by merge, which compares
  /// the content hash): the file as given and the SHA-256 of its bytes (what `sha256sum FILE` prints).
  std::string environment_file, environment_file_sha256;
  MissionSpec mission;
  ExecutiveOptions executive;
  std::uint64_t seed = 0;
  std::uint64_t episodes = 0;  ///< per level, before sharding
  std::uint32_t shard_count = 1;
  std::vector<std::uint32_t> shards;  ///< the shard indices this result holds (ascending)
  std::vector<LevelResult> levels;
  unsigned threads = 0;
  double wall_seconds = 0.0;  ///< for merged results: the sum over the parts

  [[nodiscard]] bool complete() const noexcept { return shards.size() == shard_count; }
  [[nodiscard]] std::uint64_t total_episodes() const noexcept;
  [[nodiscard]] std::uint64_t total_steps() const noexcept;
  [[nodiscard]] std::uint64_t total_validations() const noexcept;
};

/// The episodes of `shard` at every level. Throws std::invalid_argument for bad options (no level, a level
/// outside [0, 1], a bad shard, unknown mission nodes).
[[nodiscard]] CampaignResult run_campaign(const core::Environment& environment, const MissionSpec& mission,
                                          const CampaignOptions& options);

/// A campaign over `count` random missions (planner::random_mission(environment, missions, mission_seed, i) for
/// i = 0..count-1): each mission runs options.episodes episodes per level with the campaign seed options.seed + i,
/// and the levels' counts are pooled (summed, maxima taken), so a level's success rate is over missions and
/// episodes alike. The result's mission is named after the generator and its options (merge and compare treat two
/// such results as one campaign only when every generator option is the same); `episodes` is per mission.
/// Throws std::invalid_argument as run_campaign and random_mission do, or for count 0.
[[nodiscard]] CampaignResult run_random_mission_campaign(const core::Environment& environment,
                                                         const RandomMissionOptions& missions,
                                                         std::uint64_t mission_seed, std::uint32_t count,
                                                         const CampaignOptions& options);

/// Episode `episode` of level `uncertainty` exactly as the campaign with `seed` runs it, with its trace.
EpisodeResult replay_episode(const core::Environment& environment, const MissionSpec& mission,
                             const ExecutiveOptions& options, std::uint64_t seed, double uncertainty,
                             std::uint64_t episode, std::vector<TraceStep>* trace);

/// Combines shards of one campaign (same environment content, mission, options, seed, episodes, shard count,
/// levels, carepath version and commit; no shard twice) into the result one run of those shards gives. Throws
/// std::invalid_argument naming `sources[i]`, the field that differs and both values.
[[nodiscard]] CampaignResult merge_campaigns(const std::vector<CampaignResult>& parts,
                                             const std::vector<std::string>& sources);

/// `options` with one field set by its name in the JSON form ("plan_before_human_moves", "heat_touch_scale",
/// ...; see docs/cli.md) to `value` (true/false, a number, or a rule name). Throws std::invalid_argument for an
/// unknown name or a value of the wrong kind.
[[nodiscard]] ExecutiveOptions with_option(const ExecutiveOptions& options, std::string_view name,
                                           std::string_view value);

inline constexpr std::string_view kCampaignFormat = "carepath-campaign/2";

/// JSON (kCampaignFormat): configuration (with the environment's content hash and carepath's version and
/// commit), provenance, shards (numbered 1..N as on the command line), and `levels` with every count; see
/// docs/formats.md.
[[nodiscard]] std::string campaign_to_json(const CampaignResult& result);
/// Reads campaign_to_json's output; throws std::invalid_argument "source: field: what is wrong".
[[nodiscard]] CampaignResult campaign_from_json(std::string_view text, std::string_view source);
/// True when the campaign is what Table 1 was: profile york2022 with validation off, on the environment named
/// bungalow, with Table 1's mission (kTable1Mission, in any order). Only such results are compared with it.
[[nodiscard]] bool reproduces_table1(const CampaignResult& result);

/// One row per level with Table 1's columns, the causes of failure, and the 99% intervals of success and
/// failure (Wilson; an estimate's interval, not sound bounds).
[[nodiscard]] std::string campaign_to_csv(const CampaignResult& result);
/// Success %, failure % and redirect % against uncertainty with 99% interval bands (SVG), and the paper's
/// Table 1 beside them when the result reproduces it (reproduces_table1).
[[nodiscard]] std::string campaign_to_svg(const CampaignResult& result);

}  // namespace carepath::planner
