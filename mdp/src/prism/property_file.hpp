// Internal: a parsed PRISM properties file (PrismParser.jj's PropertiesFile): its constants, labels and
// properties, as the property parser builds them and properties.cpp resolves and checks them.
#pragma once

#include <carepath/mdp/prism_properties.hpp>

#include "ast.hpp"
#include "model_definition.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism::detail {


struct ParsedProperty {
  std::string name;  ///< "name": ...
  std::string text;  ///< as written
  Position position;
  Property::Kind kind = Property::Kind::kProbability;
  std::optional<Objective> objective;
  std::string reward_name;
  std::optional<Expression> reward_index;  ///< R{k}
  std::optional<Expression> left;          ///< φ of φ U ψ
  Expression target;
  std::optional<Expression> bound;
  bool strict_bound = false;  ///< F<k rather than F<=k
};

struct PropertyFile {
  std::shared_ptr<const ModelDefinition> model;
  std::string name;
  std::vector<ExtraConstant> constant_types;  ///< the file's constants, numbered after the model's
  std::vector<std::optional<Expression>> constant_values;
  std::vector<Position> constant_positions;
  std::vector<std::uint32_t> constant_order;  ///< evaluation order (indices into the file's constants)
  std::vector<UndefinedConstant> undefined;
  std::vector<NamedExpression> labels;
  std::vector<ParsedProperty> properties;
};

/// Parses properties-file text into `file` (appending): constants, labels and properties; `single` refuses
/// more than one property (a -p argument). Throws LanguageError.
void parse_properties(std::string_view text, const std::string& name, PropertyFile& file, bool single);

}  // namespace carepath::mdp::prism::detail
