// PRISM properties over PRISM-language models: properties files (constants, labels, named properties) and
// the operators the engine checks — P and R, =? with min/max, F, U, step bounds — whose state formulas
// are full PRISM expressions over the model's variables, constants, formulas and labels (PRISM manual,
// "Property Specification"). Other operators are refused with a clear message.
#pragma once

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/property.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism {

namespace detail {
struct PropertyFile;
}

class PropertySource {
 public:
  /// Reads a properties file for `model`. Throws LanguageError (file:line:column) for a syntax, name or
  /// type error, or for an operator carepath does not check.
  [[nodiscard]] static PropertySource read(const std::filesystem::path& path, const ModelSource& model);
  /// Parses properties-file text (properties separated by ';', labels, constants).
  [[nodiscard]] static PropertySource parse(std::string_view text, const ModelSource& model,
                                            std::string name = "<properties>");
  /// A property alone, as given to -p (appended after the file's properties, if any).
  void add(std::string_view text, std::string name = "-p");

  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] const std::string& text(std::size_t i) const;           ///< as written
  [[nodiscard]] const std::string& property_name(std::size_t i) const;  ///< "name" of "name": ..., else empty
  /// The index of the property named `name`, or of the 1-based number `name`; -1 when there is none.
  [[nodiscard]] std::ptrdiff_t find(std::string_view name) const noexcept;
  /// The file's constants declared without a value (given by --const, ranges included).
  [[nodiscard]] const std::vector<UndefinedConstant>& undefined_constants() const noexcept;

  /// Adds the file's labels to the built model (replacing any of the same name): PRISM's :proplabels.
  /// `constants` gives the properties' undefined constants (extra names are ignored).
  void define_labels(BuiltModel& built, const ConstantValues& constants) const;
  /// Property i on the built model, its state formulas evaluated to sets of the model's states (so the
  /// result only applies to that model). Throws LanguageError or ModelError (an unknown label, ...).
  [[nodiscard]] Property instantiate(std::size_t i, const BuiltModel& built, const ConstantValues& constants) const;

 private:
  std::shared_ptr<detail::PropertyFile> file_;
};

}  // namespace carepath::mdp::prism
