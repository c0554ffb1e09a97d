// The PRISM-language front end's public face: errors, values, -const settings and their expansion,
// ModelSource (parse + check), build(), and the explicit export PRISM's -exportmodel writes.
#include <carepath/mdp/prism_language.hpp>

#include <carepath/mdp/explicit_io.hpp>

#include "../line_reader.hpp"
#include "explorer.hpp"
#include "model_definition.hpp"
#include "parser.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace carepath::mdp::prism {
namespace {

std::string located(const std::string& file, std::uint32_t line, std::uint32_t column, const std::string& problem) {
  std::string s = file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s + ": " + problem;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

}  // namespace

LanguageError::LanguageError(std::string file, std::uint32_t line, std::uint32_t column, std::string problem)
    : ModelError(located(file, line, column, problem)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      problem_(std::move(problem)) {}

std::string_view type_name(ValueType type) noexcept {
  switch (type) {
    case ValueType::kInt:
      return "int";
    case ValueType::kDouble:
      return "double";
    case ValueType::kBool:
      return "bool";
  }
  return "int";
}

std::string Value::to_string() const {
  switch (type) {
    case ValueType::kInt:
      return std::to_string(integer);
    case ValueType::kBool:
      return integer != 0 ? "true" : "false";
    case ValueType::kDouble: {
      if (std::isnan(real)) return "NaN";
      if (std::isinf(real)) return real > 0 ? "Infinity" : "-Infinity";
      char buffer[40];
      const auto r = std::to_chars(buffer, buffer + sizeof buffer, real);
      std::string s(buffer, r.ptr);
      if (s.find_first_of(".eE") == std::string::npos) s += ".0";
      return s;
    }
  }
  return {};
}

std::vector<ConstantSetting> parse_constant_settings(std::string_view text) {
  std::vector<ConstantSetting> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    const std::string entry = trim(text.substr(start, comma - start));
    start = comma + 1;
    if (entry.empty()) {
      if (comma == text.size()) break;
      continue;
    }
    const auto eq = entry.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("'" + entry + "': expected NAME=VALUE (or NAME=LOW:HIGH, NAME=LOW:STEP:HIGH)");
    ConstantSetting s;
    s.name = trim(std::string_view(entry).substr(0, eq));
    const std::string value = trim(std::string_view(entry).substr(eq + 1));
    if (s.name.empty() || !(std::isalpha(static_cast<unsigned char>(s.name[0])) != 0 || s.name[0] == '_') ||
        s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
            std::string::npos) {
      throw std::invalid_argument("'" + entry + "': '" + s.name + "' is not a constant name");
    }
    if (value.empty()) throw std::invalid_argument("'" + entry + "': no value for " + s.name);
    const auto c1 = value.find(':');
    if (c1 == std::string::npos) {
      s.low = value;
    } else {
      const auto c2 = value.find(':', c1 + 1);
      s.low = trim(std::string_view(value).substr(0, c1));
      if (c2 == std::string::npos) {
        s.high = trim(std::string_view(value).substr(c1 + 1));
      } else {
        s.step = trim(std::string_view(value).substr(c1 + 1, c2 - c1 - 1));
        s.high = trim(std::string_view(value).substr(c2 + 1));
      }
      if (s.low.empty() || s.high.empty() || (c2 != std::string::npos && s.step.empty())) {
        throw std::invalid_argument("'" + entry + "': a range is LOW:HIGH or LOW:STEP:HIGH");
      }
    }
    for (const auto& previous : out) {
      if (previous.name == s.name) throw std::invalid_argument("constant " + s.name + " is given twice");
    }
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

Value parse_typed(const std::string& text, ValueType type, const std::string& name) {
  auto bad = [&]() -> Value {
    throw std::invalid_argument("constant " + name + " is " + std::string(type_name(type)) + ": '" + text +
                                "' is not a value of that type");
  };
  if (type == ValueType::kBool) {
    if (text == "true") return Value::of_bool(true);
    if (text == "false") return Value::of_bool(false);
    return bad();
  }
  if (type == ValueType::kInt) {
    std::int64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc{} || r.ptr != text.data() + text.size() || v < INT32_MIN || v > INT32_MAX) return bad();
    return Value::of_int(v);
  }
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || text.empty()) return bad();
  return Value::of_double(d);
}

std::vector<Value> expand_one(const ConstantSetting& s, ValueType type) {
  if (!s.is_range()) return {parse_typed(s.low, type, s.name)};
  if (type == ValueType::kBool) throw std::invalid_argument("constant " + s.name + " is bool: it takes no range");
  std::vector<Value> out;
  constexpr std::size_t kMaxSteps = 1'000'000;
  // PRISM's DefinedConstant: a positive step no bigger than the range; doubles low + i*step while within
  // high + 0.001 * step.
  if (type == ValueType::kInt) {
    const std::int64_t lo = parse_typed(s.low, type, s.name).integer, hi = parse_typed(s.high, type, s.name).integer;
    const std::int64_t step = s.step.empty() ? 1 : parse_typed(s.step, type, s.name).integer;
    if (hi < lo)
      throw std::invalid_argument("constant " + s.name + ": the range " + s.low + ":" + s.high + " runs backwards");
    if (step <= 0) throw std::invalid_argument("constant " + s.name + ": the step of a range must be positive");
    if (!s.step.empty() && step > hi - lo)
      throw std::invalid_argument("constant " + s.name + ": the step " + s.step + " is bigger than the range");
    for (std::int64_t v = lo; v <= hi; v += step) {
      out.push_back(Value::of_int(v));
      if (out.size() > kMaxSteps)
        throw std::invalid_argument("constant " + s.name + ": the range has more than a million values");
    }
  } else {
    const double lo = parse_typed(s.low, type, s.name).real, hi = parse_typed(s.high, type, s.name).real;
    const double step = s.step.empty() ? 1.0 : parse_typed(s.step, type, s.name).real;
    if (!std::isfinite(lo) || !std::isfinite(hi))
      throw std::invalid_argument("constant " + s.name + ": the ends of a range must be finite");
    if (hi < lo)
      throw std::invalid_argument("constant " + s.name + ": the range " + s.low + ":" + s.high + " runs backwards");
    if (!(step > 0.0) || !std::isfinite(step))
      throw std::invalid_argument("constant " + s.name + ": the step of a range must be positive");
    if (!s.step.empty() && step > hi - lo)
      throw std::invalid_argument("constant " + s.name + ": the step " + s.step + " is bigger than the range");
    for (std::size_t i = 0;; ++i) {
      const double v = lo + static_cast<double>(i) * step;
      if (!(v <= hi + 0.001 * step)) break;
      out.push_back(Value::of_double(v));
      if (out.size() > kMaxSteps)
        throw std::invalid_argument("constant " + s.name + ": the range has more than a million values");
    }
  }
  if (out.empty())
    throw std::invalid_argument("constant " + s.name + ": the range " + s.low + ":" +
                                (s.step.empty() ? "" : s.step + ":") + s.high + " is empty");
  return out;
}

}  // namespace

std::vector<ConstantValues> expand_constant_settings(const std::vector<ConstantSetting>& settings,
                                                     const std::vector<UndefinedConstant>& needed, bool allow_extra) {
  std::vector<std::pair<std::string, std::vector<Value>>> axes;
  for (const auto& s : settings) {
    const UndefinedConstant* declared = nullptr;
    for (const auto& n : needed) {
      if (n.name == s.name) declared = &n;
    }
    if (declared == nullptr) {
      if (allow_extra) continue;
      throw std::invalid_argument("constant " + s.name +
                                  " is not an undefined constant of the model or its properties");
    }
    axes.emplace_back(s.name, expand_one(s, declared->type));
  }
  for (const auto& n : needed) {
    const bool given =
        std::any_of(settings.begin(), settings.end(), [&](const ConstantSetting& s) { return s.name == n.name; });
    if (!given)
      throw std::invalid_argument("constant " + n.name + " (" + std::string(type_name(n.type)) +
                                  ") has no value: give it with --const " + n.name + "=VALUE");
  }
  std::vector<ConstantValues> out(1);
  // The last setting varies fastest (PRISM's UndefinedConstants iterates that way).
  for (const auto& [name, values] : axes) {
    std::vector<ConstantValues> next;
    next.reserve(out.size() * values.size());
    for (const auto& partial : out) {
      for (const auto& v : values) {
        ConstantValues c = partial;
        c[name] = v;
        next.push_back(std::move(c));
      }
    }
    out = std::move(next);
    if (out.size() > 1'000'000)
      throw std::invalid_argument("the constants' ranges give more than a million combinations");
  }
  return out;
}

ModelSource ModelSource::parse(std::string_view text, std::string name) {
  return from_text(std::make_shared<const std::string>(text), std::move(name));
}

ModelSource ModelSource::from_text(std::shared_ptr<const std::string> text, std::string name) {
  detail::Parser parser(*text, name);
  detail::ModelFile file = parser.parse_model_file();
  file.source = std::move(text);
  ModelSource source;
  source.definition_ = std::make_shared<const detail::ModelDefinition>(detail::check_model(std::move(file)));
  return source;
}

ModelSource ModelSource::read(const std::filesystem::path& path) {
  // Read once and parsed in place: the file is in memory once (it was three times).
  return from_text(std::make_shared<const std::string>(carepath::mdp::detail::read_text_file(path)), path.string());
}

ModelSource ModelSource::as_type(ModelType type) const {
  auto copy = std::make_shared<detail::ModelDefinition>(*definition_);
  copy->type = type;
  // The name indexes hold views of the names: rebuilt over the copy's own strings.
  copy->index_constants();
  copy->index_variables();
  copy->index_actions();
  ModelSource source;
  source.definition_ = std::move(copy);
  return source;
}

ModelType ModelSource::type() const noexcept {
  return definition_->type;
}
const std::string& ModelSource::name() const noexcept {
  return definition_->name;
}
const std::vector<UndefinedConstant>& ModelSource::undefined_constants() const noexcept {
  return definition_->undefined;
}
const std::vector<std::string>& ModelSource::warnings() const noexcept {
  return definition_->warnings;
}

StateSpace::StateSpace(std::vector<Field> fields, std::uint32_t words, std::vector<std::uint64_t> packed)
    : fields_(std::move(fields)), words_(words), packed_(std::move(packed)) {}

StateValuations state_valuations(const BuiltModel& built) {
  StateValuations v;
  const std::size_t n = built.states.size(), vars = built.states.variables();
  for (const auto& info : built.variables) {
    v.variables.push_back(info.name);
    v.is_boolean.push_back(info.type == ValueType::kBool ? 1 : 0);
  }
  v.columns.resize(vars);
  for (std::size_t i = 0; i < vars; ++i) {
    v.columns[i].reserve(n);
    for (std::size_t s = 0; s < n; ++s) v.columns[i].push_back(built.states.value(s, i));
  }
  return v;
}

BuiltModel build(const ModelSource& source, const ConstantValues& constants, const BuildOptions& options) {
  return detail::build_model(source.definition(), constants, options);
}

void export_explicit(const BuiltModel& built, const std::string& base,
                     const std::function<void(const std::string& filename, const std::string& contents)>& write) {
  const Model& m = built.model;
  auto emit = [&](const std::string& name, auto&& writer) {
    std::ostringstream out;
    writer(out);
    write(name, out.str());
  };
  emit(base + ".tra", [&](std::ostream& o) { write_prism_tra(o, m); });
  emit(base + ".lab", [&](std::ostream& o) { write_prism_lab(o, m); });
  emit(base + ".sta", [&](std::ostream& o) {
    // PRISM's .sta: "(v1,...,vn)", then "i:(x1,...,xn)" with booleans as true/false.
    o << "# States\n(";
    for (std::size_t i = 0; i < built.variables.size(); ++i) o << (i ? "," : "") << built.variables[i].name;
    o << ")\n";
    std::string line;
    for (std::size_t s = 0; s < built.states.size(); ++s) {
      line = std::to_string(s);
      line += ":(";
      for (std::size_t i = 0; i < built.variables.size(); ++i) {
        if (i != 0) line += ',';
        const std::int32_t v = built.states.value(s, i);
        if (built.variables[i].type == ValueType::kBool)
          line += v != 0 ? "true" : "false";
        else
          line += std::to_string(v);
      }
      line += ")\n";
      o << line;
    }
  });
  const auto rewards = m.rewards();
  for (std::size_t r = 0; r < rewards.size(); ++r) {
    const std::string stem = rewards.size() == 1 ? base : base + std::to_string(r + 1);
    emit(stem + ".srew", [&](std::ostream& o) { write_prism_srew(o, m, rewards[r]); });
    emit(stem + ".trew", [&](std::ostream& o) { write_prism_trew(o, m, rewards[r]); });
  }
}

}  // namespace carepath::mdp::prism
