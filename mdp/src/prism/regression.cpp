// PRISM's regression runner: prism-auto's test discovery (matching mode), .args switches mapped onto
// carepath's options or refused by name, RESULT specifications found and compared as prism.ResultTesting.
#include <carepath/mdp/exact.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/prism_regression.hpp>

#include <gmpxx.h>
#include "expression.hpp"
#include "parser.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace carepath::mdp::prism {
namespace fs = std::filesystem;

std::string_view status_name(RegressionRecord::Status status) noexcept {
  switch (status) {
    case RegressionRecord::Status::kPass:
      return "PASS";
    case RegressionRecord::Status::kFail:
      return "FAIL";
    case RegressionRecord::Status::kSkip:
      return "SKIP";
  }
  return "?";
}

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool is_model_file(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.size() > 5 && (ends_with(n, ".prism") || ends_with(n, ".nm") || ends_with(n, ".pm") || ends_with(n, ".sm"));
}
bool is_properties_file(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.size() > 5 && (ends_with(n, ".props") || ends_with(n, ".pctl") || ends_with(n, ".csl"));
}

std::vector<fs::path> sorted_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return out;
}

// prism-auto's getArgsListsFromFile: one list per line that is neither blank nor commented out; [[]] when
// there is no file.
std::vector<std::vector<std::string>> args_lines(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return {{}};
  std::vector<std::vector<std::string>> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> args;
    std::string w;
    while (words >> w) args.push_back(w);
    if (args.empty() || args.front().front() == '#') continue;
    out.push_back(std::move(args));
  }
  return out;
}

void add_model_cases(const fs::path& model, const std::vector<fs::path>& properties, std::vector<RegressionCase>& out) {
  for (const auto& margs : args_lines(fs::path(model.string() + ".args"))) {
    for (const auto& props : properties) {
      for (const auto& pargs : args_lines(fs::path(props.string() + ".args"))) {
        RegressionCase c{model, props, margs};
        c.switches.insert(c.switches.end(), pargs.begin(), pargs.end());
        out.push_back(std::move(c));
      }
    }
  }
}

std::vector<fs::path> matching_properties(const fs::path& model) {
  std::vector<fs::path> out;
  const std::string prefix = model.filename().string();
  for (const auto& f : sorted_files(model.parent_path().empty() ? fs::path(".") : model.parent_path())) {
    if (is_properties_file(f) && f.filename().string().rfind(prefix, 0) == 0) out.push_back(f);
  }
  return out;
}

void add_directory_cases(const fs::path& dir, std::vector<RegressionCase>& out) {
  std::vector<fs::path> subdirs;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_directory()) subdirs.push_back(entry.path());
  }
  std::sort(subdirs.begin(), subdirs.end());
  for (const auto& d : subdirs) add_directory_cases(d, out);
  for (const auto& f : sorted_files(dir)) {
    if (is_model_file(f)) add_model_cases(f, matching_properties(f), out);
  }
}

}  // namespace

std::vector<RegressionCase> find_regression_cases(const fs::path& path) {
  std::vector<RegressionCase> out;
  if (!fs::exists(path)) throw std::invalid_argument(path.string() + ": no such file or folder");
  if (fs::is_directory(path)) {
    add_directory_cases(path, out);
  } else if (is_model_file(path)) {
    add_model_cases(path, matching_properties(path), out);
  } else if (is_properties_file(path)) {
    const std::string name = path.filename().string();
    for (const auto& f : sorted_files(path.parent_path().empty() ? fs::path(".") : path.parent_path())) {
      if (is_model_file(f) && name.rfind(f.filename().string(), 0) == 0) add_model_cases(f, {path}, out);
    }
  } else {
    throw std::invalid_argument(path.string() +
                                ": not a PRISM model (.prism .nm .pm .sm) or properties file "
                                "(.props .pctl .csl), nor a folder");
  }
  return out;
}

namespace {

// -- switches -----------------------------------------------------------------------------------------------

struct RunConfiguration {
  SolverOptions solver;
  std::vector<ConstantSetting> constants;
  std::vector<std::string> selection;   // -prop
  std::string skip;                     // a switch outside carepath's scope, named
  std::optional<ModelType> model_type;  // -dtmc, -ctmc, -mdp
  bool exact = false;                   // -exact
};

RunConfiguration configure(const std::vector<std::string>& switches, const RegressionOptions& options) {
  RunConfiguration c;
  c.solver = options.solver;
  // Engines and numerical methods: carepath has one explicit engine and picks its methods per SCC.
  static const std::vector<std::string> kAccepted = {"-ex",
                                                     "-explicit",
                                                     "-m",
                                                     "-mtbdd",
                                                     "-s",
                                                     "-sparse",
                                                     "-h",
                                                     "-hybrid",
                                                     "-gs",
                                                     "-gaussseidel",
                                                     "-jacobi",
                                                     "-jor",
                                                     "-sor",
                                                     "-bgs",
                                                     "-bgaussseidel",
                                                     "-power",
                                                     "-pow",
                                                     "-pwr",
                                                     "-valiter",
                                                     "-politer",
                                                     "-modpoliter",
                                                     "-topological",
                                                     "-nossdetect",
                                                     "-fixdl",
                                                     "-nofair",
                                                     "-pre",
                                                     "-nopre",
                                                     "-prob0",
                                                     "-prob1",
                                                     "-noprob0",
                                                     "-noprob1",
                                                     "-absolute",
                                                     "-relative",
                                                     "-abs",
                                                     "-rel",
                                                     "-ddextraactionvars",
                                                     "-ddextrastatevars",
                                                     "-nocompact",
                                                     "-gsmax",
                                                     "-intervaliterfromabove",
                                                     "-test",
                                                     "-testall"};
  static const std::vector<std::string> kWithValue = {"-cuddmaxmem", "-javamaxmem",  "-timeout", "-omega",
                                                      "-ssmethod",   "-sormethod",   "-sbmax",   "-sbl",
                                                      "-gsl",        "-cuddepsilon", "-maxtime"};
  for (std::size_t i = 0; i < switches.size(); ++i) {
    const std::string& s = switches[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= switches.size()) throw std::invalid_argument("switch " + s + " needs a value");
      return switches[++i];
    };
    auto skip = [&](const std::string& why) {
      if (c.skip.empty()) c.skip = why;
    };
    if (s == "-const") {
      for (auto& setting : parse_constant_settings(value())) c.constants.push_back(std::move(setting));
    } else if (s == "-prop" || s == "-property") {
      c.selection.push_back(value());
    } else if (s == "-e" || s == "-epsilon") {
      c.solver.epsilon = std::stod(value());
    } else if (s == "-maxiters") {
      c.solver.max_iterations = std::stoull(value());
    } else if (s == "-ii" || s == "-intervaliter") {
      c.solver.sound = true;
    } else if (s == "-absolute" || s == "-abs") {
      c.solver.relative = false;
    } else if (s == "-noprobchecks" || s == "-nosumchecks") {
      skip("models whose probabilities do not sum to 1 (" + s + ") are not supported: carepath's builder refuses them");
    } else if (s == "-fair") {
      skip("fairness (-fair) is outside carepath's scope");
    } else if (std::find(kAccepted.begin(), kAccepted.end(), s) != kAccepted.end()) {
      continue;
    } else if (std::find(kWithValue.begin(), kWithValue.end(), s) != kWithValue.end()) {
      (void)value();
    } else if (s == "-transientmethod") {
      const std::string m = value();
      if (m != "unif" && m != "uniformisation")
        skip("transient method " + m + " is not supported (carepath uniformises)");
    } else if (s == "-exact") {
      c.exact = true;
    } else if (s == "-param") {
      (void)value();
      skip("parametric model checking (-param) is outside carepath's scope");
    } else if (s == "-sim" || s == "-simmethod" || s == "-simsamples" || s == "-simconf" || s == "-simwidth") {
      skip("simulation (" + s + ") is outside carepath's scope");
    } else if (s == "-ptamethod") {
      (void)value();
      skip("PTAs (-ptamethod) are outside carepath's scope");
    } else if (s == "-dtmc" || s == "-ctmc" || s == "-mdp") {
      c.model_type = s == "-dtmc" ? ModelType::kDtmc : s == "-ctmc" ? ModelType::kCtmc : ModelType::kMdp;
    } else if (s == "-lp" || s == "-paretoepsilon" || s == "-multimaxpoints") {
      if (s != "-lp") (void)value();
      skip("multi-objective model checking (" + s + ") is outside carepath's scope");
    } else if (s == "-pathviaautomata") {
      skip("LTL via automata (-pathviaautomata) is outside carepath's scope");
    } else if (s.rfind("-export", 0) == 0) {
      if (s != "-exportresultsmatrix") (void)value();
      // The export is not what the test's RESULT lines check: accepted, nothing written.
    } else if (s.rfind("-import", 0) == 0) {
      skip("importing models from explicit files (" + s + ") is not what carepath test runs");
    } else {
      skip("switch " + s + " is not supported");
    }
  }
  return c;
}

// -- RESULT specifications ----------------------------------------------------------------------------------

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A constant value as PRISM's test mode compares it with a RESULT's: doubles numerically, others as text.
bool constant_matches(const Value& v, const std::string& text) {
  if (v.type == ValueType::kDouble) {
    try {
      const double d = std::stod(text);
      return std::abs(d - v.real) <= 1e-12 * std::max(1.0, std::abs(d));
    } catch (const std::exception&) {
      return false;
    }
  }
  return v.to_string() == text;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// Property.getExpectedResultString: the first RESULT whose constants all match; nullopt when none does
// (or when the comment has none).
// One RESULT specification: PRISM's pattern RESULT[ \t]*(\(([^)]+)\))?[ \t]*:[ \t]*([^ \t\n\r]+), matched by
// hand (GCC 12 warns falsely inside std::regex in the sanitizer build).
struct ResultSpecification {
  std::string constants, value, text;
};
std::vector<ResultSpecification> result_specifications(const std::string& comment) {
  std::vector<ResultSpecification> out;
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  for (std::size_t at = comment.find("RESULT"); at != std::string::npos; at = comment.find("RESULT", at + 1)) {
    std::size_t i = at + 6;
    while (i < comment.size() && blank(comment[i])) ++i;
    ResultSpecification r;
    if (i < comment.size() && comment[i] == '(') {
      const std::size_t close = comment.find(')', i + 1);
      if (close == std::string::npos || close == i + 1) continue;
      r.constants = comment.substr(i + 1, close - i - 1);
      i = close + 1;
      while (i < comment.size() && blank(comment[i])) ++i;
    }
    if (i >= comment.size() || comment[i] != ':') continue;
    ++i;
    while (i < comment.size() && blank(comment[i])) ++i;
    const std::size_t begin = i;
    while (i < comment.size() && !blank(comment[i]) && comment[i] != '\n' && comment[i] != '\r') ++i;
    if (i == begin) continue;
    r.value = comment.substr(begin, i - begin);
    r.text = comment.substr(at, i - at);
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<std::string> expected_result(const std::string& comment, const ConstantValues& constants, bool& any) {
  any = false;
  for (const auto& spec : result_specifications(comment)) {
    any = true;
    const std::string& list = spec.constants;
    bool all = true;
    std::istringstream items(list);
    std::string item;
    while (std::getline(items, item, ',')) {
      item = trim(item);
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("badly formed RESULT specification " + spec.text);
      const auto c = constants.find(trim(item.substr(0, eq)));
      all = all && c != constants.end() && constant_matches(c->second, trim(item.substr(eq + 1)));
    }
    if (all) return spec.value;
  }
  return std::nullopt;
}

// A RESULT that is an expression ("1/3", "N*0.5"): evaluated with the run's constants.
std::optional<Value> evaluate_expected(const std::string& text, const ConstantValues& constants) {
  try {
    detail::Parser parser(text, "RESULT");
    detail::Expression e = parser.parse_single_expression();
    bool unknown = false;
    detail::visit_mutable(e, [&](detail::Expression& x) {
      if (x.kind != detail::ExprKind::kIdentifier) return;
      const auto c = constants.find(x.name);
      if (c == constants.end()) {
        unknown = true;
        return;
      }
      x = detail::Expression::literal(c->second, x.position);
    });
    if (unknown) return std::nullopt;
    detail::TypeContext types;
    types.variable_type = [](std::int32_t) { return ValueType::kInt; };
    types.constant_type = [](std::int32_t) { return ValueType::kInt; };
    detail::type_check(e, types, "RESULT");
    Value v;
    detail::EvaluationError error;
    if (!detail::evaluate(e, {}, {}, v, error)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<double> parse_double(const std::string& text) {
  if (text == "Infinity" || text == "+Infinity") return std::numeric_limits<double>::infinity();
  if (text == "-Infinity") return -std::numeric_limits<double>::infinity();
  if (text == "NaN") return std::numeric_limits<double>::quiet_NaN();
  auto digits = [](std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const auto slash = text.find('/');
  if (slash != std::string::npos) {  // -?[0-9]+/[0-9]+
    const std::string_view a = std::string_view(text).substr(0, slash), b = std::string_view(text).substr(slash + 1);
    if (digits(a.substr(a.starts_with("-") ? 1 : 0)) && digits(b))
      return std::stod(std::string(a)) / std::stod(std::string(b));
    return std::nullopt;
  }
  // A decimal number: digits, one point, an exponent; all of the text.
  if (text.empty() || text.find_first_not_of("+-0123456789.eE") != std::string::npos) return std::nullopt;
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return d;
}

// A result as the records show it: the shortest digits that read back (0.2, not 0.20000000000000001).
std::string java_like(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

// ResultTesting's default accuracy: 1e-5 relative, plus 1e-12 for floating-point error.
bool close_enough(double result, double expected) {
  if (std::isnan(result) || std::isnan(expected)) return std::isnan(result) && std::isnan(expected);
  if (std::isinf(result) || std::isinf(expected)) return result == expected;
  const double slack = 1e-5 * std::abs(result) + 1e-12;
  return result - slack <= expected && expected <= result + slack;
}

// A RESULT read as PRISM's BigRational reads it: "a/b", a decimal (exactly: 0.1 is 1/10), "Infinity".
std::optional<mpq_class> rational_of_text(std::string text) {
  try {
    if (text.find('/') != std::string::npos) {
      mpq_class q(text);
      q.canonicalize();
      return q;
    }
    std::string digits;
    long exponent = 0;
    const auto e = text.find_first_of("eE");
    if (e != std::string::npos) {
      exponent = std::stol(text.substr(e + 1));
      text = text.substr(0, e);
    }
    const auto dot = text.find('.');
    if (dot != std::string::npos) {
      exponent -= static_cast<long>(text.size() - dot - 1);
      text.erase(dot, 1);
    }
    if (text.empty() || text == "-" || text.find_first_not_of("-+0123456789") != std::string::npos) return std::nullopt;
    mpz_class numerator(text[0] == '+' ? text.substr(1) : text);
    mpz_class scale;
    mpz_ui_pow_ui(scale.get_mpz_t(), 10, static_cast<unsigned long>(std::labs(exponent)));
    mpq_class q = exponent >= 0 ? mpq_class(numerator * scale) : mpq_class(numerator, scale);
    q.canonicalize();
    return q;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The simplest fraction rounding to a double (the value written, for decimals and small fractions).
std::optional<mpq_class> simplest(double x) {
  if (!std::isfinite(x)) return std::nullopt;
  mpq_class q(simplest_fraction(x));
  q.canonicalize();
  return q;
}

// A RESULT expression evaluated in rationals (PRISM's evaluateBigRational): + - * / over numbers and the
// run's constants.
std::optional<mpq_class> evaluate_exactly(const detail::Expression& e, const ConstantValues& constants) {
  using detail::ExprKind;
  switch (e.kind) {
    case ExprKind::kLiteral:
      if (e.value.type == ValueType::kBool) return std::nullopt;
      return e.value.type == ValueType::kInt ? std::optional<mpq_class>(mpq_class(static_cast<long>(e.value.integer)))
                                             : simplest(e.value.real);
    case ExprKind::kIdentifier: {
      const auto c = constants.find(e.name);
      if (c == constants.end() || c->second.type == ValueType::kBool) return std::nullopt;
      return c->second.type == ValueType::kInt
                 ? std::optional<mpq_class>(mpq_class(static_cast<long>(c->second.integer)))
                 : simplest(c->second.real);
    }
    case ExprKind::kUnary: {
      if (e.op != detail::Operator::kNegate) return std::nullopt;
      auto a = evaluate_exactly(e.operands[0], constants);
      if (!a) return std::nullopt;
      return mpq_class(-*a);
    }
    case ExprKind::kBinary: {
      auto a = evaluate_exactly(e.operands[0], constants);
      auto b = evaluate_exactly(e.operands[1], constants);
      if (!a || !b) return std::nullopt;
      switch (e.op) {
        case detail::Operator::kAdd:
          return mpq_class(*a + *b);
        case detail::Operator::kSub:
          return mpq_class(*a - *b);
        case detail::Operator::kMul:
          return mpq_class(*a * *b);
        case detail::Operator::kDiv:
          if (*b == 0) return std::nullopt;
          return mpq_class(*a / *b);
        default:
          return std::nullopt;
      }
    }
    default:
      return std::nullopt;
  }
}

std::optional<mpq_class> expected_exactly(const std::string& text, const ConstantValues& constants) {
  if (auto q = rational_of_text(text)) return q;
  try {
    detail::Parser parser(text, "RESULT");
    const detail::Expression e = parser.parse_single_expression();
    return evaluate_exactly(e, constants);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// ResultTesting.checkExactAgainstExpectedResultString: equal as rationals; close but not equal passes only
// for a RESULT marked approximate (~).
std::string compare_exact(const std::string& expected_text, const std::string& got, const ConstantValues& constants) {
  std::string expected = expected_text;
  const bool approximate = !expected.empty() && expected.front() == '~';
  if (approximate) expected.erase(0, 1);
  if (expected == "Infinity" || got == "Infinity")
    return expected == got ? std::string() : "expected " + expected_text + ", got " + got;
  const auto want = expected_exactly(expected, constants);
  const auto have = rational_of_text(got);
  if (!want) return "the RESULT " + expected_text + " is not a rational number";
  if (!have) return "got " + got + ", not a rational number";
  if (*want == *have) return {};
  const double a = have->get_d(), b = want->get_d();
  if (approximate && close_enough(a, b)) return {};
  return std::string(close_enough(a, b) ? "inexact but close: " : "") + "expected " + expected_text + " = " +
         want->get_str() + ", got " + got;
}

}  // namespace

std::string compare_with_expected(const std::string& expected_text, const Value& value,
                                  const std::optional<std::pair<double, double>>& range,
                                  const ConstantValues& constants) {
  std::string expected = expected_text;
  switch (value.type) {
    case ValueType::kBool: {
      std::string lower = expected;
      std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
      bool want = false;
      if (lower == "true") {
        want = true;
      } else if (lower == "false") {
        want = false;
      } else if (const auto v = evaluate_expected(expected, constants); v && v->type == ValueType::kBool) {
        want = v->integer != 0;
      } else {
        return "the RESULT " + expected + " is not a boolean";
      }
      if ((value.integer != 0) != want) return "expected " + expected + ", got " + value.to_string();
      return {};
    }
    case ValueType::kInt: {
      std::optional<Value> v;
      try {
        std::size_t used = 0;
        const long long k = std::stoll(expected, &used);
        if (used == expected.size()) v = Value::of_int(k);
      } catch (const std::exception&) {
      }
      if (!v) v = evaluate_expected(expected, constants);
      if (!v || v->type != ValueType::kInt) {
        // PRISM compares an int result only with an int; a double RESULT is read numerically here.
        const auto d = parse_double(expected);
        if (!d) return "the RESULT " + expected + " is not an integer";
        if (!close_enough(static_cast<double>(value.integer), *d))
          return "expected " + expected + ", got " + value.to_string();
        return {};
      }
      if (v->integer != value.integer) return "expected " + expected + ", got " + value.to_string();
      return {};
    }
    case ValueType::kDouble:
      break;
  }
  if (!expected.empty() && expected.front() == '~') expected.erase(0, 1);
  const double got = value.real;
  const std::string got_text =
      range ? "[" + java_like(range->first) + "," + java_like(range->second) + "]" : java_like(got);
  // [lo,hi]
  if (expected.size() > 4 && expected.front() == '[' && expected.back() == ']' &&
      std::count(expected.begin(), expected.end(), ',') == 1) {
    const auto comma = expected.find(',');
    const auto lo = parse_double(trim(expected.substr(1, comma - 1)));
    const auto hi = parse_double(trim(expected.substr(comma + 1, expected.size() - comma - 2)));
    if (!lo || !hi) return "the RESULT " + expected + " is not an interval of numbers";
    const double a = range ? range->first : got, b = range ? range->second : got;
    const double slack_a = 1e-5 * std::abs(a) + 1e-12, slack_b = 1e-5 * std::abs(b) + 1e-12;
    if (!(a - slack_a <= *hi && *lo <= b + slack_b)) return "expected " + expected + ", got " + got_text;
    return {};
  }
  std::optional<double> want = parse_double(expected);
  if (!want) {
    if (const auto v = evaluate_expected(expected, constants); v && v->type != ValueType::kBool) want = v->to_double();
  }
  if (!want) return "the RESULT " + expected + " is not a number";
  if (range) return "expected " + expected + ", got the range " + got_text + " over the initial states";
  if (!close_enough(got, *want)) return "expected " + expected + ", got " + got_text;
  return {};
}

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string describe(const ConstantValues& constants) {
  std::string s;
  for (const auto& [name, value] : constants) s += (s.empty() ? "" : ", ") + name + "=" + value.to_string();
  return s;
}

// How many properties of a file carry a RESULT (for a run skipped or failed as a whole): groups of
// comment lines holding RESULT, each group one property.
std::size_t result_groups(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t groups = 0;
  bool in_group = false;
  while (std::getline(in, line)) {
    const bool result = line.find("//") != std::string::npos && line.find("RESULT") != std::string::npos;
    const bool comment = trim(line).rfind("//", 0) == 0;
    if (result && !in_group) ++groups;
    if (result)
      in_group = true;
    else if (!comment)
      in_group = false;
  }
  return groups;
}

bool error_matches(const std::string& expected, const std::string& message) {
  if (expected.rfind("Error", 0) != 0) return false;
  if (expected.rfind("Error:", 0) != 0) return true;
  std::string lower_message = message;
  std::transform(lower_message.begin(), lower_message.end(), lower_message.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  std::istringstream words(expected.substr(6));
  std::string word;
  while (std::getline(words, word, ',')) {
    std::transform(word.begin(), word.end(), word.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (word.empty() || lower_message.find(word) == std::string::npos) return false;
  }
  return true;
}

using Clock = std::chrono::steady_clock;

}  // namespace

namespace {

// One run configuration: its sources and constants settings, then each model setting's build and each
// property's checks, a record per RESULT.
class CaseRun {
 public:
  CaseRun(const RegressionCase& test, const RegressionOptions& options, Solver& solver,
          const std::function<void(RegressionRecord)>& emit)
      : test_(test), options_(options), solver_(solver), emit_(emit) {
    base_.properties = test.properties.string();
    base_.switches = join(test.switches);
  }

  void run() {
    if (!prepare()) return;
    BuildOptions build_options;
    build_options.max_states = options_.max_states;
    build_options.threads = 1;
    for (const auto& model_setting : model_settings_) {
      Built b;
      try {
        b.model = build(*model_, model_setting, build_options);
        b.analysis.emplace(b.model->model);
      } catch (const Unsupported& e) {
        b.error = e.what();
        b.unsupported = true;
      } catch (const std::exception& e) {
        b.error = e.what();
      }
      for (const std::size_t i : selected_) {
        for (const auto& property_setting : property_settings_) check(i, b, model_setting, property_setting);
      }
    }
  }

 private:
  struct Built {
    std::optional<BuiltModel> model;
    std::optional<ModelAnalysis> analysis;  // of model: what its properties' checks reuse
    std::string error;
    bool unsupported = false;
  };

  // The whole run skipped or failed, once per property of the file that carries a RESULT.
  void whole_run(RegressionRecord::Status status, const std::string& why) {
    const std::size_t n = std::max<std::size_t>(1, result_groups(read_file(test_.properties)));
    for (std::size_t k = 0; k < n; ++k) {
      RegressionRecord r = base_;
      r.status = status;
      r.reason = why;
      r.property = n > 1 ? "(" + std::to_string(k + 1) + " of " + std::to_string(n) + " properties)" : "(the file)";
      emit_(std::move(r));
    }
  }

  // Switches, sources, the properties selected and the constants' settings; false when the run ends here.
  bool prepare() {
    try {
      config_ = configure(test_.switches, options_);
    } catch (const std::exception& e) {
      whole_run(RegressionRecord::Status::kFail, std::string("bad switches: ") + e.what());
      return false;
    }
    if (!config_.skip.empty()) {
      whole_run(RegressionRecord::Status::kSkip, config_.skip);
      return false;
    }
    try {
      model_ = ModelSource::read(test_.model);
      if (config_.model_type) model_ = model_->as_type(*config_.model_type);
      properties_ = PropertySource::read(test_.properties, *model_);
    } catch (const Unsupported& e) {
      whole_run(RegressionRecord::Status::kSkip, e.what());
      return false;
    } catch (const std::exception& e) {
      whole_run(RegressionRecord::Status::kFail, e.what());
      return false;
    }
    if (config_.selection.empty()) {
      for (std::size_t i = 0; i < properties_->size(); ++i) selected_.push_back(i);
    }
    for (const auto& name : config_.selection) {
      const std::ptrdiff_t i = properties_->find(name);
      if (i < 0) {
        whole_run(RegressionRecord::Status::kFail, "-prop " + name + ": no such property");
        return false;
      }
      selected_.push_back(static_cast<std::size_t>(i));
    }
    try {
      settings();
    } catch (const std::exception& e) {
      whole_run(RegressionRecord::Status::kFail, e.what());
      return false;
    }
    return true;
  }

  void settings() {
    std::vector<ConstantSetting> for_model, for_properties;
    for (const auto& s : config_.constants) {
      bool in_model = false;
      for (const auto& u : model_->undefined_constants()) in_model = in_model || u.name == s.name;
      (in_model ? for_model : for_properties).push_back(s);
    }
    model_settings_ = expand_constant_settings(for_model, model_->undefined_constants());
    if (config_.exact) {
      // PRISM -exact steps a range in rationals (0.1:0.1:0.9 gives 3/10, not 0.1+0.1+0.1): the values as the
      // decimals they stand for.
      for (auto& setting : model_settings_) {
        for (auto& [name, v] : setting) {
          if (v.type != ValueType::kDouble) continue;
          char buffer[64];
          std::snprintf(buffer, sizeof buffer, "%.15g", v.real);
          v.real = std::strtod(buffer, nullptr);
        }
      }
    }
    // Only the constants given must have values: a property reading one left open fails alone (PRISM's rule).
    std::vector<UndefinedConstant> given;
    for (const auto& u : properties_->undefined_constants()) {
      for (const auto& s : for_properties) {
        if (s.name == u.name) given.push_back(u);
      }
    }
    property_settings_ = expand_constant_settings(for_properties, given, true);
  }

  // Every constant a RESULT may name: the model's, the properties file's (defined or given).
  ConstantValues all_constants(const Built& b, const ConstantValues& model_setting,
                               const ConstantValues& property_setting) const {
    ConstantValues all = model_setting;
    for (const auto& [k, v] : property_setting) all[k] = v;
    if (!b.model) return all;
    for (const auto& [k, v] : b.model->constants) all.emplace(k, v);
    try {
      for (const auto& [k, v] : properties_->constant_values(*b.model, property_setting)) all.emplace(k, v);
    } catch (const std::exception&) {
      // a fault in a constant's definition: the check reports it
    }
    return all;
  }

  void check(std::size_t i, Built& b, const ConstantValues& model_setting, const ConstantValues& property_setting) {
    const ConstantValues all = all_constants(b, model_setting, property_setting);
    bool any = false;
    std::optional<std::string> expected;
    std::string bad_specification;
    try {
      expected = expected_result(properties_->comment(i), all, any);
    } catch (const std::exception& e) {
      any = true;
      bad_specification = e.what();
    }
    if (!any) return;  // not a test
    RegressionRecord r = base_;
    r.line = properties_->lines(i).first;
    r.property = properties_->text(i);
    r.constants = describe(all);
    if (!bad_specification.empty() || !expected) {
      r.status = RegressionRecord::Status::kFail;
      r.reason = !bad_specification.empty() ? bad_specification
                                            : "no RESULT specification for these constants (" + r.constants + ")";
      emit_(std::move(r));
      return;
    }
    r.expected = *expected;
    const auto t0 = Clock::now();
    std::string error;
    bool unsupported = false;
    std::optional<PropertyResult> result;
    if (!properties_->refusal(i).empty()) {
      error = properties_->refusal(i);
      unsupported = true;
    } else if (!b.model) {
      error = b.error;
      unsupported = b.unsupported;
    } else {
      try {
        result = config_.exact
                     ? properties_->check_exact(i, *b.model, property_setting, config_.solver, solver_)
                     : properties_->check(i, *b.model, property_setting, config_.solver, solver_, &*b.analysis);
      } catch (const Unsupported& e) {
        error = e.what();
        unsupported = true;
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    judge(r, result, error, unsupported, all);
    emit_(std::move(r));
  }

  // The record's status: skipped, the error expected (or not), or the value compared.
  static void judge(RegressionRecord& r, const std::optional<PropertyResult>& result, const std::string& error,
                    bool unsupported, const ConstantValues& all) {
    const std::string& expected = r.expected;
    if (unsupported) {
      r.status = RegressionRecord::Status::kSkip;
      r.reason = error;
      return;
    }
    if (!result) {
      r.got = "error: " + error;
      const bool matches = error_matches(expected, error);
      r.status = matches ? RegressionRecord::Status::kPass : RegressionRecord::Status::kFail;
      if (!matches)
        r.reason =
            expected.rfind("Error", 0) == 0 ? "the error does not name " + expected.substr(6) : "unexpected error";
      return;
    }
    r.got = result->exact   ? *result->exact
            : result->range ? "[" + java_like(result->range->first) + "," + java_like(result->range->second) + "]"
                            : (result->value.type == ValueType::kDouble ? java_like(result->value.real)
                                                                        : result->value.to_string());
    if (expected == "?") {
      r.status = RegressionRecord::Status::kPass;
      r.reason = "RESULT ?: run, nothing compared";
      return;
    }
    if (expected.rfind("Error", 0) == 0) {
      r.status = RegressionRecord::Status::kFail;
      r.reason = "expected an error";
      return;
    }
    r.reason = result->exact ? compare_exact(expected, *result->exact, all)
                             : compare_with_expected(expected, result->value, result->range, all);
    r.status = r.reason.empty() ? RegressionRecord::Status::kPass : RegressionRecord::Status::kFail;
  }

  const RegressionCase& test_;
  const RegressionOptions& options_;
  Solver& solver_;
  const std::function<void(RegressionRecord)>& emit_;
  RegressionRecord base_;
  RunConfiguration config_;
  std::optional<ModelSource> model_;
  std::optional<PropertySource> properties_;
  std::vector<std::size_t> selected_;
  std::vector<ConstantValues> model_settings_, property_settings_;
};

}  // namespace

void run_regression_case(const RegressionCase& test, const RegressionOptions& options, Solver& solver,
                         const std::function<void(RegressionRecord)>& emit) {
  CaseRun(test, options, solver, emit).run();
}

}  // namespace carepath::mdp::prism
