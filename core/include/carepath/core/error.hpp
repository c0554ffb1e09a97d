// Error type of the core module: environment files and models that fail validation.
// Messages name the file, the JSON pointer or field, and what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace carepath::core {

/// Thrown when an environment cannot be built or read. what() is one line:
/// "<file>: <json pointer>: <what is wrong>" (file and pointer omitted when unknown).
class EnvironmentError : public std::runtime_error {
 public:
  EnvironmentError(std::string file, std::string pointer, std::string problem);

  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& pointer() const noexcept { return pointer_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string problem_;
};

}  // namespace carepath::core
