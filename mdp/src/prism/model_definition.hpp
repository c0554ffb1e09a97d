// Internal: a PRISM model file after PRISM's static checks (ModulesFile.tidyUp): formulas expanded, renamed
// modules expanded, every name resolved to a constant or a variable, types checked, actions numbered in
// PRISM's order. Constants stay symbolic until build() gives the undefined ones their values.
#pragma once

#include "ast.hpp"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace carepath::mdp::prism::detail {

struct ModelDefinition {
  std::string name;                           ///< the file, for messages
  std::shared_ptr<const std::string> source;  ///< the model's text
  ModelType type = ModelType::kMdp;

  struct Constant {
    std::string name;
    ValueType type = ValueType::kInt;
    std::optional<Expression> value;  ///< resolved; empty for an undefined constant
    Position position;
  };
  std::vector<Constant> constants;              ///< file order
  std::vector<std::uint32_t> evaluation_order;  ///< indices into constants, each after those it reads
  std::vector<UndefinedConstant> undefined;     ///< file order

  struct Variable {
    std::string name;
    VariableDecl::Kind kind = VariableDecl::Kind::kRange;
    std::optional<Expression> low, high, init;  ///< constant expressions (resolved)
    std::int32_t module = -1;                   ///< -1: global
    Position position;
  };
  std::vector<Variable> variables;  ///< PRISM's order: globals, then each module's in module order

  struct CommandDef {
    std::uint32_t action = 0;  ///< 0: unlabelled; a: actions[a - 1]
    Expression guard;
    std::vector<Update> updates;  ///< assignments resolved (variable_index)
    Position position;
    std::string_view text;  ///< into `source`
  };
  struct ModuleDef {
    std::string name;
    std::vector<CommandDef> commands;
    std::vector<std::uint32_t> alphabet;  ///< the actions its commands carry (ascending)
    Position position;
  };
  std::vector<ModuleDef> modules;
  std::vector<std::string> actions;  ///< synchronising action names in PRISM's order (first use, module by module)

  std::vector<NamedExpression> labels;    ///< resolved, boolean
  std::vector<NamedExpression> formulas;  ///< expanded and resolved (properties may use them)

  struct RewardItemDef {
    bool transition = false;
    std::uint32_t action =
        0;  ///< transition items: 0 for "[]", otherwise the action; kNoAction if the model has no such action
    Expression guard, value;
    Position position;
  };
  static constexpr std::uint32_t kNoAction = 0xFFFFFFFFu;
  struct RewardDef {
    std::string name;
    std::vector<RewardItemDef> items;
    Position position;
  };
  std::vector<RewardDef> rewards;

  std::optional<Expression> init;  ///< init ... endinit, resolved
  std::optional<SystemExpr> system;
  std::vector<std::string> warnings;

  /// Name lookups, filled by check_model once each list is complete (linear scans before).
  std::unordered_map<std::string_view, std::int32_t> constant_index, variable_index;
  std::unordered_map<std::string_view, std::uint32_t> action_index;
  void index_constants();
  void index_variables();
  void index_actions();

  [[nodiscard]] std::int32_t find_constant(std::string_view n) const noexcept;
  [[nodiscard]] std::int32_t find_variable(std::string_view n) const noexcept;
  [[nodiscard]] const NamedExpression* find_formula(std::string_view n) const noexcept;
  [[nodiscard]] std::uint32_t find_action(std::string_view n) const noexcept;  ///< 0 when unknown
  [[nodiscard]] std::vector<std::string> variable_names() const;
};

/// Runs PRISM's static checks; throws LanguageError naming file:line:column.
[[nodiscard]] ModelDefinition check_model(ModelFile file);

/// Resolves the identifiers of an expression against a checked model (formulas expanded, constants and
/// variables by index; `extra_constants` are further constants, e.g. a properties file's, numbered after
/// the model's) and type-checks it. Throws LanguageError for an unknown name.
struct ExtraConstant {
  std::string name;
  ValueType type = ValueType::kInt;
};
/// `operator_type` types property operators (see TypeContext); empty where they are not allowed.
void resolve(Expression& e, const ModelDefinition& model, const std::vector<ExtraConstant>& extra_constants,
             const std::string& file, const std::function<ValueType(Expression&)>& operator_type = {});

}  // namespace carepath::mdp::prism::detail
