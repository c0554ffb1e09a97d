// Campaign comparison tables and plot (comparison.hpp).
#include <carepath/planner/comparison.hpp>
#include <carepath/planner/table1.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace carepath::planner {
namespace {

double per_episode(std::uint64_t count, const LevelResult& l) {
  return l.episodes == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(l.episodes);
}

std::pair<double, double> success_ci99(const LevelResult& l) {
  const auto [low, high] = wilson_interval(static_cast<double>(l.success), static_cast<double>(l.episodes), kZ99);
  return {100.0 * low, 100.0 * high};
}

/// A part of a result's configuration as campaign_to_json writes it (the one serialisation of missions and
/// options, so comparing it compares what merge compares).
nlohmann::ordered_json configuration_part(const CampaignResult& r, const char* key) {
  return nlohmann::ordered_json::parse(campaign_to_json(r))["configuration"][key];
}

// Okabe–Ito: distinguishable with the common colour-vision deficiencies.
constexpr std::array<const char*, 7> kColours{"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                              "#e69f00", "#56b4e9", "#000000"};

}  // namespace

void check_comparable(const std::vector<ComparedRun>& runs) {
  if (runs.empty()) throw std::invalid_argument("nothing to compare");
  const CampaignResult& first = runs.front().result;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const CampaignResult& r = runs[i].result;
    auto refuse = [&](const std::string& what) {
      throw std::invalid_argument(
          fmt::format("{}: {} differs from {}'s: not comparable level by level", runs[i].label, what, runs[0].label));
    };
    if (r.environment_hash != first.environment_hash) refuse("the environment's content (content_sha256)");
    if (configuration_part(r, "mission") != configuration_part(first, "mission")) refuse("the mission");
    if (r.episodes != first.episodes)
      refuse(fmt::format("episodes per level ({} against {})", r.episodes, first.episodes));
    if (r.levels.size() != first.levels.size()) refuse("the number of levels");
    for (std::size_t l = 0; l < r.levels.size(); ++l) {
      if (r.levels[l].uncertainty != first.levels[l].uncertainty) refuse(fmt::format("level {}'s uncertainty", l));
    }
  }
}

std::vector<std::string> distinguishing_labels(const std::vector<CampaignResult>& runs) {
  std::vector<std::string> labels(runs.size());
  if (runs.size() < 2) {
    for (std::size_t i = 0; i < runs.size(); ++i) labels[i] = hold_strategy_name(runs[i].executive.strategy);
    return labels;
  }
  // The option values (by their JSON names) that are not the same in every run.
  std::vector<nlohmann::ordered_json> options;
  for (const auto& r : runs) options.push_back(configuration_part(r, "options"));
  for (auto it = options[0].begin(); it != options[0].end(); ++it) {
    const bool same =
        std::all_of(options.begin(), options.end(), [&](const auto& o) { return o[it.key()] == it.value(); });
    if (same) continue;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& v = options[i][it.key()];
      const std::string value = v.is_string() ? v.get<std::string>() : v.dump();
      const bool bare = it.key() == "strategy" || it.key() == "profile";
      labels[i] += (labels[i].empty() ? "" : " ") + (bare ? value : it.key() + "=" + value);
    }
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (labels[i].empty()) labels[i] = fmt::format("run {}", i + 1);
  }
  return labels;
}

std::string comparison_to_csv(const std::vector<ComparedRun>& runs) {
  std::string out =
      "uncertainty,run,episodes,success_percent,success_ci99_low,success_ci99_high,catastrophic,stuck,wait_limit,"
      "step_limit,mean_steps,redirects_per_episode,episodes_with_redirect_percent,replans_per_episode,"
      "holds_per_episode,waits_per_episode\n";
  if (runs.empty()) return out;
  for (std::size_t l = 0; l < runs.front().result.levels.size(); ++l) {
    for (const auto& run : runs) {
      const LevelResult& x = run.result.levels[l];
      const auto [low, high] = success_ci99(x);
      out += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{},{},{},{},{:.4f},{:.6f},{:.4f},{:.6f},{:.6f},{:.6f}\n",
                         x.uncertainty, run.label, x.episodes, x.success_percent(), low, high, x.catastrophic, x.stuck,
                         x.wait_limit, x.step_limit, x.mean_steps(), per_episode(x.redirects, x), x.redirect_percent(),
                         per_episode(x.replans, x), per_episode(x.holds, x), per_episode(x.waits, x));
    }
  }
  return out;
}

std::string comparison_to_markdown(const std::vector<ComparedRun>& runs) {
  if (runs.empty()) return {};
  const CampaignResult& first = runs.front().result;
  const bool bungalow = first.environment == kTable1Environment;
  std::string out = fmt::format("{} · mission '{}' · {} episodes per level · seed {}\n\n", first.environment,
                                first.mission.name, first.episodes, first.seed);
  out += "| uncertainty |";
  if (bungalow) out += " paper Table 1 (original code, validation off) |";
  for (const auto& run : runs) out += fmt::format(" {} success % [99% CI] |", run.label);
  out += "\n| ---: |";
  if (bungalow) out += " ---: |";
  for (std::size_t i = 0; i < runs.size(); ++i) out += " ---: |";
  out += "\n";
  for (std::size_t l = 0; l < first.levels.size(); ++l) {
    const double u = first.levels[l].uncertainty;
    out += fmt::format("| {:.1f} |", u);
    if (bungalow) {
      const auto row = table1_row(kPaperTable1, u);
      out += row ? fmt::format(" {:.2f} |", row->success_percent) : std::string(" |");
    }
    for (const auto& run : runs) {
      const LevelResult& x = run.result.levels[l];
      const auto [low, high] = success_ci99(x);
      out += fmt::format(" {:.2f} [{:.2f}, {:.2f}] |", x.success_percent(), low, high);
    }
    out += "\n";
  }
  out +=
      "\nPer episode: mean steps · redirects (human disturbed) · replans · holds; failures: stuck + catastrophic"
      " + waited out.\n\n| uncertainty |";
  for (const auto& run : runs) out += fmt::format(" {} |", run.label);
  out += "\n| ---: |";
  for (std::size_t i = 0; i < runs.size(); ++i) out += " :--- |";
  out += "\n";
  for (std::size_t l = 0; l < first.levels.size(); ++l) {
    out += fmt::format("| {:.1f} |", first.levels[l].uncertainty);
    for (const auto& run : runs) {
      const LevelResult& x = run.result.levels[l];
      out += fmt::format(" {:.1f} · {:.3f} · {:.3f} · {:.2f}; {} + {} + {} |", x.mean_steps(),
                         per_episode(x.redirects, x), per_episode(x.replans, x), per_episode(x.holds, x), x.stuck,
                         x.catastrophic, x.wait_limit + x.step_limit);
    }
    out += "\n";
  }
  return out;
}

std::string comparison_to_svg(const std::vector<ComparedRun>& runs) {
  constexpr double kWidth = 1010, kHeight = 430, kTop = 56, kBottom = 56, kPanel = 330, kGap = 90, kLeft = 60;
  const double plot_h = kHeight - kTop - kBottom;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n",
      kWidth, kHeight);
  if (runs.empty()) return s + "</svg>\n";
  const CampaignResult& first = runs.front().result;
  s += fmt::format(
      "<text x=\"{}\" y=\"20\" font-size=\"14\">{} — mission {}, {} episodes a level: hold strategies "
      "compared</text>\n",
      kLeft, first.environment, first.mission.name, first.episodes);
  // Left panel: success %, from a floor below every run's lowest 99% bound (rounded down to 10) to 100.
  double floor_pct = 100.0, top_rate = 0.0;
  for (const auto& run : runs) {
    for (const auto& l : run.result.levels) {
      floor_pct = std::min(floor_pct, success_ci99(l).first);
      top_rate = std::max({top_rate, per_episode(l.redirects, l), per_episode(l.replans, l)});
    }
  }
  floor_pct = std::max(0.0, std::floor(floor_pct / 10.0) * 10.0);
  if (floor_pct >= 100.0) floor_pct = 90.0;
  const double rate_top = top_rate <= 0.0 ? 1.0 : std::ceil(top_rate * 10.0) / 10.0;
  const double right_left = kLeft + kPanel + kGap;
  auto x_of = [&](double panel_left, double u) { return panel_left + u * kPanel; };
  auto y_pct = [&](double pct) { return kTop + (100.0 - pct) / (100.0 - floor_pct) * plot_h; };
  auto y_rate = [&](double r) { return kTop + (1.0 - r / rate_top) * plot_h; };
  for (int k = 0; k <= 5; ++k) {
    const double pct = floor_pct + (100.0 - floor_pct) * k / 5.0, rate = rate_top * k / 5.0;
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", kLeft, y_pct(pct),
                     kLeft + kPanel, y_pct(pct));
    s +=
        fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.0f}%</text>\n", kLeft - 6, y_pct(pct) + 4, pct);
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", right_left,
                     y_rate(rate), right_left + kPanel, y_rate(rate));
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.2f}</text>\n", right_left - 6,
                     y_rate(rate) + 4, rate);
  }
  for (double left : {kLeft, right_left}) {
    for (int tenth = 0; tenth <= 10; tenth += 2) {
      s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.1f}</text>\n", x_of(left, tenth / 10.0),
                       kTop + plot_h + 18, tenth / 10.0);
    }
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">human uncertainty</text>\n", left + kPanel / 2,
                     kTop + plot_h + 38);
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>\n", left, kTop,
                     kPanel, plot_h);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\">success % (bands: 99% Wilson intervals)</text>\n", kLeft, kTop - 8);
  s += fmt::format("<text x=\"{}\" y=\"{}\">per episode: redirects (solid), replans (dashed)</text>\n", right_left,
                   kTop - 8);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const char* colour = kColours[i % kColours.size()];
    std::string upper, lower, line, redirects, replans;
    const auto& levels = runs[i].result.levels;
    for (const auto& l : levels) {
      const auto [low, high] = success_ci99(l);
      upper += fmt::format("{:.1f},{:.1f} ", x_of(kLeft, l.uncertainty), y_pct(high));
      line += fmt::format("{:.1f},{:.1f} ", x_of(kLeft, l.uncertainty), y_pct(l.success_percent()));
      redirects += fmt::format("{:.1f},{:.1f} ", x_of(right_left, l.uncertainty), y_rate(per_episode(l.redirects, l)));
      replans += fmt::format("{:.1f},{:.1f} ", x_of(right_left, l.uncertainty), y_rate(per_episode(l.replans, l)));
    }
    for (auto it = levels.rbegin(); it != levels.rend(); ++it) {
      lower += fmt::format("{:.1f},{:.1f} ", x_of(kLeft, it->uncertainty), y_pct(success_ci99(*it).first));
    }
    s += fmt::format("<polygon points=\"{}{}\" fill=\"{}\" fill-opacity=\"0.2\" stroke=\"none\"/>\n", upper, lower,
                     colour);
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", line, colour);
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", redirects, colour);
    s += fmt::format(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" "
        "stroke-dasharray=\"6 4\"/>\n",
        replans, colour);
    const double ly = kTop + 12 + 20.0 * static_cast<double>(i);
    const double lx = right_left + kPanel + 14;
    s += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"3\"/>"
        "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n",
        lx, ly, lx + 22, ly, colour, lx + 28, ly + 4, runs[i].label);
  }
  s += "</svg>\n";
  return s;
}

}  // namespace carepath::planner
