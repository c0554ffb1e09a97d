// Reader and writer of environment files (JSON, format "york-env/1", schema in docs/formats.md),
// with the carepath extension of an explicit outcome triple per risk level.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/error.hpp>

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::core {

inline constexpr std::string_view kEnvironmentFormat = "york-env/1";
/// The version of carepath's mission extension (phases, events, human_present) inside a york-env/1 mission.
inline constexpr std::string_view kMissionFormat = "carepath-mission/1";

struct LoadedEnvironment {
  Environment environment;
  std::vector<std::string> warnings;  ///< e.g. a disconnected graph; one line each, naming the file.
};

/// Parses environment JSON text. `source_name` names the input in errors and warnings.
/// Throws EnvironmentError naming the source, the JSON pointer and the problem.
[[nodiscard]] LoadedEnvironment parse_environment(std::string_view json_text, const std::string& source_name);

/// Reads an environment file. Throws EnvironmentError (also when the file cannot be opened).
[[nodiscard]] LoadedEnvironment read_environment(const std::filesystem::path& path);

/// Writes the environment as york-env/1 JSON (explicit triples only where the input had them).
void write_environment(std::ostream& out, const Environment& environment);
[[nodiscard]] std::string environment_to_json(const Environment& environment);

/// A mission's phases and events as carepath-mission/1 JSON text (`{"phases": [...], "events": [...]}`), for
/// formats that embed a mission (campaign results), and back; the reader is the environment reader's own, so
/// its errors name `source` and the JSON pointer (node ids are checked against kMaxNodeId only).
[[nodiscard]] std::string mission_phases_to_json(const std::vector<MissionPhase>& phases,
                                                 const std::vector<TaskEvent>& events);
void mission_phases_from_json(std::string_view text, const std::string& source, std::vector<MissionPhase>& phases,
                              std::vector<TaskEvent>& events);

/// Writes the file atomically (a temporary beside it, then rename). Throws EnvironmentError on failure.
void save_environment(const std::filesystem::path& path, const Environment& environment);

/// Replaces `path` with `content` atomically: written to a temporary in the same folder, then renamed.
/// Throws std::runtime_error naming the file on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// The whole content of a file. Throws EnvironmentError ("PATH: cannot open the file for reading", or a read
/// error) naming the file.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

}  // namespace carepath::core
