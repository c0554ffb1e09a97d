// Content hashes that identify what a result was computed from: SHA-256 (FIPS 180-4) of bytes, and of an
// environment's canonical form (environment_to_json), so that results can be cited and shards checked.
#pragma once

#include <carepath/core/environment.hpp>

#include <string>
#include <string_view>

namespace carepath::core {

/// SHA-256 of `bytes`, as 64 lowercase hex digits (what `sha256sum` prints).
[[nodiscard]] std::string sha256_hex(std::string_view bytes);

/// SHA-256 of the environment's canonical york-env/1 text (environment_to_json): equal for two files that
/// describe the same home whatever their formatting, different when any node, edge, level, triple, safe node
/// or mission differs.
[[nodiscard]] std::string environment_content_hash(const Environment& environment);

}  // namespace carepath::core
