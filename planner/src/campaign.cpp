// run_campaign (threads over chunks of episodes), merge_campaigns, and the JSON / CSV / SVG forms of a result.
#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/campaign.hpp>
#include <carepath/planner/table1.hpp>
#include <carepath/version.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace carepath::planner {

void LevelResult::add(const LevelResult& o) {
  episodes += o.episodes;
  success += o.success;
  catastrophic += o.catastrophic;
  stuck += o.stuck;
  returns += o.returns;
  step_limit += o.step_limit;
  wait_limit += o.wait_limit;
  replans += o.replans;
  waits += o.waits;
  events += o.events;
  episodes_with_redirect += o.episodes_with_redirect;
  redirects += o.redirects;
  max_redirects = std::max(max_redirects, o.max_redirects);
  steps += o.steps;
  holds += o.holds;
  validations += o.validations;
  distance_chosen += o.distance_chosen;
  auto add_vector = [](std::vector<std::uint64_t>& into, const std::vector<std::uint64_t>& from) {
    if (into.size() < from.size()) into.resize(from.size(), 0);
    for (std::size_t i = 0; i < from.size(); ++i) into[i] += from[i];
  };
  add_vector(episodes_by_redirects, o.episodes_by_redirects);
  add_vector(success_by_redirects, o.success_by_redirects);
  seconds += o.seconds;
  safe_list_episodes = std::max(safe_list_episodes, o.safe_list_episodes);
}

namespace {

void record(LevelResult& level, const EpisodeResult& e) {
  ++level.episodes;
  switch (e.outcome) {
    case EpisodeOutcome::kSuccess:
      ++level.success;
      break;
    case EpisodeOutcome::kCatastrophic:
      ++level.catastrophic;
      break;
    case EpisodeOutcome::kStuck:
      ++level.stuck;
      break;
    case EpisodeOutcome::kReturns:
      ++level.returns;
      break;
    case EpisodeOutcome::kStepLimit:
      ++level.step_limit;
      break;
    case EpisodeOutcome::kWaitLimit:
      ++level.wait_limit;
      break;
  }
  level.replans += e.replans;
  level.waits += e.waits;
  level.events += e.events;
  if (e.redirects > 0) ++level.episodes_with_redirect;
  level.redirects += e.redirects;
  level.max_redirects = std::max<std::uint64_t>(level.max_redirects, e.redirects);
  level.steps += e.steps;
  level.holds += e.holds;
  level.validations += e.validations;
  level.distance_chosen += e.distance_chosen;
  if (level.episodes_by_redirects.size() <= e.redirects) {
    level.episodes_by_redirects.resize(e.redirects + 1, 0);
    level.success_by_redirects.resize(e.redirects + 1, 0);
  }
  ++level.episodes_by_redirects[e.redirects];
  if (e.success()) ++level.success_by_redirects[e.redirects];
}

std::pair<std::uint64_t, std::uint64_t> shard_range(std::uint64_t episodes, const Shard& shard) {
  return {episodes * shard.index / shard.count, episodes * (shard.index + 1) / shard.count};
}

// Mission nodes are checked by the Executive constructor (run_campaign builds its executives first).
void check_options(const CampaignOptions& o) {
  if (o.uncertainties.empty()) throw std::invalid_argument("no uncertainty level given");
  for (double u : o.uncertainties) {
    if (!(u >= 0.0 && u <= 1.0)) throw std::invalid_argument(fmt::format("uncertainty {} is outside [0, 1]", u));
  }
  if (o.episodes > kMaxEpisodes) {
    throw std::invalid_argument(
        fmt::format("{} episodes per level: more than the {} a campaign may run", o.episodes, kMaxEpisodes));
  }
  if (o.shard.count == 0 || o.shard.index >= o.shard.count) {
    throw std::invalid_argument(fmt::format("shard {}/{} does not exist", o.shard.index + 1, o.shard.count));
  }
}

}  // namespace

std::uint64_t CampaignResult::total_episodes() const noexcept {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.episodes;
  return n;
}
std::uint64_t CampaignResult::total_steps() const noexcept {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.steps;
  return n;
}
std::uint64_t CampaignResult::total_validations() const noexcept {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.validations;
  return n;
}

EpisodeResult replay_episode(const core::Environment& env, const MissionSpec& mission, const ExecutiveOptions& options,
                             std::uint64_t seed, double uncertainty, std::uint64_t episode,
                             std::vector<TraceStep>* trace) {
  Executive executive(env, mission, options);
  if (redirect_targets_at(options.redirect_targets, uncertainty) == RedirectTargets::kSafeListPerRun) {
    // The run's shared safe list as the earlier episodes left it (they matter only until it is empty).
    executive.reset_safe_list();
    for (std::uint64_t e = 0; e < episode && !executive.safe_list_empty(); ++e) {
      PhiloxStream stream(seed, uncertainty, e);
      (void)executive.run(uncertainty, stream);
    }
  }
  PhiloxStream stream(seed, uncertainty, episode);
  return executive.run(uncertainty, stream, trace);
}

namespace {

/// Runs work(thread, item) for items 0..count-1 on `threads` threads (the calling thread reporting progress
/// while `progress` is set); rethrows the first exception. A progress call that throws cancels the run: no
/// thread starts another item, and its exception is the one rethrown (how a Python callback or Ctrl-C stops
/// a campaign).
void parallel_items(unsigned threads, std::uint64_t count, const std::function<void(unsigned, std::uint64_t)>& work,
                    const std::function<void()>& progress) {
  std::atomic<std::uint64_t> next{0};
  auto loop = [&](unsigned t) {
    for (std::uint64_t i = next.fetch_add(1, std::memory_order_relaxed); i < count;
         i = next.fetch_add(1, std::memory_order_relaxed)) {
      work(t, i);
    }
  };
  std::vector<std::future<void>> running;
  for (unsigned t = 1; t < threads; ++t) running.push_back(std::async(std::launch::async, loop, t));
  std::exception_ptr error;
  if (progress) {
    auto own = std::async(std::launch::async, loop, 0u);
    while (own.wait_for(std::chrono::milliseconds(200)) != std::future_status::ready) {
      try {
        progress();
      } catch (...) {
        error = std::current_exception();
        next.store(count, std::memory_order_relaxed);  // no further items; the running ones finish
        break;
      }
    }
    running.push_back(std::move(own));
  } else {
    loop(0);
  }
  for (auto& f : running) {
    try {
      f.get();
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace

CampaignResult run_campaign(const core::Environment& env, const MissionSpec& mission, const CampaignOptions& o) {
  check_options(o);
  const auto start = std::chrono::steady_clock::now();
  // Not a structured binding: the lambdas below capture these, which clang 14 refuses for bindings.
  const std::pair<std::uint64_t, std::uint64_t> range = shard_range(o.episodes, o.shard);
  const std::uint64_t first = range.first;
  const std::uint64_t last = range.second;
  const std::size_t level_count = o.uncertainties.size();
  const std::uint64_t total = (last - first) * level_count;

  unsigned threads = o.threads != 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = std::max(1u, std::min(threads, 256u));
  // Executives are built here, so that bad input throws on the calling thread.
  std::vector<Executive> executives;
  executives.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) executives.emplace_back(env, mission, o.executive);

  std::vector<std::vector<LevelResult>> partial(threads, std::vector<LevelResult>(level_count));
  std::atomic<std::uint64_t> done{0};
  const std::function<void()> progress =
      o.progress ? std::function<void()>([&] { o.progress(done.load(std::memory_order_relaxed), total); })
                 : std::function<void()>();
  auto run_range = [&](unsigned t, std::size_t level, std::uint64_t begin, std::uint64_t end, bool until_list_empty) {
    Executive& executive = executives[t];
    const double u = o.uncertainties[level];
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t e = begin;
    for (; e < end && !(until_list_empty && executive.safe_list_empty()); ++e) {
      PhiloxStream stream(o.seed, u, e);
      const EpisodeResult r = executive.run(u, stream);
      if (e >= first && e < last) {
        record(partial[t][level], r);
        done.fetch_add(1, std::memory_order_relaxed);
      }
    }
    partial[t][level].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return e;
  };

  // Phase 1 (kSafeListPerRun only): each level's episodes in order from 0 while its run's safe list has
  // entries — the only episodes that depend on earlier ones. Every shard replays this prefix.
  std::vector<std::uint64_t> independent_from(level_count, 0);
  std::vector<std::size_t> per_run_levels;
  for (std::size_t l = 0; l < level_count; ++l) {
    if (redirect_targets_at(o.executive.redirect_targets, o.uncertainties[l]) == RedirectTargets::kSafeListPerRun) {
      per_run_levels.push_back(l);
    }
  }
  if (!per_run_levels.empty()) {
    parallel_items(
        threads, per_run_levels.size(),
        [&](unsigned t, std::uint64_t i) {
          const std::size_t level = per_run_levels[static_cast<std::size_t>(i)];
          executives[t].reset_safe_list();
          independent_from[level] = run_range(t, level, 0, last, true);
          executives[t].exhaust_safe_list();
        },
        progress);
  }

  // Phase 2: the shard's remaining episodes of every level, in chunks over the threads.
  struct Chunk {
    std::size_t level;
    std::uint64_t begin, end;
  };
  // Chunks are numbered, not listed: their count grows with the episodes, and a list of them was memory
  // sized by --episodes (3 GB before std::bad_alloc at 2^64 - 1).
  constexpr std::uint64_t kChunk = 64;
  std::vector<std::uint64_t> chunks_before(level_count + 1, 0);  // chunks of the levels before level l
  for (std::size_t l = 0; l < level_count; ++l) {
    const std::uint64_t begin = std::max(first, independent_from[l]);
    chunks_before[l + 1] = chunks_before[l] + (begin < last ? (last - begin + kChunk - 1) / kChunk : 0);
  }
  auto chunk_at = [&](std::uint64_t i) {
    const auto l = static_cast<std::size_t>(std::upper_bound(chunks_before.begin(), chunks_before.end(), i) -
                                            chunks_before.begin() - 1);
    const std::uint64_t b = std::max(first, independent_from[l]) + (i - chunks_before[l]) * kChunk;
    return Chunk{l, b, last - b > kChunk ? b + kChunk : last};
  };
  parallel_items(
      threads, chunks_before[level_count],
      [&](unsigned t, std::uint64_t i) {
        const Chunk c = chunk_at(i);
        run_range(t, c.level, c.begin, c.end, false);
      },
      progress);
  if (o.progress) o.progress(total, total);

  CampaignResult r;
  r.environment = env.name();
  r.environment_hash = core::environment_content_hash(env);
  r.version = kVersion;
  r.commit = source_commit();
  r.mission = mission;
  r.executive = o.executive;
  r.seed = o.seed;
  r.episodes = o.episodes;
  r.shard_count = o.shard.count;
  r.shards = {o.shard.index};
  r.threads = threads;
  r.levels.resize(level_count);
  for (std::size_t l = 0; l < level_count; ++l) {
    r.levels[l].uncertainty = o.uncertainties[l];
    for (unsigned t = 0; t < threads; ++t) r.levels[l].add(partial[t][l]);
    r.levels[l].safe_list_episodes = independent_from[l];
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

CampaignResult run_random_mission_campaign(const core::Environment& env, const RandomMissionOptions& missions,
                                           std::uint64_t mission_seed, std::uint32_t count, const CampaignOptions& o) {
  if (count == 0) throw std::invalid_argument("a campaign over random missions needs at least one mission");
  std::vector<MissionSpec> specs;
  specs.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i)
    specs.push_back(mission_spec(random_mission(env, missions, mission_seed, i)));
  const auto start = std::chrono::steady_clock::now();
  CampaignResult pooled;
  for (std::uint32_t i = 0; i < count; ++i) {
    CampaignOptions one = o;
    one.seed = o.seed + i;
    if (o.progress) {
      one.progress = [&, i](std::uint64_t done, std::uint64_t total) {
        o.progress(static_cast<std::uint64_t>(i) * total + done, static_cast<std::uint64_t>(count) * total);
      };
    }
    CampaignResult r = run_campaign(env, specs[i], one);
    if (i == 0) {
      pooled = std::move(r);
      continue;
    }
    for (std::size_t l = 0; l < pooled.levels.size(); ++l) pooled.levels[l].add(r.levels[l]);
  }
  pooled.seed = o.seed;
  pooled.mission = MissionSpec{};
  pooled.mission.name = fmt::format(
      "random missions {}..{} (random_mission seed {}: tasks {}, unordered_rate {}, max_unordered {}, human_rate "
      "{}, max_human {}, {}; campaign seed {} + i)",
      0, count - 1, mission_seed, missions.tasks, missions.unordered_rate, missions.max_unordered, missions.human_rate,
      missions.max_human, missions.distinct ? "distinct" : "with replacement", o.seed);
  pooled.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return pooled;
}

// ---------------------------------------------------------------------------------------------- JSON

namespace {

using Json = nlohmann::ordered_json;

Json options_to_json(const ExecutiveOptions& o) {
  return Json{{"profile", profile_name(o.profile)},
              {"validate", o.validate},
              {"move_threshold", o.move_threshold},
              {"hold_limit", o.hold_limit},
              {"redirect_after_holds", o.redirect_after_holds},
              {"heat_path_scale", o.heat.path_scale},
              {"heat_touch_scale", o.heat.touch_scale},
              {"heat_numpy_rounding", o.heat.numpy_rounding},
              {"heat_symmetric_next_block", o.heat.symmetric_next_block},
              {"redirect_targets", redirect_targets_name(o.redirect_targets)},
              {"plan_before_human_moves", o.plan_before_human_moves},
              {"task_done_on_any_arrival", o.task_done_on_any_arrival},
              {"consecutive_return_limit", o.consecutive_return_limit},
              {"round_draw", o.round_draw},
              {"max_steps", o.max_steps},
              {"strategy", hold_strategy_name(o.strategy)},
              {"wait_limit", o.wait_limit},
              {"validate_on_base_map", o.rules.validate_on_base_map},
              {"selection_rounding_digits", o.rules.selection_rounding_digits},
              {"keep_distance_on_ties", o.rules.keep_distance_on_ties},
              {"shorter_path_on_ties", o.rules.shorter_path_on_ties},
              {"later_leg_write_wins", o.rules.later_leg_write_wins},
              {"legs_by_rounded_product", o.rules.legs_by_rounded_product},
              {"first_maximum_in_permutation_order", o.rules.first_maximum_in_permutation_order},
              {"leg_success_digits", o.rules.leg_success_digits},
              {"leg_distance_digits", o.rules.leg_distance_digits},
              {"probability_search", probability_search_name(o.rules.probability_search)}};
}

/// One phase without events keeps the form of earlier results ({name, tasks, end}) so they still merge.
Json mission_to_json(const MissionSpec& m) {
  if (m.single_phase()) return Json{{"name", m.name}, {"tasks", m.tasks}, {"end", m.end}};
  Json j = Json::parse(core::mission_phases_to_json(m.all_phases(), m.events));
  j["name"] = m.name;
  return j;
}

Json configuration_to_json(const CampaignResult& r) {
  return Json{{"environment", Json{{"name", r.environment}, {"content_sha256", r.environment_hash}}},
              {"carepath", Json{{"version", r.version}, {"commit", r.commit}}},
              {"mission", mission_to_json(r.mission)},
              {"options", options_to_json(r.executive)},
              {"seed", r.seed},
              {"episodes_per_level", r.episodes},
              {"shard_count", r.shard_count}};
}

/// The Wilson interval of a level's success rate at critical value z, in percent: an estimate from its
/// episodes (95% in the JSON beside 99%, the campaign plot's bands).
Json success_interval(const LevelResult& l, double z) {
  const auto [low, high] = wilson_interval(static_cast<double>(l.success), static_cast<double>(l.episodes), z);
  return Json::array({100.0 * low, 100.0 * high});
}

Json level_to_json(const LevelResult& l) {
  return Json{{"uncertainty", l.uncertainty},
              {"episodes", l.episodes},
              {"success", l.success},
              {"failed", l.failed()},
              {"success_percent", l.success_percent()},
              {"success_percent_ci95", success_interval(l, kZ95)},
              {"success_percent_ci99", success_interval(l, kZ99)},
              {"catastrophic", l.catastrophic},
              {"stuck", l.stuck},
              {"returns", l.returns},
              {"step_limit", l.step_limit},
              {"wait_limit", l.wait_limit},
              {"episodes_with_redirect", l.episodes_with_redirect},
              {"redirect_percent", l.redirect_percent()},
              {"max_redirects", l.max_redirects},
              {"redirects", l.redirects},
              {"steps", l.steps},
              {"mean_steps", l.mean_steps()},
              {"holds", l.holds},
              {"validations", l.validations},
              {"distance_chosen", l.distance_chosen},
              {"replans", l.replans},
              {"waits", l.waits},
              {"events", l.events},
              {"episodes_by_redirects", l.episodes_by_redirects},
              {"success_by_redirects", l.success_by_redirects},
              {"safe_list_episodes", l.safe_list_episodes},
              {"seconds", l.seconds}};
}

/// Field access with errors that say where: "source: levels[3].success: missing".
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}
  [[noreturn]] void fail(const std::string& where, std::string_view what) const {
    throw std::invalid_argument(fmt::format("{}: {}: {}", source_, where, what));
  }
  const Json& field(const Json& object, const std::string& where, const char* key) const {
    if (!object.is_object()) fail(where, "not an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(where.empty() ? key : where + "." + key, "missing");
    return *it;
  }
  template <typename T>
  T get(const Json& object, const std::string& where, const char* key) const {
    const Json& v = field(object, where, key);
    const std::string at = where.empty() ? key : where + "." + key;
    if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) fail(at, "not true/false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!v.is_string()) fail(at, "not a string");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v.is_number()) fail(at, "not a number");
    } else if constexpr (std::is_signed_v<T>) {
      if (!v.is_number_integer()) fail(at, "not an integer");
      if (v.get<std::int64_t>() > std::numeric_limits<T>::max() ||
          v.get<std::int64_t>() < std::numeric_limits<T>::min()) {
        fail(at, "out of range");
      }
    } else {
      if (!v.is_number_unsigned()) fail(at, "not a non-negative integer");
      if (v.get<std::uint64_t>() > std::numeric_limits<T>::max()) fail(at, "too large");
    }
    return v.get<T>();
  }
  std::vector<std::uint64_t> counts(const Json& object, const std::string& where, const char* key) const {
    const Json& v = field(object, where, key);
    if (!v.is_array()) fail(where + "." + key, "not a list");
    std::vector<std::uint64_t> out;
    for (const auto& x : v) {
      if (!x.is_number_unsigned()) fail(where + "." + key, "not a list of non-negative integers");
      out.push_back(x.get<std::uint64_t>());
    }
    return out;
  }

 private:
  std::string_view source_;
};

ExecutiveOptions options_from_json(const Reader& in, const Json& j, const std::string& at) {
  ExecutiveOptions o;
  const auto profile = parse_profile(in.get<std::string>(j, at, "profile"));
  if (!profile) in.fail(at + ".profile", "not paper or york2022");
  o.profile = *profile;
  o.validate = in.get<bool>(j, at, "validate");
  o.move_threshold = in.get<double>(j, at, "move_threshold");
  o.hold_limit = in.get<std::uint32_t>(j, at, "hold_limit");
  o.redirect_after_holds = in.get<std::uint32_t>(j, at, "redirect_after_holds");
  o.heat.path_scale = in.get<double>(j, at, "heat_path_scale");
  o.heat.touch_scale = in.get<double>(j, at, "heat_touch_scale");
  o.heat.numpy_rounding = in.get<bool>(j, at, "heat_numpy_rounding");
  o.heat.symmetric_next_block = in.get<bool>(j, at, "heat_symmetric_next_block");
  const auto targets = parse_redirect_targets(in.get<std::string>(j, at, "redirect_targets"));
  if (!targets) in.fail(at + ".redirect_targets", "unknown rule");
  o.redirect_targets = *targets;
  o.plan_before_human_moves = in.get<bool>(j, at, "plan_before_human_moves");
  o.task_done_on_any_arrival = in.get<bool>(j, at, "task_done_on_any_arrival");
  o.consecutive_return_limit = in.get<std::uint32_t>(j, at, "consecutive_return_limit");
  o.round_draw = in.get<bool>(j, at, "round_draw");
  o.max_steps = in.get<std::uint32_t>(j, at, "max_steps");
  // Options added after the format: files written before them have none, and get the defaults.
  auto optional = [&](const char* key) { return j.is_object() && j.contains(key); };
  if (optional("strategy")) {  // results written before the strategies were options have none: redirect
    const auto strategy = parse_hold_strategy(in.get<std::string>(j, at, "strategy"));
    if (!strategy) in.fail(at + ".strategy", "not redirect, replan or replan-then-redirect");
    o.strategy = *strategy;
  }
  if (optional("wait_limit")) o.wait_limit = in.get<std::uint32_t>(j, at, "wait_limit");
  // The profile rules: files written before they were options have none, and get the profile's.
  o.rules = profile_rules(o.profile);
  if (optional("validate_on_base_map")) o.rules.validate_on_base_map = in.get<bool>(j, at, "validate_on_base_map");
  if (optional("selection_rounding_digits"))
    o.rules.selection_rounding_digits = in.get<int>(j, at, "selection_rounding_digits");
  if (optional("keep_distance_on_ties")) o.rules.keep_distance_on_ties = in.get<bool>(j, at, "keep_distance_on_ties");
  if (optional("shorter_path_on_ties")) o.rules.shorter_path_on_ties = in.get<bool>(j, at, "shorter_path_on_ties");
  if (optional("later_leg_write_wins")) o.rules.later_leg_write_wins = in.get<bool>(j, at, "later_leg_write_wins");
  if (optional("legs_by_rounded_product"))
    o.rules.legs_by_rounded_product = in.get<bool>(j, at, "legs_by_rounded_product");
  if (optional("first_maximum_in_permutation_order"))
    o.rules.first_maximum_in_permutation_order = in.get<bool>(j, at, "first_maximum_in_permutation_order");
  if (optional("leg_success_digits")) o.rules.leg_success_digits = in.get<int>(j, at, "leg_success_digits");
  if (optional("leg_distance_digits")) o.rules.leg_distance_digits = in.get<int>(j, at, "leg_distance_digits");
  if (optional("probability_search")) {
    const auto search = parse_probability_search(in.get<std::string>(j, at, "probability_search"));
    if (!search) in.fail(at + ".probability_search", "not dijkstra or label-correcting");
    o.rules.probability_search = *search;
  }
  return o;
}

}  // namespace

ExecutiveOptions with_option(const ExecutiveOptions& options, std::string_view name, std::string_view value) {
  Json j = options_to_json(options);
  const std::string key(name);
  if (!j.contains(key)) {
    std::vector<std::string> names;
    for (auto it = j.begin(); it != j.end(); ++it) names.push_back(it.key());
    throw std::invalid_argument(fmt::format("--set {}: no such option (options: {})", key, fmt::join(names, ", ")));
  }
  Json v;
  if (j[key].is_string()) {
    v = std::string(value);
  } else {
    try {
      v = Json::parse(value);
    } catch (const nlohmann::json::parse_error&) {
      throw std::invalid_argument(fmt::format("--set {}={}: not a value (true/false or a number)", key, value));
    }
  }
  const bool kind_ok = j[key].is_boolean()           ? v.is_boolean()
                       : j[key].is_number_unsigned() ? v.is_number_unsigned()
                       : j[key].is_number()          ? v.is_number()
                                                     : v.is_string();
  if (!kind_ok)
    throw std::invalid_argument(fmt::format("--set {}={}: expected a value like {}", key, value, j[key].dump()));
  j[key] = v;
  const Reader in("--set");
  return options_from_json(in, j, "options");
}

std::string campaign_to_json(const CampaignResult& r) {
  Json levels = Json::array();
  for (const auto& l : r.levels) levels.push_back(level_to_json(l));
  std::vector<std::uint32_t> shards;  // 1-based, as --shard K/N names them
  for (std::uint32_t s : r.shards) shards.push_back(s + 1);
  Json out{{"format", kCampaignFormat},
           {"configuration", configuration_to_json(r)},
           {"provenance",
            Json{{"environment_file", r.environment_file}, {"environment_file_sha256", r.environment_file_sha256}}},
           {"shards", shards},
           {"complete", r.complete()},
           {"threads", r.threads},
           {"wall_seconds", r.wall_seconds},
           {"episodes", r.total_episodes()},
           {"steps", r.total_steps()},
           {"validations", r.total_validations()},
           {"levels", std::move(levels)}};
  return out.dump(2) + "\n";
}

CampaignResult campaign_from_json(std::string_view text, std::string_view source) {
  const Reader in(source);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not JSON: {}", source, e.what()));
  }
  const std::string format = in.get<std::string>(j, "", "format");
  if (format == "carepath-campaign/1") {
    in.fail("format",
            "carepath-campaign/1 was written by an older carepath and records neither the environment's "
            "content nor the version that ran it: run the campaign again");
  }
  if (format != kCampaignFormat) in.fail("format", fmt::format("'{}' is not {}", format, kCampaignFormat));
  CampaignResult r;
  const Json& c = in.field(j, "", "configuration");
  const Json& environment = in.field(c, "configuration", "environment");
  r.environment = in.get<std::string>(environment, "configuration.environment", "name");
  r.environment_hash = in.get<std::string>(environment, "configuration.environment", "content_sha256");
  const Json& carepath = in.field(c, "configuration", "carepath");
  r.version = in.get<std::string>(carepath, "configuration.carepath", "version");
  r.commit = in.get<std::string>(carepath, "configuration.carepath", "commit");
  const Json& provenance = in.field(j, "", "provenance");
  r.environment_file = in.get<std::string>(provenance, "provenance", "environment_file");
  r.environment_file_sha256 = in.get<std::string>(provenance, "provenance", "environment_file_sha256");
  const Json& m = in.field(c, "configuration", "mission");
  r.mission.name = in.get<std::string>(m, "configuration.mission", "name");
  if (m.is_object() && m.contains("phases")) {
    Json phases_and_events{{"phases", m["phases"]}, {"events", m.contains("events") ? m["events"] : Json::array()}};
    try {
      core::mission_phases_from_json(phases_and_events.dump(), std::string(source) + ": configuration.mission",
                                     r.mission.phases, r.mission.events);
    } catch (const core::EnvironmentError& e) {
      throw std::invalid_argument(e.what());
    }
  } else {
    for (auto t : in.counts(m, "configuration.mission", "tasks"))
      r.mission.tasks.push_back(static_cast<core::NodeId>(t));
    r.mission.end = in.get<core::NodeId>(m, "configuration.mission", "end");
  }
  r.executive = options_from_json(in, in.field(c, "configuration", "options"), "configuration.options");
  r.seed = in.get<std::uint64_t>(c, "configuration", "seed");
  r.episodes = in.get<std::uint64_t>(c, "configuration", "episodes_per_level");
  r.shard_count = in.get<std::uint32_t>(c, "configuration", "shard_count");
  if (r.shard_count == 0) in.fail("configuration.shard_count", "must be at least 1");
  for (auto s : in.counts(j, "", "shards")) {
    if (s < 1 || s > r.shard_count)
      in.fail("shards", fmt::format("shard {} is not in 1..{} (shard_count)", s, r.shard_count));
    r.shards.push_back(static_cast<std::uint32_t>(s - 1));
  }
  r.threads = in.get<unsigned>(j, "", "threads");
  r.wall_seconds = in.get<double>(j, "", "wall_seconds");
  const Json& levels = in.field(j, "", "levels");
  if (!levels.is_array() || levels.empty()) in.fail("levels", "not a non-empty list");
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const std::string at = fmt::format("levels[{}]", i);
    const Json& lj = levels[i];
    LevelResult l;
    l.uncertainty = in.get<double>(lj, at, "uncertainty");
    l.episodes = in.get<std::uint64_t>(lj, at, "episodes");
    l.success = in.get<std::uint64_t>(lj, at, "success");
    l.catastrophic = in.get<std::uint64_t>(lj, at, "catastrophic");
    l.stuck = in.get<std::uint64_t>(lj, at, "stuck");
    l.returns = in.get<std::uint64_t>(lj, at, "returns");
    l.step_limit = in.get<std::uint64_t>(lj, at, "step_limit");
    l.episodes_with_redirect = in.get<std::uint64_t>(lj, at, "episodes_with_redirect");
    l.redirects = in.get<std::uint64_t>(lj, at, "redirects");
    l.max_redirects = in.get<std::uint64_t>(lj, at, "max_redirects");
    l.steps = in.get<std::uint64_t>(lj, at, "steps");
    l.holds = in.get<std::uint64_t>(lj, at, "holds");
    l.validations = in.get<std::uint64_t>(lj, at, "validations");
    l.distance_chosen = in.get<std::uint64_t>(lj, at, "distance_chosen");
    l.episodes_by_redirects = in.counts(lj, at, "episodes_by_redirects");
    l.success_by_redirects = in.counts(lj, at, "success_by_redirects");
    l.seconds = in.get<double>(lj, at, "seconds");
    l.safe_list_episodes = in.get<std::uint64_t>(lj, at, "safe_list_episodes");
    // Counts added with the strategies and phases (issue 21); earlier results have none, so 0.
    for (auto [key, field] : {std::pair{"wait_limit", &l.wait_limit}, std::pair{"replans", &l.replans},
                              std::pair{"waits", &l.waits}, std::pair{"events", &l.events}}) {
      if (lj.is_object() && lj.contains(key)) *field = in.get<std::uint64_t>(lj, at, key);
    }
    if (l.success + l.catastrophic + l.stuck + l.returns + l.step_limit + l.wait_limit != l.episodes) {
      in.fail(at, "success and the causes of failure do not add up to episodes");
    }
    if (in.get<std::uint64_t>(lj, at, "failed") != l.failed()) in.fail(at + ".failed", "is not episodes - success");
    if (l.episodes_by_redirects.size() != l.success_by_redirects.size()) {
      in.fail(at, "episodes_by_redirects and success_by_redirects differ in length");
    }
    r.levels.push_back(std::move(l));
  }
  return r;
}

namespace {
/// The first leaf where two JSON values differ: its path ("configuration.environment.content_sha256") and both
/// values as JSON text (shortened).
std::tuple<std::string, std::string, std::string> first_difference(const Json& a, const Json& b,
                                                                   const std::string& at) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string where = at + "." + it.key();
      if (!b.contains(it.key())) return {where, it.value().dump(), "missing"};
      if (b[it.key()] != it.value()) return first_difference(it.value(), b[it.key()], where);
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!a.contains(it.key())) return {at + "." + it.key(), "missing", it.value().dump()};
    }
  }
  auto shortened = [](std::string text) { return text.size() > 80 ? text.substr(0, 77) + "..." : text; };
  return {at, shortened(a.dump()), shortened(b.dump())};
}
}  // namespace

CampaignResult merge_campaigns(const std::vector<CampaignResult>& parts, const std::vector<std::string>& sources) {
  if (parts.empty()) throw std::invalid_argument("nothing to merge");
  auto name = [&](std::size_t i) { return i < sources.size() ? sources[i] : fmt::format("part {}", i + 1); };
  CampaignResult merged = parts[0];
  const std::string configuration = configuration_to_json(parts[0]).dump();
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const CampaignResult& p = parts[i];
    if (configuration_to_json(p).dump() != configuration) {
      const Json a = configuration_to_json(parts[0]), b = configuration_to_json(p);
      const auto [field, theirs, ours] = first_difference(b, a, "configuration");
      throw std::invalid_argument(
          fmt::format("{}: {} is {}, {}'s is {}: not shards of one campaign", name(i), field, theirs, name(0), ours));
    }
    if (p.levels.size() != merged.levels.size()) {
      throw std::invalid_argument(
          fmt::format("{}: {} levels, {} has {}", name(i), p.levels.size(), name(0), merged.levels.size()));
    }
    for (std::size_t l = 0; l < p.levels.size(); ++l) {
      if (p.levels[l].uncertainty != merged.levels[l].uncertainty) {
        throw std::invalid_argument(fmt::format("{}: levels[{}].uncertainty is {}, {}'s is {}", name(i), l,
                                                p.levels[l].uncertainty, name(0), merged.levels[l].uncertainty));
      }
      merged.levels[l].add(p.levels[l]);
    }
    for (std::uint32_t s : p.shards) {
      if (std::find(merged.shards.begin(), merged.shards.end(), s) != merged.shards.end()) {
        throw std::invalid_argument(
            fmt::format("{}: shard {}/{} is already in the merge", name(i), s + 1, p.shard_count));
      }
      merged.shards.push_back(s);
    }
    merged.threads = std::max(merged.threads, p.threads);
    merged.wall_seconds += p.wall_seconds;
  }
  std::sort(merged.shards.begin(), merged.shards.end());
  return merged;
}

// ---------------------------------------------------------------------------------------------- CSV, SVG

bool reproduces_table1(const CampaignResult& r) {
  std::vector<core::NodeId> tasks = r.mission.tasks;
  std::sort(tasks.begin(), tasks.end());
  return r.mission.single_phase() && r.executive.strategy == HoldStrategy::kRedirect &&
         r.executive.profile == Profile::kYork2022 && !r.executive.validate && r.environment == kTable1Environment &&
         r.mission.end == kTable1Mission.end &&
         std::equal(tasks.begin(), tasks.end(), kTable1Mission.tasks.begin(), kTable1Mission.tasks.end());
}

std::string campaign_to_csv(const CampaignResult& r) {
  std::string out =
      "uncertainty,episodes,success,failed,success_percent,success_ci95_low,success_ci95_high,catastrophic,stuck,"
      "returns,"
      "step_limit,"
      "episodes_with_redirect,redirect_percent,max_redirects,redirects,mean_steps,holds,validations,"
      "failure_percent,success_ci99_low,success_ci99_high,failure_ci99_low,failure_ci99_high,wait_limit,replans,"
      "waits,events,seconds\n";
  for (const auto& l : r.levels) {
    const auto [low, high] = wilson_interval(static_cast<double>(l.success), static_cast<double>(l.episodes));
    const double n = static_cast<double>(l.episodes);
    const auto [low99, high99] = wilson_interval(static_cast<double>(l.success), n, kZ99);
    const auto [fail_low99, fail_high99] = wilson_interval(static_cast<double>(l.failed()), n, kZ99);
    out += fmt::format(
        "{},{},{},{},{:.4f},{:.4f},{:.4f},{},{},{},{},{},{:.4f},{},{},{:.4f},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},"
        "{},{},{},{},{:.6f}\n",
        l.uncertainty, l.episodes, l.success, l.failed(), l.success_percent(), 100.0 * low, 100.0 * high,
        l.catastrophic, l.stuck, l.returns, l.step_limit, l.episodes_with_redirect, l.redirect_percent(),
        l.max_redirects, l.redirects, l.mean_steps(), l.holds, l.validations,
        n > 0 ? 100.0 * static_cast<double>(l.failed()) / n : 0.0, 100.0 * low99, 100.0 * high99, 100.0 * fail_low99,
        100.0 * fail_high99, l.wait_limit, l.replans, l.waits, l.events, l.seconds);
  }
  return out;
}

std::string campaign_to_svg(const CampaignResult& r) {
  constexpr double kWidth = 820, kHeight = 460, kLeft = 70, kRight = 250, kTop = 50, kBottom = 60;
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto x_of = [&](double u) { return kLeft + u * plot_w; };
  auto y_of = [&](double pct) { return kTop + (1.0 - pct / 100.0) * plot_h; };
  const bool table1 = reproduces_table1(r);
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n",
      kWidth, kHeight);
  s += fmt::format(
      "<text x=\"{}\" y=\"20\" font-size=\"14\">{} — mission {}, profile {}, validation {}, {} episodes a "
      "level</text>\n",
      kLeft, r.environment, r.mission.name, profile_name(r.executive.profile), r.executive.validate ? "on" : "off",
      r.levels.empty() ? 0 : r.levels.front().episodes);
  s += fmt::format("<text x=\"{}\" y=\"38\" font-size=\"11\" fill=\"#555\">{}</text>\n", kLeft,
                   table1 ? "bands: 99% Wilson intervals; dashed: the paper's Table 1 (this run reproduces it)"
                          : "bands: 99% Wilson intervals; not compared with the paper's Table 1 (another mission, "
                            "profile or validation setting)");
  for (int pct = 0; pct <= 100; pct += 10) {
    const double y = y_of(pct);
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", kLeft, y,
                     kLeft + plot_w, y);
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}%</text>\n", kLeft - 6, y + 4, pct);
  }
  for (int tenth = 0; tenth <= 10; ++tenth) {
    const double x = x_of(tenth / 10.0);
    s += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"#ddd\"/>\n", x, kTop, x,
                     kTop + plot_h);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.1f}</text>\n", x, kTop + plot_h + 18,
                     tenth / 10.0);
  }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">human uncertainty</text>\n", kLeft + plot_w / 2,
                   kHeight - 16);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333\"/>\n",
                   kLeft, kTop, plot_w, plot_h);
  auto polyline = [&](const std::vector<std::pair<double, double>>& pts, const char* colour, bool dashed) {
    std::string points;
    for (const auto& [u, pct] : pts) points += fmt::format("{:.1f},{:.1f} ", x_of(u), y_of(pct));
    std::string out = fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n",
                                  points, colour, dashed ? " stroke-dasharray=\"6 4\"" : "");
    for (const auto& [u, pct] : pts) {
      out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", x_of(u), y_of(pct), colour);
    }
    return out;
  };
  // A band: the 99% interval's upper edge left to right, then its lower edge back.
  auto band = [&](const std::vector<std::tuple<double, double, double>>& pts, const char* colour) {
    std::string points;
    for (const auto& [u, low, high] : pts) points += fmt::format("{:.1f},{:.1f} ", x_of(u), y_of(high));
    for (auto it = pts.rbegin(); it != pts.rend(); ++it)
      points += fmt::format("{:.1f},{:.1f} ", x_of(std::get<0>(*it)), y_of(std::get<1>(*it)));
    return fmt::format("<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.22\" stroke=\"none\"/>\n", points, colour);
  };
  struct Series {
    const char* label;
    const char* colour;
    std::vector<std::pair<double, double>> line;
    std::vector<std::tuple<double, double, double>> interval;
  };
  // Okabe–Ito colours (distinguishable with the common colour-vision deficiencies).
  std::array<Series, 3> series{{{"success %", "#0072b2", {}, {}},
                                {"failure %", "#d55e00", {}, {}},
                                {"redirected episodes %", "#009e73", {}, {}}}};
  std::vector<const LevelResult*> levels;
  for (const auto& l : r.levels) levels.push_back(&l);
  std::sort(levels.begin(), levels.end(), [](auto* a, auto* b) { return a->uncertainty < b->uncertainty; });
  for (const LevelResult* l : levels) {
    const double n = static_cast<double>(l->episodes);
    const std::array<double, 3> counts{static_cast<double>(l->success), static_cast<double>(l->failed()),
                                       static_cast<double>(l->episodes_with_redirect)};
    for (std::size_t k = 0; k < series.size(); ++k) {
      const auto [low, high] = wilson_interval(counts[k], n, kZ99);
      series[k].line.emplace_back(l->uncertainty, n > 0 ? 100.0 * counts[k] / n : 0.0);
      series[k].interval.emplace_back(l->uncertainty, 100.0 * low, 100.0 * high);
    }
  }
  for (const auto& x : series) s += band(x.interval, x.colour);
  if (table1) {
    std::vector<std::pair<double, double>> paper_success, paper_failure, paper_redirect;
    for (const auto& row : kPaperTable1) {
      paper_success.emplace_back(row.uncertainty, row.success_percent);
      paper_failure.emplace_back(row.uncertainty, 100.0 - row.success_percent);
      paper_redirect.emplace_back(row.uncertainty, row.redirect_percent);
    }
    s += polyline(paper_success, series[0].colour, true);
    s += polyline(paper_failure, series[1].colour, true);
    s += polyline(paper_redirect, series[2].colour, true);
  }
  for (const auto& x : series) s += polyline(x.line, x.colour, false);
  const double lx = kLeft + plot_w + 16;
  double ly = kTop + 10;
  auto legend = [&](const std::string& label, const char* colour, bool dashed) {
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", lx, ly,
        lx + 24, ly, colour, dashed ? " stroke-dasharray=\"6 4\"" : "");
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", lx + 30, ly + 4, label);
    ly += 22;
  };
  for (const auto& x : series) legend(x.label, x.colour, false);
  if (table1) {
    for (const auto& x : series) legend(std::string(x.label) + " (paper)", x.colour, true);
  }
  s += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"24\" height=\"10\" fill=\"#888\" fill-opacity=\"0.3\"/>"
      "<text x=\"{:.1f}\" y=\"{:.1f}\">99% interval</text>\n",
      lx, ly - 5, lx + 30, ly + 4);
  s += "</svg>\n";
  return s;
}

}  // namespace carepath::planner
