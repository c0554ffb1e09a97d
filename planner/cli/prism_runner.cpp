// Reading a PRISM model and its properties, expanding -const settings, and checking property by property.
#include "prism_runner.hpp"

#include <carepath/core/environment_io.hpp>

#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace carepath::cli {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The settings whose names the given constants declare (the rest go to the other file).
std::vector<mdp::prism::ConstantSetting> settings_for(const std::vector<mdp::prism::ConstantSetting>& all,
                                                      const std::vector<mdp::prism::UndefinedConstant>& declared) {
  std::vector<mdp::prism::ConstantSetting> out;
  for (const auto& s : all) {
    for (const auto& d : declared) {
      if (d.name == s.name) out.push_back(s);
    }
  }
  return out;
}

}  // namespace

PrismSources read_prism_sources(const PrismRequest& request) {
  const auto t0 = Clock::now();
  PrismSources sources{mdp::prism::ModelSource::read(request.model_path), std::nullopt, {}, 0.0};
  if (!request.properties_path.empty()) {
    sources.properties = mdp::prism::PropertySource::read(request.properties_path, sources.model);
  } else if (!request.properties.empty()) {
    sources.properties = mdp::prism::PropertySource::parse("", sources.model, request.inline_source_name);
  }
  for (const auto& text : request.properties) sources.properties->add(text, request.inline_source_name);
  if (sources.properties) {
    if (request.selection.empty()) {
      for (std::size_t i = 0; i < sources.properties->size(); ++i) sources.selected.push_back(i);
    }
    for (const auto& name : request.selection) {
      const std::ptrdiff_t i = sources.properties->find(name);
      if (i < 0) {
        throw std::invalid_argument("no property " + name + " (there are " +
                                    std::to_string(sources.properties->size()) +
                                    "; give a 1-based number or a property's name)");
      }
      sources.selected.push_back(static_cast<std::size_t>(i));
    }
  }
  // Every setting must name an undefined constant of the model or of the properties.
  for (const auto& s : request.constants) {
    bool known = false;
    for (const auto& u : sources.model.undefined_constants()) known = known || u.name == s.name;
    if (sources.properties) {
      for (const auto& u : sources.properties->undefined_constants()) known = known || u.name == s.name;
    }
    if (!known)
      throw std::invalid_argument("--const " + s.name + ": not an undefined constant of the model or its properties");
  }
  sources.parse_seconds = seconds_since(t0);
  return sources;
}

std::vector<mdp::prism::ConstantValues> model_settings(const PrismSources& sources, const PrismRequest& request) {
  const auto& declared = sources.model.undefined_constants();
  return mdp::prism::expand_constant_settings(settings_for(request.constants, declared), declared);
}

std::vector<mdp::prism::ConstantValues> property_settings(const PrismSources& sources, const PrismRequest& request) {
  if (!sources.properties) return {{}};
  const auto& declared = sources.properties->undefined_constants();
  return mdp::prism::expand_constant_settings(settings_for(request.constants, declared), declared);
}

std::vector<PrismCheck> check_all(const PrismSources& sources, const PrismRequest& request,
                                  mdp::prism::BuiltModel& built, mdp::Solver& solver) {
  std::vector<PrismCheck> out;
  if (!sources.properties) return out;
  const auto settings = property_settings(sources, request);
  mdp::ModelAnalysis analysis(built.model);  // what every property's check reuses on this model
  // The file's labels join the model once per setting (they may read the properties' constants).
  for (const std::size_t i : sources.selected) {
    for (const auto& setting : settings) {
      PrismCheck check;
      check.property = i;
      check.text = sources.properties->text(i);
      check.property_constants = setting;
      const auto t0 = Clock::now();
      try {
        check.outcome = request.exact ? sources.properties->check_exact(i, built, setting, request.solver, solver)
                                      : sources.properties->check(i, built, setting, request.solver, solver, &analysis);
        const mdp::prism::PropertyResult& o = *check.outcome;
        if (o.solve) {
          check.result = o.solve;
        } else {
          mdp::Result r;
          r.value = r.lower = r.upper = o.value.to_double();
          r.guarantee = o.guarantee == mdp::Guarantee::kSoundBounds ? mdp::Guarantee::kEstimate : o.guarantee;
          r.status = o.status;
          r.iterations = o.iterations;
          r.methods = o.methods;
          check.result = r;
        }
      } catch (const std::exception& e) {
        check.error = e.what();
      }
      check.check_seconds = seconds_since(t0);
      out.push_back(std::move(check));
    }
  }
  return out;
}

std::string describe_constants(const mdp::prism::ConstantValues& constants) {
  std::string s;
  for (const auto& [name, value] : constants) {
    if (!s.empty()) s += ", ";
    s += name + "=" + value.to_string();
  }
  return s;
}

std::vector<mdp::prism::ConstantSetting> const_options(const std::vector<std::string>& texts) {
  std::vector<mdp::prism::ConstantSetting> settings;
  for (const auto& text : texts) {
    try {
      for (auto& s : mdp::prism::parse_constant_settings(text)) settings.push_back(std::move(s));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--const ") + e.what());
    }
  }
  return settings;
}

std::vector<std::string> export_model(const mdp::prism::BuiltModel& built, const std::string& directory,
                                      const std::string& base) {
  std::filesystem::create_directories(directory);
  std::vector<std::string> written;
  mdp::prism::export_explicit(built, (std::filesystem::path(directory) / base).string(),
                              [&](const std::string& file, const std::string& contents) {
                                core::write_file_atomically(file, contents);
                                written.push_back(file);
                              });
  return written;
}

}  // namespace carepath::cli
