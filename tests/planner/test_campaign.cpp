// Campaigns: results independent of threads and shards, shards merge into the single run, replayed episodes
// equal the campaign's, JSON round trips and errors; and york2022 against the original runs' Table 1 counts.
#include "../common/fixtures.hpp"

#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/campaign.hpp>
#include <carepath/planner/table1.hpp>
#include <carepath/version.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace carepath::planner {
namespace {

MissionSpec mission_one(const core::Environment& env) {
  const auto* m = env.find_mission("code_mission_one");
  return planner::mission_spec(*m);
}

/// Everything of a level except the time spent.
void expect_same_counts(const CampaignResult& a, const CampaignResult& b) {
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t i = 0; i < a.levels.size(); ++i) {
    const auto &x = a.levels[i], &y = b.levels[i];
    SCOPED_TRACE(::testing::Message() << "level " << x.uncertainty);
    EXPECT_EQ(x.uncertainty, y.uncertainty);
    EXPECT_EQ(x.episodes, y.episodes);
    EXPECT_EQ(x.success, y.success);
    EXPECT_EQ(x.catastrophic, y.catastrophic);
    EXPECT_EQ(x.stuck, y.stuck);
    EXPECT_EQ(x.episodes_with_redirect, y.episodes_with_redirect);
    EXPECT_EQ(x.redirects, y.redirects);
    EXPECT_EQ(x.max_redirects, y.max_redirects);
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.holds, y.holds);
    EXPECT_EQ(x.validations, y.validations);
    EXPECT_EQ(x.episodes_by_redirects, y.episodes_by_redirects);
    EXPECT_EQ(x.success_by_redirects, y.success_by_redirects);
    EXPECT_EQ(x.safe_list_episodes, y.safe_list_episodes);
    EXPECT_EQ(x.wait_limit, y.wait_limit);
    EXPECT_EQ(x.replans, y.replans);
    EXPECT_EQ(x.waits, y.waits);
    EXPECT_EQ(x.events, y.events);
  }
}

CampaignOptions small(Profile profile, std::uint64_t episodes) {
  CampaignOptions o;
  o.uncertainties = {0.0, 0.5, 1.0};
  o.episodes = episodes;
  o.seed = 99;
  o.executive = executive_options(profile);
  return o;
}

TEST(Campaign, ResultsDoNotDependOnTheNumberOfThreads) {
  const auto env = test::example_environment();
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    auto o = small(profile, 700);
    o.threads = 1;
    const auto one = run_campaign(env, mission_one(env), o);
    o.threads = 3;
    const auto three = run_campaign(env, mission_one(env), o);
    expect_same_counts(one, three);
    EXPECT_EQ(one.levels[1].episodes, 700u);
  }
}

TEST(Campaign, ShardsMergeIntoTheSingleRun) {
  const auto env = test::example_environment();
  // york2022's u = 0.5 and 1.0 levels share one safe list per run: the shards replay its prefix.
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    auto o = small(profile, 1500);
    const auto whole = run_campaign(env, mission_one(env), o);
    std::vector<CampaignResult> parts;
    for (std::uint32_t k : {2u, 0u, 1u}) {
      o.shard = Shard{k, 3};
      o.threads = k + 1;
      parts.push_back(run_campaign(env, mission_one(env), o));
      EXPECT_FALSE(parts.back().complete());
    }
    const auto merged = merge_campaigns(parts, {"a", "b", "c"});
    EXPECT_TRUE(merged.complete());
    EXPECT_EQ(merged.shards, (std::vector<std::uint32_t>{0, 1, 2}));
    expect_same_counts(whole, merged);
    if (profile == Profile::kYork2022) {
      EXPECT_GT(whole.levels[1].safe_list_episodes, 0u);  // the prefix is real
    }
  }
}

TEST(Campaign, MergeRejectsPartsOfDifferentCampaignsAndDuplicates) {
  const auto env = test::example_environment();
  auto o = small(Profile::kYork2022, 40);
  o.shard = Shard{0, 2};
  const auto a = run_campaign(env, mission_one(env), o);
  try {
    (void)merge_campaigns({a, a}, {"x/results.json", "y/results.json"});
    FAIL() << "duplicate shard accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("y/results.json: shard 1/2 is already in the merge"), std::string::npos)
        << e.what();
  }
  o.shard = Shard{1, 2};
  o.seed = 100;
  const auto b = run_campaign(env, mission_one(env), o);
  try {
    (void)merge_campaigns({a, b}, {"x", "y"});
    FAIL() << "different seeds accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("y: configuration.seed is 100, x's is 99"), std::string::npos) << e.what();
  }
}

// Issue 20 §1: shards of different homes, or run by another carepath, are not one campaign.
TEST(Campaign, MergeRefusesAnotherEnvironmentContentOrAnotherCarepath) {
  const auto env = test::example_environment();
  // The same home with every edge VH: the same name, another content.
  std::string text = core::environment_to_json(env);
  for (const char* level : {"\"L\"", "\"ML\"", "\"M\"", "\"MH\"", "\"HL\"", "\"HM\"", "\"H\"", "\"HH\""}) {
    const std::string from = std::string("\"risk\": ") + level;
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at))
      text.replace(at, from.size(), "\"risk\": \"VH\"");
  }
  const auto risky = core::parse_environment(text, "risky").environment;
  ASSERT_EQ(risky.name(), env.name());
  auto o = small(Profile::kYork2022, 40);
  o.shard = Shard{0, 2};
  const auto a = run_campaign(env, mission_one(env), o);
  EXPECT_EQ(a.environment_hash, core::environment_content_hash(env));
  EXPECT_EQ(a.version, std::string(kVersion));
  o.shard = Shard{1, 2};
  const auto b = run_campaign(risky, mission_one(risky), o);
  ASSERT_NE(a.environment_hash, b.environment_hash);
  auto expect_refused = [&](const CampaignResult& other, const std::string& message) {
    try {
      (void)merge_campaigns({a, other}, {"x", "y"});
      FAIL() << "merged: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_refused(b, "y: configuration.environment.content_sha256 is \"" + b.environment_hash + "\"");
  auto c = run_campaign(env, mission_one(env), o);
  auto other_commit = c;
  other_commit.commit = "0000000000000000000000000000000000000000";
  expect_refused(other_commit, "y: configuration.carepath.commit is \"0000000000000000000000000000000000000000\"");
  auto other_version = c;
  other_version.version = "0.0.1";
  expect_refused(other_version, "y: configuration.carepath.version is \"0.0.1\"");
  auto other_mission = c;
  other_mission.mission.end = 21;
  expect_refused(other_mission, "y: configuration.mission.end is 21, x's is 22");
  auto other_option = c;
  other_option.executive.move_threshold = 0.8;
  expect_refused(other_option, "y: configuration.options.move_threshold is 0.8, x's is 0.9");
  // The matching shard merges, and its counts are the whole run's.
  const auto merged = merge_campaigns({a, c}, {"x", "y"});
  o.shard = Shard{0, 1};
  const auto whole = run_campaign(env, mission_one(env), o);
  expect_same_counts(whole, merged);
}

TEST(Campaign, ShardsAreNumberedAsOnTheCommandLine) {
  const auto env = test::example_environment();
  auto o = small(Profile::kYork2022, 40);
  o.shard = Shard{2, 4};  // --shard 3/4
  const auto r = run_campaign(env, mission_one(env), o);
  const std::string json = campaign_to_json(r);
  EXPECT_NE(json.find("\"shards\": [\n    3\n  ]"), std::string::npos) << json.substr(0, 600);
  EXPECT_EQ(campaign_from_json(json, "r.json").shards, std::vector<std::uint32_t>{2});
}

TEST(Campaign, ReplayedEpisodesAreTheCampaignsEpisodes) {
  const auto env = test::example_environment();
  const auto mission = mission_one(env);
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    auto o = small(profile, 60);
    o.uncertainties = {0.0, 0.6};
    const auto r = run_campaign(env, mission, o);
    for (std::size_t l = 0; l < o.uncertainties.size(); ++l) {
      std::uint64_t success = 0, redirects = 0, steps = 0;
      for (std::uint64_t e = 0; e < o.episodes; ++e) {
        const auto ep = replay_episode(env, mission, o.executive, o.seed, o.uncertainties[l], e, nullptr);
        success += ep.success();
        redirects += ep.redirects;
        steps += ep.steps;
      }
      EXPECT_EQ(success, r.levels[l].success);
      EXPECT_EQ(redirects, r.levels[l].redirects);
      EXPECT_EQ(steps, r.levels[l].steps);
    }
  }
}

TEST(Campaign, JsonRoundTripsAndNamesWhatIsWrong) {
  const auto env = test::example_environment();
  const auto r = run_campaign(env, mission_one(env), small(Profile::kYork2022, 50));
  const std::string json = campaign_to_json(r);
  const auto back = campaign_from_json(json, "r.json");
  expect_same_counts(r, back);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.mission.tasks, r.mission.tasks);
  EXPECT_EQ(back.executive.redirect_targets, r.executive.redirect_targets);
  EXPECT_EQ(back.executive.heat.touch_scale, r.executive.heat.touch_scale);
  EXPECT_EQ(campaign_to_json(back).size(), json.size());

  auto expect_error = [](const std::string& text, const std::string& message) {
    try {
      (void)campaign_from_json(text, "r.json");
      FAIL() << "accepted: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_error("{", "r.json: not JSON");
  expect_error(R"({"format": "other"})", "r.json: format: 'other' is not carepath-campaign/2");
  expect_error(R"({"format": "carepath-campaign/1"})", "written by an older carepath");
  std::string broken = json;
  broken.replace(broken.find("\"success\": "), 11, "\"succes\": ");
  expect_error(broken, "r.json: levels[0].success: missing");
  std::string wrong = json;
  const auto at = wrong.find("\"stuck\": ") + 9;
  wrong.replace(at, 1, "9");
  expect_error(wrong, "do not add up to episodes");
}

TEST(Campaign, CsvAndSvgHaveARowAndAPointPerLevel) {
  const auto env = test::example_environment();
  const auto r = run_campaign(env, mission_one(env), small(Profile::kPaper, 20));
  const std::string csv = campaign_to_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.rfind("uncertainty,episodes,success,failed,success_percent", 0), 0u);
  const std::string svg = campaign_to_svg(r);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 20, true);
  // A paper-profile run does not reproduce Table 1: no paper series, and the plot says so.
  EXPECT_FALSE(reproduces_table1(r));
  EXPECT_EQ(svg.find("success % (paper)"), std::string::npos);
  EXPECT_NE(svg.find("not compared with the paper"), std::string::npos);
  EXPECT_NE(svg.find("failure %"), std::string::npos);
  std::size_t bands = 0;
  for (auto at = svg.find("<polygon"); at != std::string::npos; at = svg.find("<polygon", at + 1)) ++bands;
  EXPECT_EQ(bands, 3u);  // success, failure, redirect: one 99% band each
  const auto york = run_campaign(env, mission_one(env), small(Profile::kYork2022, 20));
  EXPECT_TRUE(reproduces_table1(york));
  EXPECT_NE(campaign_to_svg(york).find("success % (paper)"), std::string::npos);
  EXPECT_NE(csv.find("failure_percent,success_ci99_low,success_ci99_high,failure_ci99_low,failure_ci99_high,wait_limit,"
                     "replans,waits,events,seconds"),
            std::string::npos);
}

TEST(Campaign, RejectsBadOptions) {
  const auto env = test::example_environment();
  auto o = small(Profile::kPaper, 10);
  o.uncertainties = {1.5};
  EXPECT_THROW((void)run_campaign(env, mission_one(env), o), std::invalid_argument);
  o.uncertainties = {};
  EXPECT_THROW((void)run_campaign(env, mission_one(env), o), std::invalid_argument);
  o.uncertainties = {0.5};
  o.shard = Shard{3, 3};
  EXPECT_THROW((void)run_campaign(env, mission_one(env), o), std::invalid_argument);
  MissionSpec bad{"bad", {3, 99}, 22, {}, {}};
  o.shard = Shard{};
  EXPECT_THROW((void)run_campaign(env, bad, o), std::invalid_argument);
}

TEST(Campaign, WithOptionSetsFieldsByTheirJsonNames) {
  const auto o = executive_options(Profile::kPaper);
  EXPECT_TRUE(with_option(o, "plan_before_human_moves", "true").plan_before_human_moves);
  EXPECT_DOUBLE_EQ(with_option(o, "heat_touch_scale", "0.95").heat.touch_scale, 0.95);
  EXPECT_EQ(with_option(o, "redirect_targets", "safe-list-per-run").redirect_targets, RedirectTargets::kSafeListPerRun);
  EXPECT_EQ(with_option(o, "hold_limit", "12").hold_limit, 12u);
  EXPECT_THROW((void)with_option(o, "nonsense", "1"), std::invalid_argument);
  EXPECT_THROW((void)with_option(o, "round_draw", "3"), std::invalid_argument);
  EXPECT_THROW((void)with_option(o, "hold_limit", "-1"), std::invalid_argument);
  EXPECT_THROW((void)with_option(o, "redirect_targets", "nowhere"), std::invalid_argument);
  // The profile rules too (ProfileRules).
  const auto york = executive_options(Profile::kYork2022);
  EXPECT_TRUE(york.rules.keep_distance_on_ties);
  EXPECT_FALSE(with_option(york, "keep_distance_on_ties", "false").rules.keep_distance_on_ties);
  EXPECT_EQ(with_option(york, "selection_rounding_digits", "-1").rules.selection_rounding_digits, -1);
  EXPECT_EQ(with_option(o, "probability_search", "label-correcting").rules.probability_search,
            ProbabilitySearch::kLabelCorrecting);
  EXPECT_EQ(with_option(o, "leg_success_digits", "4").rules.leg_success_digits, 4);
  EXPECT_THROW((void)with_option(o, "probability_search", "bfs"), std::invalid_argument);
  EXPECT_THROW((void)with_option(o, "selection_rounding_digits", "0.5"), std::invalid_argument);
}

TEST(Campaign, TwoProportionTestClosedForm) {
  // 50/100 vs 60/100: pooled 0.55, se = sqrt(0.55 * 0.45 * 0.02) = 0.0703562; z = -0.1 / se = -1.42134.
  EXPECT_NEAR(two_proportion_z(50, 100, 60, 100), -1.4213381, 1e-6);
  EXPECT_EQ(two_proportion_z(100, 100, 50, 50), 0.0);
  // Wilson 95% interval of 50/100: 0.5 -/+ 1.96 sqrt(0.0025 + 0.96^2 / 40000) / 1.0384 = [0.40383, 0.59617].
  const auto [low, high] = wilson_interval(50, 100);
  EXPECT_NEAR(low, 0.403831, 1e-6);
  EXPECT_NEAR(high, 0.596169, 1e-6);
  const auto [zero_low, zero_high] = wilson_interval(0, 10);
  EXPECT_EQ(zero_low, 0.0);
  EXPECT_NEAR(zero_high, 0.277533, 1e-6);  // z^2 / (n + z^2) = 3.8415 / 13.8415
  // The corrected table sums to 25 000 episodes per level.
  for (const auto& row : kOriginalRuns)
    EXPECT_EQ(row.success + row.failed, kOriginalEpisodesPerLevel) << row.uncertainty;
}

// york2022 against the original runs (framework-spec §8-§10): at 4 000 episodes per level, the success rate
// at three levels is indistinguishable at the 99% level from the original's 25 000-episode counts, and every
// failure is a 10-hold failure. (docs/reproduction.md has all eleven levels at 25 000.)
TEST(Campaign, York2022ReproducesTable1SuccessRates) {
  const auto env = test::example_environment();
  CampaignOptions o;
  o.uncertainties = {0.0, 0.5, 1.0};
  o.episodes = 4000;
  o.seed = 2022;
  o.executive = executive_options(Profile::kYork2022);
  const auto r = run_campaign(env, mission_one(env), o);
  for (const auto& l : r.levels) {
    const auto original = table1_row(kOriginalRuns, l.uncertainty);
    ASSERT_TRUE(original.has_value());
    const double z = two_proportion_z(static_cast<double>(l.success), static_cast<double>(l.episodes),
                                      original->success, kOriginalEpisodesPerLevel);
    EXPECT_LT(std::abs(z), kZ99) << "uncertainty " << l.uncertainty << ": " << l.success << "/" << l.episodes;
    EXPECT_EQ(l.catastrophic, 0u);
    const double zr = two_proportion_z(static_cast<double>(l.episodes_with_redirect), static_cast<double>(l.episodes),
                                       original->episodes_with_redirect, kOriginalEpisodesPerLevel);
    EXPECT_LT(std::abs(zr), kZ99) << "redirects at " << l.uncertainty;
  }
  EXPECT_EQ(r.levels[2].max_redirects, 1u);
}

// Issue 23: a count of episodes past the limit is refused, not used to size anything (--episodes -1 was
// read as 2^64 - 1 and a chunk list took 3 GB before std::bad_alloc).
TEST(Campaign, EpisodesPastTheLimitAreRefused) {
  const auto env = test::example_environment();
  for (const std::uint64_t episodes : {kMaxEpisodes + 1, ~std::uint64_t{0}}) {
    auto o = small(Profile::kPaper, episodes);
    try {
      (void)run_campaign(env, mission_one(env), o);
      FAIL() << "expected an error for " << episodes;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("more than the 1000000000000 a campaign may run"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace carepath::planner

namespace carepath::planner {
namespace {
// Issue 21: a multi-phase mission with events under the re-planning strategy round-trips through the JSON,
// shards of it merge into the single run, and it is never compared with Table 1.
TEST(Campaign, PhasedMissionsWithStrategiesRoundTripAndMerge) {
  const auto env = test::example_environment();
  MissionSpec m;
  m.name = "two_phases";
  m.phases = {core::MissionPhase{{3, 6, 9}, {20}, 12, core::WaitAt::kStart},
              core::MissionPhase{{16, 24}, {13}, 22, core::WaitAt::kEnd}};
  core::TaskEvent add;
  add.trigger = core::TaskEvent::Trigger::kStep;
  add.at = 5;
  add.change = core::TaskEvent::Change::kAdd;
  add.task = 29;
  add.phase = 1;
  m.events = {add};
  CampaignOptions o = small(Profile::kYork2022, 40);
  o.executive.strategy = HoldStrategy::kReplanThenRedirect;
  const auto r = run_campaign(env, m, o);
  const auto back = campaign_from_json(campaign_to_json(r), "r.json");
  expect_same_counts(r, back);
  ASSERT_EQ(back.mission.phases.size(), 2u);
  EXPECT_EQ(back.mission.phases, m.phases);
  EXPECT_EQ(back.mission.events, m.events);
  EXPECT_EQ(back.executive.strategy, HoldStrategy::kReplanThenRedirect);
  EXPECT_FALSE(reproduces_table1(back));
  // The phases are read by the environment reader's own code, so a bad one is named as in an environment file.
  std::string bad = campaign_to_json(r);
  const auto at = bad.find("\"at_step\": 5");
  ASSERT_NE(at, std::string::npos) << bad;
  bad.replace(at, std::string("\"at_step\": 5").size(), "\"at_step\": -5");
  try {
    (void)campaign_from_json(bad, "r.json");
    FAIL() << "accepted an event before step 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: configuration.mission: /events/0/at_step: step -5 is before step 0"),
              std::string::npos)
        << e.what();
  }
  std::uint64_t phases_seen = 0;
  for (const auto& l : r.levels) {
    EXPECT_EQ(l.success + l.catastrophic + l.stuck + l.returns + l.step_limit + l.wait_limit, l.episodes);
    phases_seen += l.waits;
  }
  EXPECT_GT(phases_seen, 0u);  // the human's tasks made the robot wait somewhere
  CampaignOptions half = o;
  half.shard = Shard{0, 2};
  const auto a = run_campaign(env, m, half);
  half.shard = Shard{1, 2};
  const auto b = run_campaign(env, m, half);
  expect_same_counts(r, merge_campaigns({a, b}, {"a", "b"}));
}
}  // namespace
}  // namespace carepath::planner

#include <carepath/planner/comparison.hpp>

namespace carepath::planner {
namespace {
TEST(Comparison, RunsOfOneHomeAndMissionCompareLevelByLevel) {
  const auto env = test::example_environment();
  CampaignOptions o = small(Profile::kPaper, 30);
  std::vector<ComparedRun> runs;
  std::vector<CampaignResult> results;
  for (auto s : {HoldStrategy::kRedirect, HoldStrategy::kReplan}) {
    o.executive.strategy = s;
    results.push_back(run_campaign(env, mission_one(env), o));
  }
  const auto labels = distinguishing_labels(results);
  EXPECT_EQ(labels, (std::vector<std::string>{"redirect", "replan"}));
  for (std::size_t i = 0; i < results.size(); ++i) runs.push_back(ComparedRun{labels[i], results[i]});
  check_comparable(runs);
  const std::string csv = comparison_to_csv(runs);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + 3 * 2);  // header + level x run
  const std::string md = comparison_to_markdown(runs);
  EXPECT_NE(md.find("| 0.5 | 95.92 |"), std::string::npos) << md;  // the paper's Table 1 beside the bungalow's rows
  const std::string svg = comparison_to_svg(runs);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find(">replan</text>"), std::string::npos);
  // Another mission, or other episodes per level, cannot be compared level by level.
  CampaignResult other = results[1];
  other.mission.end = 21;
  EXPECT_THROW(check_comparable({runs[0], ComparedRun{"other", other}}), std::invalid_argument);
  other = results[1];
  other.episodes = 31;
  try {
    check_comparable({runs[0], ComparedRun{"other", other}});
    FAIL() << "accepted other episodes per level";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("other: episodes per level (31 against 30)"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace carepath::planner

namespace carepath::planner {
namespace {
// A campaign over random missions is the sum of each mission's campaign (mission i with campaign seed + i).
TEST(Campaign, RandomMissionCampaignsPoolTheMissionsCampaigns) {
  const auto env = test::example_environment();
  RandomMissionOptions m;
  m.tasks = 6;
  m.human_rate = 0.3;
  CampaignOptions o = small(Profile::kPaper, 25);
  const CampaignResult pooled = run_random_mission_campaign(env, m, 5, 3, o);
  std::vector<LevelResult> sum(o.uncertainties.size());
  for (std::uint32_t i = 0; i < 3; ++i) {
    CampaignOptions one = o;
    one.seed = o.seed + i;
    const auto r = run_campaign(env, mission_spec(random_mission(env, m, 5, i)), one);
    for (std::size_t l = 0; l < sum.size(); ++l) sum[l].add(r.levels[l]);
  }
  ASSERT_EQ(pooled.levels.size(), sum.size());
  for (std::size_t l = 0; l < sum.size(); ++l) {
    EXPECT_EQ(pooled.levels[l].episodes, 75u);
    EXPECT_EQ(pooled.levels[l].success, sum[l].success);
    EXPECT_EQ(pooled.levels[l].steps, sum[l].steps);
    EXPECT_EQ(pooled.levels[l].waits, sum[l].waits);
    EXPECT_EQ(pooled.levels[l].redirects, sum[l].redirects);
  }
  EXPECT_NE(pooled.mission.name.find("random_mission seed 5: tasks 6"), std::string::npos) << pooled.mission.name;
  const auto back = campaign_from_json(campaign_to_json(pooled), "pooled.json");
  expect_same_counts(pooled, back);
  EXPECT_EQ(back.mission.name, pooled.mission.name);
  EXPECT_THROW((void)run_random_mission_campaign(env, m, 5, 0, o), std::invalid_argument);
}
}  // namespace

TEST(Campaign, AProgressCallbackThatThrowsCancelsTheCampaign) {
  // 10^9 episodes a level would run for hours: the campaign returning at all shows the workers stopped.
  const auto env = test::example_environment();
  CampaignOptions o;
  o.uncertainties = {0.5};
  o.episodes = 1'000'000'000;
  o.threads = 2;
  std::uint64_t calls = 0, done_when_cancelled = 0;
  o.progress = [&](std::uint64_t done, std::uint64_t total) {
    EXPECT_EQ(total, o.episodes);
    done_when_cancelled = done;
    if (++calls == 2) throw std::runtime_error("stop here");
  };
  try {
    (void)run_campaign(env, mission_one(env), o);
    ADD_FAILURE() << "the campaign ran to its end";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "stop here");
  }
  EXPECT_EQ(calls, 2u);
  EXPECT_LT(done_when_cancelled, o.episodes);
}

TEST(Campaign, ChooseMissionNamesTheFileAndTheMissions) {
  const auto env = test::example_environment();
  EXPECT_EQ(choose_mission(env, "b.json", "", Profile::kYork2022).name, "code_mission_one");
  EXPECT_EQ(choose_mission(env, "b.json", "", Profile::kPaper).name, "paper_evaluation");
  try {
    (void)choose_mission(env, "b.json", "tidy_up", Profile::kPaper);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: no mission 'tidy_up' (missions: paper_evaluation"), std::string::npos)
        << e.what();
  }
}

}  // namespace carepath::planner
