// PRISM's regression tests run natively (PRISM's `prism -test` and etc/scripts/prism-test, prism-auto's
// matching mode): tests found as prism-auto finds them, each .args line a run configuration, each property's
// `// RESULT: x` checked as prism.ResultTesting checks it (relative tolerance 1e-5, fractions, true/false,
// Infinity, NaN, Error[:words], ?).
#pragma once

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/solver.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace carepath::mdp::prism {

/// One run: a model, a properties file and the switches of one line of their .args files.
struct RegressionCase {
  std::filesystem::path model;
  std::filesystem::path properties;
  std::vector<std::string> switches;  ///< the model's .args line, then the properties file's
};

/// The runs a path holds: for a model file, each of its .args lines with each properties file whose name
/// starts with the model's and each of that file's .args lines; for a properties file, the same with the
/// models whose names it starts with; for a folder, every model in it and below (sub-folders first, names in
/// order). Throws std::invalid_argument for a path that does not exist.
[[nodiscard]] std::vector<RegressionCase> find_regression_cases(const std::filesystem::path& path);

struct RegressionOptions {
  SolverOptions solver{};  ///< switches in .args adjust a copy (-e, -maxiters, -ii, ...)
  std::uint64_t max_states = 5'000'000;
};

struct RegressionRecord {
  enum class Status { kPass, kFail, kSkip } status = Status::kSkip;
  std::string properties;  ///< the properties file
  std::uint32_t line = 0;  ///< where the property starts (0: the whole run)
  std::string property;    ///< as written
  std::string switches;    ///< the run's switches, joined
  std::string constants;   ///< "N=2, p=0.5" (model and property constants)
  std::string expected;    ///< the RESULT specification
  std::string got;         ///< what carepath computed (a value, or the error)
  std::string reason;      ///< FAIL: why; SKIP: the construct or switch outside carepath's scope
  double seconds = 0.0;
};
[[nodiscard]] std::string_view status_name(RegressionRecord::Status status) noexcept;

/// Runs one case; `emit` receives each record as it is made (PRISM's order: model setting, property,
/// property setting).
void run_regression_case(const RegressionCase& test, const RegressionOptions& options, Solver& solver,
                         const std::function<void(RegressionRecord)>& emit);

/// Compares a result with a RESULT specification as PRISM's test mode does; returns an empty string when
/// it matches, else why not. `constants` gives the values RESULT expressions may read.
[[nodiscard]] std::string compare_with_expected(const std::string& expected, const Value& value,
                                                const std::optional<std::pair<double, double>>& range,
                                                const ConstantValues& constants);

}  // namespace carepath::mdp::prism
