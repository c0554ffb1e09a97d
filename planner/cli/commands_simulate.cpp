// `carepath simulate ENV ...`: a campaign of episodes over uncertainty levels (the paper's Table 1), and
// `carepath merge DIR...`: shards of one campaign combined into the result a single run gives.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/campaign.hpp>
#include <carepath/planner/comparison.hpp>
#include <carepath/planner/mission_generator.hpp>
#include <carepath/planner/table1.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace carepath::cli {
namespace {

namespace fs = std::filesystem;

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc{} || ptr != end || !std::isfinite(v)) {
    throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, text));
  }
  return v;
}

constexpr std::size_t kMaxLevels = 10000;

/// "0,0.3,1" or "0:1:0.1" (both ends included); values rounded to 1e-9 so that 0.1 steps give 0.3, not
/// 0.30000000000000004.
std::vector<double> parse_levels(const std::string& text) {
  auto clean = [](double v) { return std::round(v * 1e9) / 1e9; };
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
    if (parts.size() != 3)
      throw std::invalid_argument(fmt::format("--uncertainty '{}': a range is FROM:TO:STEP", text));
    const double from = parse_number(parts[0], "--uncertainty"), to = parse_number(parts[1], "--uncertainty"),
                 step = parse_number(parts[2], "--uncertainty");
    if (!(step > 0.0)) throw std::invalid_argument(fmt::format("--uncertainty '{}': STEP must be positive", text));
    if (to < from) throw std::invalid_argument(fmt::format("--uncertainty '{}': TO is below FROM", text));
    // Counted as a double first: a step of 1e-20 gives 1e20 levels, past what a size_t cast may take.
    const double levels = std::floor((to - from) / step + 1e-9) + 1.0;
    if (!(levels <= double(kMaxLevels))) {
      throw std::invalid_argument(fmt::format("--uncertainty '{}': {:.3g} levels, more than the {} a campaign may have",
                                              text, levels, kMaxLevels));
    }
    const auto count = static_cast<std::size_t>(levels);
    for (std::size_t i = 0; i < count; ++i) out.push_back(clean(from + static_cast<double>(i) * step));
  } else {
    std::stringstream in(text);
    for (std::string p; std::getline(in, p, ',');) out.push_back(clean(parse_number(p, "--uncertainty")));
  }
  if (out.empty()) throw std::invalid_argument("--uncertainty: no level given");
  for (double u : out) {
    if (u < 0.0 || u > 1.0) throw std::invalid_argument(fmt::format("--uncertainty: {} is outside [0, 1]", u));
  }
  return out;
}

planner::Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  unsigned k = 0, n = 0;
  bool ok = slash != std::string::npos;
  if (ok) {
    const auto r1 = std::from_chars(text.data(), text.data() + slash, k);
    const auto r2 = std::from_chars(text.data() + slash + 1, text.data() + text.size(), n);
    ok = r1.ec == std::errc{} && r1.ptr == text.data() + slash && r2.ec == std::errc{} &&
         r2.ptr == text.data() + text.size() && n >= 1 && k >= 1 && k <= n;
  }
  if (!ok) throw std::invalid_argument(fmt::format("--shard '{}': expected K/N with 1 <= K <= N", text));
  return planner::Shard{k - 1, n};
}

/// "shard 3 of 4", "shards 1, 3 of 4": the command line's 1-based numbers.
std::string shards_text(const planner::CampaignResult& r) {
  std::vector<std::uint32_t> numbers;
  for (std::uint32_t s : r.shards) numbers.push_back(s + 1);
  return fmt::format("{} {} of {}", numbers.size() == 1 ? "shard" : "shards", fmt::join(numbers, ", "), r.shard_count);
}

void print_table(const planner::CampaignResult& r) {
  const auto& o = r.executive;
  const bool table1 = planner::reproduces_table1(r);
  std::string shape = fmt::format("{} tasks, end {}", r.mission.tasks.size(), r.mission.end);
  if (r.mission.single_phase() && r.mission.end == 0) shape = "pooled: episodes per level per mission";
  if (!r.mission.single_phase()) {
    const auto phases = r.mission.all_phases();
    std::size_t tasks = 0, human = 0;
    for (const auto& p : phases) {
      tasks += p.unordered.size();
      human += p.human.size();
    }
    shape = fmt::format("{} phases, {} robot tasks, {} human tasks, {} events", phases.size(), tasks, human,
                        r.mission.events.size());
  }
  fmt::print("{} · mission '{}' ({}) · profile {} · validation {} · strategy {} · seed {} · {} episodes per level{}\n",
             r.environment, r.mission.name, shape, planner::profile_name(o.profile), o.validate ? "on" : "off",
             planner::hold_strategy_name(o.strategy), r.seed, r.episodes,
             r.shard_count > 1 ? " · " + shards_text(r) : std::string());
  if (!table1) {
    fmt::print(
        "(not compared with the paper's Table 1: only profile york2022 with validation off, on the bungalow with "
        "Table 1's mission code_mission_one, reproduces it)\n");
  }
  const bool extra = o.strategy != planner::HoldStrategy::kRedirect || !r.mission.single_phase() || r.mission.end == 0;
  fmt::print("{:>5} {:>8} {:>7} {:>6} {:>11} {:>9} {:>8} {:>4} {:>6} {:>11}{}{}\n", "unc.", "success%", "success",
             "failed", "catas+stuck", "redirect", "redir%", "max", "steps", "validations",
             extra ? fmt::format(" {:>8} {:>8} {:>6}", "replans", "waits", "events") : std::string(),
             table1 ? fmt::format(" | {:>8} {:>8} {:>5} {:>6} {:>7}", "paper%", "paper", "max", "z", "redir%")
                    : std::string());
  for (const auto& l : r.levels) {
    const auto paper = planner::table1_row(planner::kPaperTable1, l.uncertainty);
    const auto original = planner::table1_row(planner::kOriginalRuns, l.uncertainty);
    std::string right;
    if (table1 && paper && original) {
      const double n = planner::kOriginalEpisodesPerLevel;
      const double z = planner::two_proportion_z(static_cast<double>(l.success), static_cast<double>(l.episodes),
                                                 original->success, n);
      right = fmt::format(" | {:>8.2f} {:>8} {:>5} {:>+6.2f}{} {:>6.2f}", paper->success_percent, original->success,
                          original->max_redirects, z, std::abs(z) < planner::kZ99 ? ' ' : '*', paper->redirect_percent);
    }
    fmt::print("{:>5.2f} {:>8.2f} {:>7} {:>6} {:>11} {:>9} {:>8.2f} {:>4} {:>6.1f} {:>11}{}{}\n", l.uncertainty,
               l.success_percent(), l.success, l.failed(),
               fmt::format("{}+{}", l.catastrophic, l.stuck + l.returns + l.step_limit + l.wait_limit),
               l.episodes_with_redirect, l.redirect_percent(), l.max_redirects, l.mean_steps(), l.validations,
               extra ? fmt::format(" {:>8} {:>8} {:>6}", l.replans, l.waits, l.events) : std::string(), right);
  }
  if (table1) {
    fmt::print(
        "(paper: Table 1 as printed; 'paper' count and max: the original runs' Results.txt; z: two-proportion test "
        "of our success rate against them, * = differs at the 99% level)\n");
  }
  const double episodes = static_cast<double>(r.total_episodes());
  if (r.wall_seconds > 0.0 && episodes > 0) {
    fmt::print(
        "{:.0f} episodes, {} steps, {} validations in {:.2f} s on {} threads: {:.0f} episodes/s, {:.0f} steps/s, "
        "{:.0f} validations/s\n",
        episodes, r.total_steps(), r.total_validations(), r.wall_seconds, r.threads, episodes / r.wall_seconds,
        static_cast<double>(r.total_steps()) / r.wall_seconds,
        static_cast<double>(r.total_validations()) / r.wall_seconds);
  }
}

void write_outputs(const planner::CampaignResult& r, const std::string& dir) {
  fs::create_directories(dir);
  core::write_file_atomically(fs::path(dir) / "results.json", planner::campaign_to_json(r));
  core::write_file_atomically(fs::path(dir) / "results.csv", planner::campaign_to_csv(r));
  core::write_file_atomically(fs::path(dir) / "success.svg", planner::campaign_to_svg(r));
}

std::string trace_to_csv(const std::vector<planner::TraceStep>& trace) {
  std::string out =
      "step,robot_from,robot_target,next_node,success,retry,fail,path_success,selected,action,robot_to,"
      "consecutive_holds,human_from,human_move,human_to,human_task,waypoint_index,phase\n";
  for (const auto& t : trace) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.step, t.robot_from, t.robot_target,
                       t.next_node, t.move.success, t.move.retry, t.move.fail, t.path_success,
                       planner::selection_name(t.selected), planner::robot_action_name(t.action), t.robot_to,
                       t.consecutive_holds, t.human_from, planner::human_move_name(t.human_move), t.human_to,
                       t.human_task ? fmt::format("{}", *t.human_task) : std::string(), t.waypoint, t.phase);
  }
  return out;
}

void narrate(const planner::EpisodeResult& e, const std::vector<planner::TraceStep>& trace,
             const std::vector<core::NodeId>& plan, std::size_t phases, double uncertainty, std::uint64_t episode,
             bool validated) {
  fmt::print("episode {} at uncertainty {}: robot starts at {}, human at {}; plan {}{}\n", episode, uncertainty,
             e.robot_start, e.human_start, fmt::join(plan, " "),
             phases > 1 ? fmt::format(" (phase 0 of {}; each later phase is planned where the last ended)", phases)
                        : std::string());
  std::uint32_t phase = 0;
  for (const auto& t : trace) {
    if (t.phase != phase) {
      phase = t.phase;
      fmt::print("  -- phase {} begins\n", phase);
    }
    std::string robot;
    const std::string triple = fmt::format("(S {:.4g}, R {:.4g}, F {:.4g})", t.move.success, t.move.retry, t.move.fail);
    switch (t.action) {
      case planner::RobotAction::kMove:
      case planner::RobotAction::kArrive:
        robot = t.robot_from == t.robot_to && t.robot_from == t.robot_target
                    ? fmt::format("robot is at waypoint {}", t.robot_target)
                    : fmt::format("robot {} -> {} {}", t.robot_from, t.robot_to, triple);
        if (t.robot_to == t.robot_target) robot += fmt::format(", reached waypoint {}", t.robot_target);
        break;
      case planner::RobotAction::kStay:
        robot = fmt::format("robot tried {} -> {} {}, stayed", t.robot_from, t.next_node, triple);
        break;
      case planner::RobotAction::kFail:
        robot = fmt::format("robot tried {} -> {} {}: catastrophic failure", t.robot_from, t.next_node, triple);
        break;
      case planner::RobotAction::kHold:
        robot = t.next_node == t.robot_from
                    ? fmt::format("robot holds at {} (no path to {}; {} in a row)", t.robot_from, t.robot_target,
                                  t.consecutive_holds)
                    : fmt::format("robot holds at {} (next {} -> {} {} is below the threshold; {} in a row)",
                                  t.robot_from, t.robot_from, t.next_node, triple, t.consecutive_holds);
        break;
      case planner::RobotAction::kRedirect:
        robot = fmt::format("robot holds at {} ({} in a row) and asks the human to go to {}", t.robot_from,
                            t.consecutive_holds, t.human_task ? *t.human_task : 0);
        break;
      case planner::RobotAction::kReplan:
        robot = fmt::format("robot holds at {} ({} in a row) and re-orders its tasks around the human", t.robot_from,
                            t.consecutive_holds);
        break;
      case planner::RobotAction::kWait:
        robot = t.human_task ? fmt::format("robot waits at {} for the human's task {} (phase {})", t.robot_from,
                                           *t.human_task, t.phase)
                             : fmt::format("robot waits at {} while the human finishes its tasks (phase {})",
                                           t.robot_from, t.phase);
        break;
    }
    const std::string human =
        t.human_from == t.human_to
            ? fmt::format("human stays at {} ({})", t.human_from, planner::human_move_name(t.human_move))
            : fmt::format("human {} -> {} ({})", t.human_from, t.human_to, planner::human_move_name(t.human_move));
    if (validated && t.robot_from != t.robot_target && t.action != planner::RobotAction::kWait) {
      robot += fmt::format(" [{} path to {}, Pmax {:.4f}]", planner::selection_name(t.selected), t.robot_target,
                           t.path_success);
    }
    fmt::print("  step {:>3}: {}; {}\n", t.step, human, robot);
  }
  auto count = [](std::uint64_t n, const char* one, const char* many) {
    return fmt::format("{} {}", n, n == 1 ? one : many);
  };
  fmt::print("  => {} after {}, {}, {}, {}{}\n", planner::episode_outcome_name(e.outcome),
             count(e.steps, "step", "steps"), count(e.holds, "hold", "holds"),
             count(e.redirects, "redirect", "redirects"), count(e.validations, "validation", "validations"),
             e.replans + e.waits + e.events > 0
                 ? fmt::format(", {}, {}, {}", count(e.replans, "replan", "replans"), count(e.waits, "wait", "waits"),
                               count(e.events, "task event", "task events"))
                 : std::string());
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::uint64_t done, std::uint64_t total) {
    if (!enabled_ || total == 0) return;
    const double f = static_cast<double>(done) / static_cast<double>(total);
    const int filled = static_cast<int>(f * 30);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    fmt::print(stderr, "\r[{:<30}] {:5.1f}%  {}/{} episodes  {:.1f} s",
               std::string(static_cast<std::size_t>(filled), '#'), 100.0 * f, done, total, seconds);
    if (done == total) fmt::print(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

struct SimulateOptions {
  std::string environment;
  std::string mission;
  std::string uncertainty = "0:1:0.1";
  std::uint64_t episodes = 25000;
  std::string profile = "paper";
  std::string validate;  // on | off | "" (the profile's)
  unsigned threads = 0;
  std::uint64_t seed = 2022;
  std::string shard;
  std::string out;
  bool json = false;
  std::optional<std::uint64_t> trace;
  std::optional<double> touch_scale;
  std::optional<double> threshold;
  std::optional<std::uint32_t> hold_limit;
  std::string redirect_targets;
  std::string strategy;
  std::uint32_t random_missions = 0;
  std::uint64_t mission_seed = 1;
  planner::RandomMissionOptions random;
  std::vector<std::string> settings;
  bool quiet = false;
};

/// Runs the campaign (`run` with `c` and a progress bar), records the environment file it read, and prints
/// and writes the result as --json and --out ask.
template <class Run>
int run_and_report(const SimulateOptions& o, planner::CampaignOptions c, const Run& run) {
  ProgressBar bar(!o.quiet && isatty(fileno(stderr)) != 0);
  c.progress = [&bar](std::uint64_t done, std::uint64_t total) { bar(done, total); };
  planner::CampaignResult r = run(c);
  r.environment_file = o.environment;
  r.environment_file_sha256 = core::sha256_hex(core::read_file(o.environment));
  if (!o.out.empty()) write_outputs(r, o.out);
  if (o.json) {
    fmt::print("{}", planner::campaign_to_json(r));
  } else {
    print_table(r);
    if (!o.out.empty()) fmt::print("wrote {}/results.json, results.csv, success.svg\n", o.out);
  }
  return 0;
}

int run_simulate(const SimulateOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  const planner::Profile profile = profile_option(o.profile);
  planner::CampaignOptions c;
  c.uncertainties = parse_levels(o.uncertainty);
  c.episodes = o.episodes;
  c.seed = o.seed;
  c.threads = o.threads;
  if (!o.shard.empty()) c.shard = parse_shard(o.shard);
  c.executive = planner::executive_options(profile);
  if (!o.validate.empty()) c.executive.validate = o.validate == "on";
  if (o.touch_scale) c.executive.heat.touch_scale = *o.touch_scale;
  if (o.threshold) c.executive.move_threshold = *o.threshold;
  if (o.hold_limit) c.executive.hold_limit = *o.hold_limit;
  if (!o.redirect_targets.empty()) c.executive.redirect_targets = *planner::parse_redirect_targets(o.redirect_targets);
  if (!o.strategy.empty()) c.executive.strategy = *planner::parse_hold_strategy(o.strategy);
  for (const auto& setting : o.settings) {
    const auto eq = setting.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(fmt::format("--set '{}': expected NAME=VALUE", setting));
    c.executive = planner::with_option(c.executive, setting.substr(0, eq), setting.substr(eq + 1));
  }
  if (o.random_missions > 0) {
    if (!o.mission.empty()) throw std::invalid_argument("--random-missions and --mission: give one of them");
    if (o.trace) {
      throw std::invalid_argument(
          "--trace with --random-missions: write the missions with carepath generate-missions and trace one");
    }
    if (o.episodes == 0) throw std::invalid_argument("--episodes must be at least 1");
    return run_and_report(o, c, [&](const planner::CampaignOptions& options) {
      return planner::run_random_mission_campaign(env, o.random, o.mission_seed, o.random_missions, options);
    });
  }
  const planner::MissionSpec mission = planner::choose_mission(env, o.environment, o.mission, profile);

  if (o.trace && o.episodes > 0 && *o.trace >= o.episodes) {
    throw std::invalid_argument(
        fmt::format("--trace {}: the run's episodes are 0..{} (--episodes {})", *o.trace, o.episodes - 1, o.episodes));
  }
  if (o.trace) {
    planner::Executive executive(env, mission, c.executive);
    for (double u : c.uncertainties) {
      std::vector<planner::TraceStep> trace;
      const auto e = planner::replay_episode(env, mission, c.executive, c.seed, u, *o.trace, &trace);
      if (!o.json) {
        narrate(e, trace, executive.mission_plan(e.robot_start).order, executive.phase_count(), u, *o.trace,
                c.executive.validate);
      }
      if (!o.out.empty()) {
        fs::create_directories(o.out);
        core::write_file_atomically(fs::path(o.out) / fmt::format("trace_u{}_e{}.csv", u, *o.trace),
                                    trace_to_csv(trace));
      }
    }
    if (o.episodes == 0) return 0;
    if (!o.json) fmt::print("\n");
  }
  if (o.episodes == 0) throw std::invalid_argument("--episodes must be at least 1 (or 0 with --trace)");
  return run_and_report(
      o, c, [&](const planner::CampaignOptions& options) { return planner::run_campaign(env, mission, options); });
}

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool json = false;
};

/// Reads each input (a directory of carepath simulate --out, or its results.json); `sources` gets the files.
std::vector<planner::CampaignResult> read_results(const std::vector<std::string>& inputs,
                                                  std::vector<std::string>& sources) {
  std::vector<planner::CampaignResult> parts;
  for (const auto& input : inputs) {
    const fs::path file = fs::is_directory(input) ? fs::path(input) / "results.json" : fs::path(input);
    if (!fs::exists(file))
      throw std::invalid_argument(
          fmt::format("{}: no such file (expected a result of carepath simulate --out)", file.string()));
    sources.push_back(file.string());
    parts.push_back(planner::campaign_from_json(core::read_file(file), file.string()));
  }
  return parts;
}

int run_merge(const MergeOptions& o) {
  std::vector<std::string> sources;
  const std::vector<planner::CampaignResult> parts = read_results(o.inputs, sources);
  const planner::CampaignResult r = planner::merge_campaigns(parts, sources);
  if (!r.complete()) {
    std::vector<std::uint32_t> missing;
    for (std::uint32_t s = 0; s < r.shard_count; ++s) {
      if (std::find(r.shards.begin(), r.shards.end(), s) == r.shards.end()) missing.push_back(s + 1);
    }
    fmt::print(stderr, "carepath merge: warning: shards {} of {} are missing; the result is partial\n",
               fmt::join(missing, ","), r.shard_count);
  }
  if (!o.out.empty()) write_outputs(r, o.out);
  if (o.json) {
    fmt::print("{}", planner::campaign_to_json(r));
  } else {
    print_table(r);
  }
  return 0;
}

struct CompareOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> labels;
  std::string out;
};

int run_compare(const CompareOptions& o) {
  std::vector<std::string> sources;
  std::vector<planner::CampaignResult> results = read_results(o.inputs, sources);
  if (!o.labels.empty() && o.labels.size() != results.size()) {
    throw std::invalid_argument(fmt::format("--labels: {} labels for {} results", o.labels.size(), results.size()));
  }
  const std::vector<std::string> labels = o.labels.empty() ? planner::distinguishing_labels(results) : o.labels;
  std::vector<planner::ComparedRun> runs;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].complete()) {
      throw std::invalid_argument(fmt::format("{}: holds shards {} of {} only: merge the shards first", sources[i],
                                              results[i].shards.size(), results[i].shard_count));
    }
    runs.push_back(planner::ComparedRun{labels[i], std::move(results[i])});
  }
  planner::check_comparable(runs);
  const std::string markdown = planner::comparison_to_markdown(runs);
  fmt::print("{}", markdown);
  if (!o.out.empty()) {
    fs::create_directories(o.out);
    core::write_file_atomically(fs::path(o.out) / "comparison.md", markdown);
    core::write_file_atomically(fs::path(o.out) / "comparison.csv", planner::comparison_to_csv(runs));
    core::write_file_atomically(fs::path(o.out) / "comparison.svg", planner::comparison_to_svg(runs));
    fmt::print("wrote {}/comparison.md, comparison.csv, comparison.svg\n", o.out);
  }
  return 0;
}

}  // namespace

Command register_compare(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* sub = app.add_subcommand("compare",
                                 "Compare campaigns of one home and mission level by level (e.g. the hold strategies)");
  sub->add_option("inputs", o->inputs, "Outputs of carepath simulate --out (directories or results.json)")->required();
  sub->add_option("--labels", o->labels, "A label per input (default: the options that differ)")->delimiter(',');
  sub->add_option("--out", o->out, "Write comparison.md, comparison.csv and comparison.svg here");
  return {sub, [o] { return run_compare(*o); }};
}

Command register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* sub =
      app.add_subcommand("simulate", "Run the paper's evaluation: episodes of a mission over uncertainty levels");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("--mission", o->mission,
                  "Mission of the environment (default: paper_evaluation for paper, code_mission_one for york2022)");
  sub->add_option("--uncertainty", o->uncertainty, "Levels: a list 0,0.3,1 or a range FROM:TO:STEP (default 0:1:0.1)");
  sub->add_option("--episodes", o->episodes, "Episodes per level (default 25000)")->check(whole_number());
  add_profile_option(*sub, o->profile, "paper (default) or york2022");
  sub->add_option("--validate", o->validate,
                  "Algorithm 1's validation at every step: on | off (default: paper on, york2022 off)")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(whole_number());
  sub->add_option("--seed", o->seed, "Seed of the episodes' streams (default 2022)")->check(whole_number());
  sub->add_option("--shard", o->shard, "Run slice K of N of every level's episodes (K/N, 1-based)");
  sub->add_option("--out", o->out, "Write results.json, results.csv and success.svg (and traces) into this directory");
  sub->add_flag("--json", o->json, "Print the result as JSON");
  sub->add_option("--trace", o->trace,
                  "Narrate episode K of each level (and write its step CSV with --out); with "
                  "--episodes 0 only that")
      ->check(whole_number());
  sub->add_option("--touch-scale", o->touch_scale, "Heat factor of edges touching the human's path (default 0.90)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--threshold", o->threshold, "Move threshold: hold below this success probability (default 0.9)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--hold-limit", o->hold_limit, "Consecutive holds that fail an episode (default 10)")
      ->check(whole_number())
      ->check(CLI::Range(1u, 1000000u));
  sub->add_option("--redirect-targets", o->redirect_targets,
                  "safe-nodes (paper) | table1-as-run (york2022) | safe-list-per-run (the committed code) | "
                  "safe-nodes-not-in-plan (before 2022-05-17) | safe-list-exhausted | safe-list-per-episode")
      ->check(CLI::IsMember({"safe-nodes", "table1-as-run", "safe-list-per-run", "safe-nodes-not-in-plan",
                             "safe-list-exhausted", "safe-list-per-episode"}));
  sub->add_option("--strategy", o->strategy,
                  "When the human's heat holds the robot: redirect (the paper: ask the human to move) | replan "
                  "(re-order the remaining tasks instead) | replan-then-redirect (ask only when no re-ordering helps)")
      ->check(CLI::IsMember({"redirect", "replan", "replan-then-redirect"}));
  sub->add_option("--random-missions", o->random_missions,
                  "Pool a campaign over K random multi-phase missions (carepath generate-missions' rule) instead of "
                  "one mission")
      ->check(whole_number())
      ->check(CLI::Range(1u, 100000u));
  sub->add_option("--mission-seed", o->mission_seed, "Seed of the random missions (default 1)")->check(whole_number());
  sub->add_option("--mission-tasks", o->random.tasks, "Tasks drawn per random mission (default 8)")
      ->check(whole_number())
      ->check(CLI::Range(1u, 1000u));
  sub->add_option("--mission-human-rate", o->random.human_rate,
                  "Probability that a random mission's task is the human's (default 0)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--set", o->settings,
                  "Set any behaviour option by its JSON name, e.g. plan_before_human_moves=true "
                  "(repeatable; applied last)");
  sub->add_flag("--quiet", o->quiet, "No progress bar");
  return {sub, [o] { return run_simulate(*o); }};
}

Command register_merge(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  auto* sub = app.add_subcommand("merge", "Combine shards of one campaign (directories or results.json files)");
  sub->add_option("inputs", o->inputs, "Shard outputs of carepath simulate --out")->required();
  sub->add_option("--out", o->out, "Write the merged results.json, results.csv and success.svg here");
  sub->add_flag("--json", o->json, "Print the merged result as JSON");
  return {sub, [o] { return run_merge(*o); }};
}

}  // namespace carepath::cli
