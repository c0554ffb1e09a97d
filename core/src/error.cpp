// EnvironmentError: one-line messages "<file>: <pointer>: <problem>".
#include <carepath/core/error.hpp>

namespace carepath::core {
namespace {
std::string compose(const std::string& file, const std::string& pointer, const std::string& problem) {
  std::string message;
  if (!file.empty()) message += file + ": ";
  if (!pointer.empty()) message += pointer + ": ";
  message += problem;
  return message;
}
}  // namespace

EnvironmentError::EnvironmentError(std::string file, std::string pointer, std::string problem)
    : std::runtime_error(compose(file, pointer, problem)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      problem_(std::move(problem)) {}

}  // namespace carepath::core
