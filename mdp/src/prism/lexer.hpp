// Internal: the tokens of PRISM's modelling and property languages (PRISM's PrismParser.jj token set),
// each with its line and column, for the recursive-descent parser in parser.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism::detail {

enum class Token : std::uint8_t {
  kEnd,
  // literals and names
  kInteger,     ///< [1-9][0-9]* | 0
  kReal,        ///< digits with a '.' or an exponent
  kIdentifier,  ///< [_a-zA-Z][_a-zA-Z0-9]*, not a keyword
  kPrimed,      ///< an identifier followed by ', as in (x'=1); text holds the name without the prime
  // punctuation and operators
  kNot,
  kAnd,
  kOr,
  kImplies,
  kIff,
  kArrow,
  kColon,
  kSemicolon,
  kComma,
  kDots,
  kLParen,
  kRParen,
  kLBracket,
  kRBracket,
  kLBrace,
  kRBrace,
  kEq,
  kNe,
  kLt,
  kGt,
  kLe,
  kGe,
  kPlus,
  kMinus,
  kTimes,
  kDivide,
  kPower,
  kRename,
  kQuestion,
  kQuote,
  // keywords (PRISM's reserved words)
  kKeyword,
};

/// PRISM's reserved words. A keyword token's `keyword` field holds one of these.
enum class Keyword : std::uint8_t {
  kNone,
  kA,
  kBool,
  kClock,
  kConst,
  kCtmc,
  kC,
  kDouble,
  kDtmc,
  kE,
  kEndInit,
  kEndInvariant,
  kEndModule,
  kEndObservables,
  kEndRewards,
  kEndSystem,
  kFalse,
  kFormula,
  kFilter,
  kFunc,
  kF,
  kGlobal,
  kG,
  kInit,
  kInvariant,
  kI,
  kInt,
  kLabel,
  kMax,
  kMdp,
  kMin,
  kModule,
  kX,
  kNondeterministic,
  kObservable,
  kObservables,
  kPmax,
  kPmin,
  kP,
  kPomdp,
  kPopta,
  kProbabilistic,
  kProb,
  kPta,
  kRate,
  kRewards,
  kRmax,
  kRmin,
  kR,
  kS,
  kStochastic,
  kSystem,
  kTrue,
  kU,
  kW,
  // recognised to be refused with a clear message (PRISM has them as keywords too)
  kMaxMax,
  kMaxMin,
  kMinMax,
  kMinMin,
  kPmaxmax,
  kPmaxmin,
  kPminmax,
  kPminmin,
  kRmaxmax,
  kRmaxmin,
  kRminmax,
  kRminmin,
};

struct Lexeme {
  Token token = Token::kEnd;
  Keyword keyword = Keyword::kNone;
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  std::string_view text;  ///< the characters as written (into the source, which outlives the lexemes)
};

/// The spelling of a token kind or keyword, for messages ("';'", "'endmodule'").
[[nodiscard]] std::string spelling(Token token, Keyword keyword = Keyword::kNone);

/// Splits `source` into lexemes (comments and white space dropped), ending with one kEnd. Throws
/// LanguageError (file:line:column) at a character that starts no token or a PRISM preprocessor block.
[[nodiscard]] std::vector<Lexeme> tokenize(std::string_view source, const std::string& file);

}  // namespace carepath::mdp::prism::detail
