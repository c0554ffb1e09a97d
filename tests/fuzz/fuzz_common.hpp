// Shared by the libFuzzer targets (issue 23): the input written to a file of this process (the readers take
// paths), and the errors a reader may throw for bad input — anything else escaping is a finding.
#pragma once

#include <carepath/core/error.hpp>
#include <carepath/mdp/model.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace carepath::fuzz {

/// A file of this process holding `bytes` (rewritten on each call).
inline std::filesystem::path as_file(std::string_view bytes, const std::string& extension) {
  const auto path =
      std::filesystem::temp_directory_path() / ("carepath-fuzz-" + std::to_string(::getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// Runs `call`; the errors bad input is documented to raise are expected, others propagate to libFuzzer.
template <class Call>
void expecting_input_errors(Call&& call) {
  try {
    call();
  } catch (const mdp::ModelError&) {
  } catch (const std::invalid_argument&) {
  } catch (const core::EnvironmentError&) {
  }
}

/// Splits the input at the first line "----" into two parts (e.g. a .tra and its .lab).
inline std::pair<std::string_view, std::string_view> split_parts(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const auto at = all.find("\n----\n");
  if (at == std::string_view::npos) return {all, {}};
  return {all.substr(0, at + 1), all.substr(at + 6)};
}

}  // namespace carepath::fuzz
