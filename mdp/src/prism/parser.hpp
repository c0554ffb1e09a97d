// Internal: a recursive-descent parser for PRISM's modelling language and its expressions (the grammar of
// PRISM's PrismParser.jj, precedence and associativity included). Property syntax builds on it.
#pragma once

#include "ast.hpp"
#include "lexer.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism::detail {

/// A lexeme as an error message names it ("the end of the file", "'x'", "the keyword 'module'").
std::string describe(const Lexeme& l);

class Parser {
 public:
  /// Nesting of expressions beyond which parsing stops with an error instead of exhausting the stack (here
  /// or in the passes over the tree): parentheses, !, unary minus and ? : while parsing, and the depth of
  /// the tree built (a chain of 5000 subtractions is 5000 deep).
  static constexpr int kMaxDepth = 2000;
  /// Bytes of stack the expression recursion may use (see enter()); a release build needs well under a
  /// megabyte for kMaxDepth levels.
  static constexpr std::uintptr_t kStackBudget = std::uintptr_t{4} << 20;

  Parser(std::string_view source, std::string file);

  [[nodiscard]] ModelFile parse_model_file();
  /// One expression that must use the whole text.
  [[nodiscard]] Expression parse_single_expression();

  // For the property parser: an expression at PRISM's top (? :) level, with labels ("a") allowed.
  [[nodiscard]] Expression parse_expression(bool labels_allowed);

  [[nodiscard]] const Lexeme& peek(std::size_t ahead = 0) const noexcept {
    const std::size_t i = next_ + ahead;
    return i < lexemes_.size() ? lexemes_[i] : lexemes_.back();
  }
  /// The lexeme taken last (the first one before anything was taken).
  [[nodiscard]] const Lexeme& previous() const noexcept { return lexemes_[next_ == 0 ? 0 : next_ - 1]; }
  const Lexeme& take() noexcept {
    const Lexeme& l = lexemes_[next_];
    if (next_ + 1 < lexemes_.size()) ++next_;
    return l;
  }
  [[nodiscard]] bool next_is(Token token) const noexcept { return peek().token == token; }
  [[nodiscard]] bool next_is(Keyword keyword) const noexcept {
    return peek().token == Token::kKeyword && peek().keyword == keyword;
  }
  bool accept(Token token);
  bool accept(Keyword keyword);
  const Lexeme& expect(Token token, std::string_view context);
  void expect(Keyword keyword, std::string_view context);
  std::string expect_identifier(std::string_view context);
  [[noreturn]] void fail_here(const std::string& problem) const;
  /// Refuses a construct carepath does not check (throws Unsupported at the next lexeme).
  [[noreturn]] void refuse_here(const std::string& problem) const;
  /// After an error was caught mid-expression: forget the nesting left open.
  void reset_nesting() noexcept {
    depth_ = 0;
    labels_allowed_ = false;
  }
  [[noreturn]] void fail_at(Position at, const std::string& problem) const;
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] static Position position_of(const Lexeme& l) noexcept { return {l.line, l.column}; }

  /// Hooks for the property language: called at the bottom level of an expression when the next token starts
  /// no model-language expression (P, R, S, ...). Default: none.
  using BasicHook = bool (*)(Parser& parser, Expression& out, void* context);
  void set_basic_hook(BasicHook hook, void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
  }

 private:
  static constexpr int kImpliesLevel = 0;
  Expression parse_ite();
  Expression parse_binary(int min_level);
  Expression parse_prefix(int level);
  Expression parse_basic();
  [[nodiscard]] bool at_not() const noexcept { return next_is(Token::kNot); }
  void set_depth(Expression& e);
  Expression parse_function(std::string name, Position at);
  void enter(Position at);
  void leave() noexcept { --depth_; }

  void parse_constant(ModelFile& file, ValueType type, Position at);
  // The model file's items (parse_model_file), each after its keyword.
  bool parse_keyword_item(ModelFile& file, const Lexeme& l, Position at);
  void parse_typed_constant(ModelFile& file, Position at);
  void parse_formula(ModelFile& file);
  void parse_label(ModelFile& file);
  void parse_system(ModelFile& file, Position at);
  VariableDecl parse_declaration();
  Module parse_module(Position at);
  Command parse_command();
  Update parse_update(std::optional<Expression> probability, Position at);
  RewardStructDecl parse_rewards(Position at);
  SystemExpr parse_system_full_parallel();
  SystemExpr parse_system_interleaved();
  SystemExpr parse_system_parallel();
  SystemExpr parse_system_hide_rename();
  SystemExpr parse_system_atomic();

  std::string_view source_;
  std::string file_;
  std::vector<Lexeme> lexemes_;
  std::size_t next_ = 0;
  int depth_ = 0;
  std::uintptr_t stack_base_ = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  bool labels_allowed_ = false;
  BasicHook hook_ = nullptr;
  void* hook_context_ = nullptr;
};

}  // namespace carepath::mdp::prism::detail
