// The PRISM token set: PrismParser.jj's keywords, operators and literal shapes, with line and column.
#include "lexer.hpp"

#include <carepath/mdp/prism_language.hpp>

#include <array>
#include <utility>

namespace carepath::mdp::prism::detail {
namespace {

struct KeywordEntry {
  std::string_view text;
  Keyword keyword;
};

constexpr std::array kKeywords{
    KeywordEntry{"A", Keyword::kA},
    KeywordEntry{"bool", Keyword::kBool},
    KeywordEntry{"clock", Keyword::kClock},
    KeywordEntry{"const", Keyword::kConst},
    KeywordEntry{"ctmc", Keyword::kCtmc},
    KeywordEntry{"C", Keyword::kC},
    KeywordEntry{"double", Keyword::kDouble},
    KeywordEntry{"dtmc", Keyword::kDtmc},
    KeywordEntry{"E", Keyword::kE},
    KeywordEntry{"endinit", Keyword::kEndInit},
    KeywordEntry{"endinvariant", Keyword::kEndInvariant},
    KeywordEntry{"endmodule", Keyword::kEndModule},
    KeywordEntry{"endobservables", Keyword::kEndObservables},
    KeywordEntry{"endrewards", Keyword::kEndRewards},
    KeywordEntry{"endsystem", Keyword::kEndSystem},
    KeywordEntry{"false", Keyword::kFalse},
    KeywordEntry{"formula", Keyword::kFormula},
    KeywordEntry{"filter", Keyword::kFilter},
    KeywordEntry{"func", Keyword::kFunc},
    KeywordEntry{"F", Keyword::kF},
    KeywordEntry{"global", Keyword::kGlobal},
    KeywordEntry{"G", Keyword::kG},
    KeywordEntry{"init", Keyword::kInit},
    KeywordEntry{"invariant", Keyword::kInvariant},
    KeywordEntry{"I", Keyword::kI},
    KeywordEntry{"int", Keyword::kInt},
    KeywordEntry{"label", Keyword::kLabel},
    KeywordEntry{"maxmax", Keyword::kMaxMax},
    KeywordEntry{"maxmin", Keyword::kMaxMin},
    KeywordEntry{"max", Keyword::kMax},
    KeywordEntry{"mdp", Keyword::kMdp},
    KeywordEntry{"minmax", Keyword::kMinMax},
    KeywordEntry{"minmin", Keyword::kMinMin},
    KeywordEntry{"min", Keyword::kMin},
    KeywordEntry{"module", Keyword::kModule},
    KeywordEntry{"X", Keyword::kX},
    KeywordEntry{"nondeterministic", Keyword::kNondeterministic},
    KeywordEntry{"observable", Keyword::kObservable},
    KeywordEntry{"observables", Keyword::kObservables},
    KeywordEntry{"Pmaxmax", Keyword::kPmaxmax},
    KeywordEntry{"Pmaxmin", Keyword::kPmaxmin},
    KeywordEntry{"Pmax", Keyword::kPmax},
    KeywordEntry{"Pminmax", Keyword::kPminmax},
    KeywordEntry{"Pminmin", Keyword::kPminmin},
    KeywordEntry{"Pmin", Keyword::kPmin},
    KeywordEntry{"P", Keyword::kP},
    KeywordEntry{"pomdp", Keyword::kPomdp},
    KeywordEntry{"popta", Keyword::kPopta},
    KeywordEntry{"probabilistic", Keyword::kProbabilistic},
    KeywordEntry{"prob", Keyword::kProb},
    KeywordEntry{"pta", Keyword::kPta},
    KeywordEntry{"rate", Keyword::kRate},
    KeywordEntry{"rewards", Keyword::kRewards},
    KeywordEntry{"Rmaxmax", Keyword::kRmaxmax},
    KeywordEntry{"Rmaxmin", Keyword::kRmaxmin},
    KeywordEntry{"Rmax", Keyword::kRmax},
    KeywordEntry{"Rminmax", Keyword::kRminmax},
    KeywordEntry{"Rminmin", Keyword::kRminmin},
    KeywordEntry{"Rmin", Keyword::kRmin},
    KeywordEntry{"R", Keyword::kR},
    KeywordEntry{"S", Keyword::kS},
    KeywordEntry{"stochastic", Keyword::kStochastic},
    KeywordEntry{"system", Keyword::kSystem},
    KeywordEntry{"true", Keyword::kTrue},
    KeywordEntry{"U", Keyword::kU},
    KeywordEntry{"W", Keyword::kW},
};

// Keywords start with a letter and are 1 to 16 characters long: a table per first letter keeps the scan to
// the few candidates (identifiers are most of a model's tokens).
struct KeywordIndex {
  std::array<std::uint8_t, 128> first{};
  std::array<std::uint8_t, 128> count{};
  std::array<KeywordEntry, kKeywords.size()> sorted{};
  constexpr KeywordIndex() {
    std::size_t n = 0;
    for (int c = 0; c < 128; ++c) {
      first[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(n);
      for (const auto& k : kKeywords) {
        if (static_cast<unsigned char>(k.text[0]) == c) sorted[n++] = k;
      }
      count[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(n - first[static_cast<std::size_t>(c)]);
    }
  }
};
constexpr KeywordIndex kKeywordIndex{};

Keyword keyword_of(std::string_view word) {
  const auto c = static_cast<unsigned char>(word[0]);
  if (c >= 128 || word.size() > 16) return Keyword::kNone;
  const std::size_t begin = kKeywordIndex.first[c], end = begin + kKeywordIndex.count[c];
  for (std::size_t i = begin; i < end; ++i) {
    if (kKeywordIndex.sorted[i].text == word) return kKeywordIndex.sorted[i].keyword;
  }
  return Keyword::kNone;
}

// Character classes, one table lookup each (a model's text is mostly names, numbers and blanks).
enum CharClass : std::uint8_t { kOther = 0, kLetter = 1, kDigit = 2, kBlank = 4 };
struct CharClasses {
  std::array<std::uint8_t, 256> of{};
  constexpr CharClasses() {
    for (int c = 'a'; c <= 'z'; ++c) of[static_cast<std::size_t>(c)] = kLetter;
    for (int c = 'A'; c <= 'Z'; ++c) of[static_cast<std::size_t>(c)] = kLetter;
    of['_'] = kLetter;
    for (int c = '0'; c <= '9'; ++c) of[static_cast<std::size_t>(c)] = kDigit;
    for (char c : {' ', '\t', '\r', '\f', '\v'}) of[static_cast<unsigned char>(c)] = kBlank;
  }
};
constexpr CharClasses kClasses{};
inline std::uint8_t class_of(char c) {
  return kClasses.of[static_cast<unsigned char>(c)];
}
bool is_digit(char c) {
  return class_of(c) == kDigit;
}
bool is_identifier_start(char c) {
  return class_of(c) == kLetter;
}
bool is_identifier_char(char c) {
  return (class_of(c) & (kLetter | kDigit)) != 0;
}

}  // namespace

std::string spelling(Token token, Keyword keyword) {
  switch (token) {
    case Token::kEnd:
      return "the end of the text";
    case Token::kInteger:
      return "an integer";
    case Token::kReal:
      return "a number";
    case Token::kIdentifier:
      return "a name";
    case Token::kPrimed:
      return "a primed variable (x')";
    case Token::kNot:
      return "'!'";
    case Token::kAnd:
      return "'&'";
    case Token::kOr:
      return "'|'";
    case Token::kImplies:
      return "'=>'";
    case Token::kIff:
      return "'<=>'";
    case Token::kArrow:
      return "'->'";
    case Token::kColon:
      return "':'";
    case Token::kSemicolon:
      return "';'";
    case Token::kComma:
      return "','";
    case Token::kDots:
      return "'..'";
    case Token::kLParen:
      return "'('";
    case Token::kRParen:
      return "')'";
    case Token::kLBracket:
      return "'['";
    case Token::kRBracket:
      return "']'";
    case Token::kLBrace:
      return "'{'";
    case Token::kRBrace:
      return "'}'";
    case Token::kEq:
      return "'='";
    case Token::kNe:
      return "'!='";
    case Token::kLt:
      return "'<'";
    case Token::kGt:
      return "'>'";
    case Token::kLe:
      return "'<='";
    case Token::kGe:
      return "'>='";
    case Token::kPlus:
      return "'+'";
    case Token::kMinus:
      return "'-'";
    case Token::kTimes:
      return "'*'";
    case Token::kDivide:
      return "'/'";
    case Token::kPower:
      return "'^'";
    case Token::kRename:
      return "'<-'";
    case Token::kQuestion:
      return "'?'";
    case Token::kQuote:
      return "'\"'";
    case Token::kKeyword:
      for (const auto& k : kKeywords) {
        if (k.keyword == keyword) {
          std::string quoted(1, '\'');
          quoted += k.text;
          quoted += '\'';
          return quoted;
        }
      }
      return "a keyword";
  }
  return "a token";
}

std::vector<Lexeme> tokenize(std::string_view source, const std::string& file) {
  std::vector<Lexeme> out;
  out.reserve(source.size() / 4 + 1);
  std::size_t i = 0;
  // Lines are counted where they end (white space and comments only); a token's column is its distance from
  // the line's start.
  std::uint32_t line = 1;
  std::size_t line_start = 0;
  std::uint32_t column = 1;
  auto advance = [&](std::size_t n) {
    i += n;
    column = static_cast<std::uint32_t>(i - line_start + 1);
  };
  auto push = [&](Token token, std::size_t length, Keyword keyword = Keyword::kNone) {
    out.push_back(Lexeme{token, keyword, line, static_cast<std::uint32_t>(i - line_start + 1),
                         std::string_view(source.data() + i, length)});
    i += length;
  };
  while (i < source.size()) {
    const char c = source[i];
    if (c == '\n') {
      ++i;
      ++line;
      line_start = i;
      continue;
    }
    if (class_of(c) == kBlank) {
      ++i;
      while (i < source.size() && class_of(source[i]) == kBlank) ++i;
      continue;
    }
    if (c == '/' && i + 1 < source.size() && source[i + 1] == '/') {
      const std::size_t end = source.find('\n', i);
      i = end == std::string_view::npos ? source.size() : end;
      continue;
    }
    if (is_identifier_start(c)) {
      const char* const p = source.data() + i;
      const std::size_t left = source.size() - i;
      std::size_t n = 1;
      while (n < left && is_identifier_char(p[n])) ++n;
      if (i + n < source.size() && source[i + n] == '\'') {
        push(Token::kPrimed, n);
        ++i;  // the prime
        continue;
      }
      const Keyword k = keyword_of(std::string_view(p, n));
      push(k == Keyword::kNone ? Token::kIdentifier : Token::kKeyword, n, k);
      continue;
    }
    if (is_digit(c) || (c == '.' && i + 1 < source.size() && is_digit(source[i + 1]))) {
      // PRISM's REG_DOUBLE: digits* '.'? digits+ (e|E [+-]? digits+)?; REG_INT: digits without '.' or exponent.
      std::size_t n = 0;
      while (i + n < source.size() && is_digit(source[i + n])) ++n;
      bool real = false;
      // "0..5" is 0, '..', 5: a '.' starts a fraction only when a digit follows and no second '.' does.
      if (i + n + 1 < source.size() && source[i + n] == '.' && is_digit(source[i + n + 1])) {
        real = true;
        ++n;
        while (i + n < source.size() && is_digit(source[i + n])) ++n;
      }
      if (i + n < source.size() && (source[i + n] == 'e' || source[i + n] == 'E')) {
        std::size_t m = n + 1;
        if (i + m < source.size() && (source[i + m] == '+' || source[i + m] == '-')) ++m;
        if (i + m < source.size() && is_digit(source[i + m])) {
          while (i + m < source.size() && is_digit(source[i + m])) ++m;
          n = m;
          real = true;
        }
      }
      // PRISM's longest match makes "012" a double (REG_INT matches "0" only, REG_DOUBLE all three digits).
      if (!real && n > 1 && c == '0') real = true;
      push(real ? Token::kReal : Token::kInteger, n);
      continue;
    }
    const char d = i + 1 < source.size() ? source[i + 1] : '\0';
    const char e = i + 2 < source.size() ? source[i + 2] : '\0';
    switch (c) {
      case '!':
        d == '=' ? push(Token::kNe, 2) : push(Token::kNot, 1);
        continue;
      case '&':
        push(Token::kAnd, 1);
        continue;
      case '|':
        push(Token::kOr, 1);
        continue;
      case '=':
        d == '>' ? push(Token::kImplies, 2) : push(Token::kEq, 1);
        continue;
      case '<':
        if (d == '=' && e == '>')
          push(Token::kIff, 3);
        else if (d == '=')
          push(Token::kLe, 2);
        else if (d == '-')
          push(Token::kRename, 2);
        else
          push(Token::kLt, 1);
        continue;
      case '>':
        d == '=' ? push(Token::kGe, 2) : push(Token::kGt, 1);
        continue;
      case '-':
        d == '>' ? push(Token::kArrow, 2) : push(Token::kMinus, 1);
        continue;
      case ':':
        push(Token::kColon, 1);
        continue;
      case ';':
        push(Token::kSemicolon, 1);
        continue;
      case ',':
        push(Token::kComma, 1);
        continue;
      case '.':
        if (d == '.') {
          push(Token::kDots, 2);
          continue;
        }
        break;
      case '(':
        push(Token::kLParen, 1);
        continue;
      case ')':
        push(Token::kRParen, 1);
        continue;
      case '[':
        push(Token::kLBracket, 1);
        continue;
      case ']':
        push(Token::kRBracket, 1);
        continue;
      case '{':
        push(Token::kLBrace, 1);
        continue;
      case '}':
        push(Token::kRBrace, 1);
        continue;
      case '+':
        push(Token::kPlus, 1);
        continue;
      case '*':
        push(Token::kTimes, 1);
        continue;
      case '/':
        push(Token::kDivide, 1);
        continue;
      case '^':
        push(Token::kPower, 1);
        continue;
      case '?':
        push(Token::kQuestion, 1);
        continue;
      case '"':
        push(Token::kQuote, 1);
        continue;
      case '#':
        advance(0);
        throw Unsupported(file, line, column,
                          "PRISM preprocessor blocks (#...#) are not supported: run PRISM's prismpp first");
      default:
        break;
    }
    std::string shown =
        (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127) ? std::string(1, c) : "\\x" + [&] {
          const char* hex = "0123456789abcdef";
          const auto u = static_cast<unsigned char>(c);
          return std::string{hex[u >> 4], hex[u & 15]};
        }();
    advance(0);
    throw LanguageError(file, line, column, "unexpected character '" + shown + "'");
  }
  advance(0);
  out.push_back(Lexeme{Token::kEnd, Keyword::kNone, line, column, {}});
  return out;
}

}  // namespace carepath::mdp::prism::detail
