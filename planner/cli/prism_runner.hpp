// The PRISM-language path shared by `carepath check MODEL.prism` and `carepath prism` (carepath-prism):
// read the model and its properties, expand the constants' settings (PRISM's experiments), build the model
// for each setting of its constants, and check each property for each setting of the properties' ones.
#pragma once

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace carepath::cli {

struct PrismRequest {
  std::string model_path;
  std::string properties_path;            ///< optional
  std::vector<std::string> properties;    ///< given one by one (-p, -pctl), after the file's
  std::string inline_source_name = "-p";  ///< how errors name the one-by-one properties
  std::vector<std::string> selection;     ///< property names or 1-based numbers (-prop); empty: all
  std::vector<mdp::prism::ConstantSetting> constants;
  mdp::prism::BuildOptions build;
  mdp::SolverOptions solver;
  bool exact = false;  ///< rational arithmetic (PropertySource::check_exact; PRISM's -exact)
};

/// One check: which property, with which constants, and its result (or the error that stopped it).
struct PrismCheck {
  std::size_t property = 0;
  std::string text;
  mdp::prism::ConstantValues property_constants;  ///< the properties' undefined constants in this run
  /// The solver's result when the property is one P or R operator it solved; otherwise one made from the
  /// property's value (a number; booleans as 0 and 1), what it is worth and its iteration count.
  std::optional<mdp::Result> result;
  std::optional<mdp::prism::PropertyResult> outcome;  ///< the property's result as PRISM types it
  std::string error;
  double check_seconds = 0.0;
};

struct PrismSources {
  mdp::prism::ModelSource model;
  std::optional<mdp::prism::PropertySource> properties;
  std::vector<std::size_t> selected;  ///< the properties to check, in order
  double parse_seconds = 0.0;
};

/// The settings of `--const` options (each NAME=VALUE[,NAME=LOW:STEP:HIGH...]), in order; throws
/// std::invalid_argument "--const ..." for one that does not parse.
[[nodiscard]] std::vector<mdp::prism::ConstantSetting> const_options(const std::vector<std::string>& texts);

/// Reads the model and properties; throws with the file's message on an error.
[[nodiscard]] PrismSources read_prism_sources(const PrismRequest& request);

/// Every setting of the model's undefined constants (one empty setting when it has none).
[[nodiscard]] std::vector<mdp::prism::ConstantValues> model_settings(const PrismSources& sources,
                                                                     const PrismRequest& request);
/// Every setting of the properties' undefined constants.
[[nodiscard]] std::vector<mdp::prism::ConstantValues> property_settings(const PrismSources& sources,
                                                                        const PrismRequest& request);

/// The selected properties' checks on one built model, each with every property setting (PRISM's order:
/// property by property, the last constant varying fastest). A property that cannot be checked gets its
/// error; a fault of the model itself (a missing constant) is thrown.
[[nodiscard]] std::vector<PrismCheck> check_all(const PrismSources& sources, const PrismRequest& request,
                                                mdp::prism::BuiltModel& built, mdp::Solver& solver);

/// "N=1, x=0.5" for messages and headers.
[[nodiscard]] std::string describe_constants(const mdp::prism::ConstantValues& constants);

/// Writes the model's explicit files (PRISM's -exportmodel .all) into `directory` as BASE.tra, ...,
/// atomically; returns the files written.
std::vector<std::string> export_model(const mdp::prism::BuiltModel& built, const std::string& directory,
                                      const std::string& base);

}  // namespace carepath::cli
