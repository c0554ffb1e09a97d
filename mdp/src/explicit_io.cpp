// PRISM explicit files (.tra/.lab/.sta/.srew/.trew, plain or gzip): readers with "file:line: problem"
// errors, and writers with the shortest digits that read back (Storm's DRN: drn.cpp).
#include <carepath/mdp/explicit_io.hpp>

#include "explicit_fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

namespace carepath::mdp {
namespace {

// A .tra's header: "STATES TRANSITIONS" (DTMC, CTMC) or "STATES CHOICES TRANSITIONS" (MDP); mdp says which.
TraHeader parse_tra_header(LineReader& in, bool& mdp) {
  Fields head(header_line(in, nullptr));
  TraHeader h;
  h.states = field_uint(in, head, "the number of states");
  const std::uint64_t second = field_uint(in, head, "the number of transitions");
  std::string_view third_s;
  mdp = head.next(third_s);
  h.choices = h.states;
  h.transitions = second;
  if (mdp) {
    h.choices = second;
    if (!parse_uint(third_s, h.transitions))
      in.fail("expected the number of transitions, found '" + std::string(third_s) + "'");
    no_more(in, head);
  }
  if (h.states == 0) in.fail("the model has no states");
  if (h.states > kMaxEntries || h.transitions > kMaxEntries) in.fail("model too large for 32-bit indices");
  return h;
}

Model read_tra(const std::filesystem::path& path, bool inflate_ahead) {
  LineReader in(path, inflate_ahead);
  bool mdp = false;
  const auto [states, choices, transitions] = parse_tra_header(in, mdp);
  std::string_view line;

  ModelBuilder b;
  // The header's counts size the arrays only up to kReserveCap: a header of 4e9 states on a two-line file
  // must not allocate 80 GB (it threw std::bad_alloc, without the file's name). Past the cap, the arrays
  // grow as lines are read; the largest corpus models (2.9 million transitions) stay under it.
  b.reserve(std::min(states, kReserveCap), std::min(choices, kReserveCap), std::min(transitions, kReserveCap));
  std::uint64_t current_state = 0, current_choice = 0, seen = 0;
  bool started = false;
  std::size_t last_line = in.line_number();
  auto attributed = [&](std::size_t at, auto&& call) {
    try {
      call();
    } catch (const ModelError& e) {
      throw ModelError(in.name() + ":" + std::to_string(at) + ": " + e.what());
    }
  };
  while (in.next(line)) {
    if (is_blank(line) || is_comment(line)) continue;
    Fields f(line);
    const std::uint64_t s = field_uint(in, f, "the source state");
    const std::uint64_t k = mdp ? field_uint(in, f, "the choice index") : 0;
    const std::uint64_t t = field_uint(in, f, "the target state");
    const double p = field_double(in, f, "the probability");
    std::string_view action;
    f.next(action);
    no_more(in, f);
    check_state(in, s, states, "source state");
    check_state(in, t, states, "target state");
    if (!started || s != current_state) {
      if (started && s < current_state)
        in.fail("lines are not sorted by source state (" + std::to_string(s) + " after " +
                std::to_string(current_state) + ")");
      if ((!started && s != 0) || (started && s != current_state + 1)) {
        in.fail("state " + std::to_string(started ? current_state + 1 : 0) +
                " has no transitions (every state needs a choice)");
      }
      if (k != 0) in.fail("the first choice of state " + std::to_string(s) + " must be 0, found " + std::to_string(k));
      attributed(last_line, [&] {
        b.add_state();
        b.add_choice(action);
      });
      current_state = s;
      current_choice = 0;
      started = true;
    } else if (k != current_choice) {
      if (k != current_choice + 1)
        in.fail("choice " + std::to_string(k) + " of state " + std::to_string(s) + " follows choice " +
                std::to_string(current_choice));
      attributed(last_line, [&] { b.add_choice(action); });
      current_choice = k;
    }
    attributed(in.line_number(), [&] { b.add_transition(static_cast<StateIndex>(t), p); });
    last_line = in.line_number();
    ++seen;
  }
  if (seen != transitions)
    in.fail("the header announces " + std::to_string(transitions) + " transitions, the file has " +
            std::to_string(seen));
  if (started && current_state + 1 != states)
    in.fail("state " + std::to_string(current_state + 1) + " has no transitions (every state needs a choice)");
  Model m;
  attributed(last_line, [&] { b.finish_into(m); });
  if (mdp && m.choice_count() != choices) {
    throw ModelError(in.name() + ": the header announces " + std::to_string(choices) + " choices, the file has " +
                     std::to_string(m.choice_count()));
  }
  return m;
}

void read_lab(const std::filesystem::path& path, Model& m, StateIndex& initial, bool inflate_ahead) {
  LineReader in(path, inflate_ahead);
  std::string_view line = header_line(in, nullptr);
  std::vector<std::string> names;
  Fields head(line);
  std::string_view token;
  while (head.next(token)) {
    const auto eq = token.find('=');
    std::uint64_t index = 0;
    if (eq == std::string_view::npos || !parse_uint(token.substr(0, eq), index) || token.size() < eq + 3 ||
        token[eq + 1] != '"' || token.back() != '"') {
      in.fail("expected label declarations i=\"name\", found '" + std::string(token) + "'");
    }
    if (index != names.size()) in.fail("label indices must count up from 0, found " + std::to_string(index));
    names.emplace_back(token.substr(eq + 2, token.size() - eq - 3));
  }
  // Every label's set is a bit per state: refuse a header whose sets would outgrow kMaxLabelBits before
  // sizing any (30,000 labels over 300,000 states asked 1.1 GB of a 4.9 MB file); then size each set
  // when its label first holds, so that memory follows what the file says.
  if (static_cast<double>(names.size()) * static_cast<double>(m.state_count()) > static_cast<double>(kMaxLabelBits)) {
    in.fail(std::to_string(names.size()) + " labels over " + std::to_string(m.state_count()) +
            " states: more label bits than the " + std::to_string(kMaxLabelBits) + " a model may hold");
  }
  std::vector<BitSet> sets(names.size());
  while (in.next(line)) {
    if (is_blank(line) || is_comment(line)) continue;
    const auto colon = line.find(':');
    std::uint64_t s = 0;
    if (colon == std::string_view::npos || !parse_uint(line.substr(0, colon), s))
      in.fail("expected 's: label indices'");
    check_state(in, s, m.state_count(), "state");
    Fields f(line.substr(colon + 1));
    while (f.next(token)) {
      std::uint64_t index = 0;
      if (!parse_uint(token, index) || index >= names.size())
        in.fail("unknown label index '" + std::string(token) + "'");
      if (sets[index].size() == 0) sets[index] = BitSet(m.state_count());
      sets[index].set(s);
    }
  }
  bool have_init = false;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (sets[i].size() == 0) sets[i] = BitSet(m.state_count());  // a label that holds nowhere
    if (names[i] == "init") {
      const std::size_t count = sets[i].count();
      if (count != 1)
        throw ModelError(in.name() + ": the \"init\" label holds in " + std::to_string(count) +
                         " states; exactly one is supported");
      sets[i].for_each([&](std::size_t s) { initial = static_cast<StateIndex>(s); });
      have_init = true;
    }
    m.set_label(names[i], std::move(sets[i]));
  }
  if (!have_init) throw ModelError(in.name() + ": no \"init\" label");
}

void read_srew(const std::filesystem::path& path, const Model& m, std::map<std::string, std::vector<double>>& rewards,
               std::vector<std::string>& order, bool inflate_ahead) {
  LineReader in(path, inflate_ahead);
  std::string name;
  Fields head(header_line(in, &name));
  const std::uint64_t states = field_uint(in, head, "the number of states");
  const std::uint64_t count = field_uint(in, head, "the number of entries");
  no_more(in, head);
  if (states != m.state_count())
    in.fail("the header says " + std::to_string(states) + " states, the model has " + std::to_string(m.state_count()));
  auto [it, inserted] = rewards.try_emplace(name, m.choice_count(), 0.0);
  if (inserted) order.push_back(name);
  std::vector<double>& r = it->second;
  const auto gs = m.group_start();
  std::string_view line;
  std::uint64_t seen = 0;
  while (in.next(line)) {
    if (is_blank(line) || is_comment(line)) continue;
    Fields f(line);
    const std::uint64_t s = field_uint(in, f, "the state");
    const double value = field_double(in, f, "the reward");
    no_more(in, f);
    check_state(in, s, states, "state");
    if (!std::isfinite(value)) in.fail("reward is not finite");
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) r[c] += value;  // collected on leaving s, by any choice
    ++seen;
  }
  if (seen != count)
    in.fail("the header announces " + std::to_string(count) + " entries, the file has " + std::to_string(seen));
}

void read_trew(const std::filesystem::path& path, const Model& m, std::map<std::string, std::vector<double>>& rewards,
               std::vector<std::string>& order, bool inflate_ahead) {
  LineReader in(path, inflate_ahead);
  std::string name;
  std::string_view line = header_line(in, &name);
  Fields head(line);
  const std::uint64_t states = field_uint(in, head, "the number of states");
  const std::uint64_t second = field_uint(in, head, "the number of entries");
  std::string_view third_s;
  const bool mdp = head.next(third_s);
  std::uint64_t count = second;
  if (mdp && !parse_uint(third_s, count))
    in.fail("expected the number of entries, found '" + std::string(third_s) + "'");
  if (states != m.state_count())
    in.fail("the header says " + std::to_string(states) + " states, the model has " + std::to_string(m.state_count()));
  if (mdp && second != m.choice_count())
    in.fail("the header says " + std::to_string(second) + " choices, the model has " +
            std::to_string(m.choice_count()));
  auto [it, inserted] = rewards.try_emplace(name, m.choice_count(), 0.0);
  if (inserted) order.push_back(name);
  std::vector<double>& r = it->second;
  std::vector<double> per_choice_seen(mdp ? m.choice_count() : 0, std::numeric_limits<double>::quiet_NaN());
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  const auto vals = m.values();
  std::uint64_t seen = 0;
  while (in.next(line)) {
    if (is_blank(line) || is_comment(line)) continue;
    Fields f(line);
    const std::uint64_t s = field_uint(in, f, "the state");
    const std::uint64_t k = mdp ? field_uint(in, f, "the choice") : 0;
    const std::uint64_t t = field_uint(in, f, "the target state");
    const double value = field_double(in, f, "the reward");
    no_more(in, f);
    check_state(in, s, states, "state");
    check_state(in, t, states, "target state");
    if (!std::isfinite(value)) in.fail("reward is not finite");
    if (mdp) {
      if (k >= gs[s + 1] - gs[s]) in.fail("state " + std::to_string(s) + " has no choice " + std::to_string(k));
      const std::uint32_t c = gs[s] + static_cast<std::uint32_t>(k);
      // PRISM repeats a choice's reward on the line of every successor: read it once.
      if (std::isnan(per_choice_seen[c])) {
        per_choice_seen[c] = value;
        r[c] += value;
      } else if (per_choice_seen[c] != value) {
        in.fail("choice " + std::to_string(k) + " of state " + std::to_string(s) + " has two different rewards");
      }
    } else {
      const std::uint32_t c = gs[s];
      const auto* begin = cols.data() + rs[c];
      const auto* end = cols.data() + rs[c + 1];
      const auto* at = std::find(begin, end, static_cast<StateIndex>(t));
      if (at == end) in.fail("no transition " + std::to_string(s) + " -> " + std::to_string(t) + " in the model");
      r[c] += vals[static_cast<std::size_t>(at - cols.data())] * value;  // expectation over the successors
    }
    ++seen;
  }
  if (seen != count)
    in.fail("the header announces " + std::to_string(count) + " entries, the file has " + std::to_string(seen));
}

// A .sta file: "(v1,v2,...)", then "s:(value,value,...)" for every state in order, each value an integer
// or true/false (a variable keeps its kind across states).
// A .sta part "(...)": what is inside the parentheses.
std::string_view inside_parentheses(LineReader& in, std::string_view text, const char* what) {
  const auto open = text.find_first_not_of(" \t");
  const auto close = text.find_last_not_of(" \t");
  if (open == std::string_view::npos || text[open] != '(' || text[close] != ')') {
    in.fail(std::string("expected ") + what + " in parentheses, found '" + std::string(text) + "'");
  }
  return text.substr(open + 1, close - open - 1);
}

// The comma-separated, trimmed parts of text into `parts` (reused line after line: no allocation per state).
void split_commas(std::string_view text, std::vector<std::string_view>& parts) {
  parts.clear();
  for (std::size_t from = 0;;) {
    const auto comma = text.find(',', from);
    std::string_view part = text.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from);
    const auto first = part.find_first_not_of(" \t");
    part = first == std::string_view::npos ? std::string_view{}
                                           : part.substr(first, part.find_last_not_of(" \t") - first + 1);
    parts.push_back(part);
    if (comma == std::string_view::npos) return;
    from = comma + 1;
  }
}

enum class StaKind : std::uint8_t { kUnknown, kInteger, kBoolean };

// One state's values into v.columns, each an integer or true/false, of the kind the variable had before.
void read_sta_values(LineReader& in, const std::vector<std::string_view>& values, StateValuations& v,
                     std::vector<StaKind>& kinds) {
  const std::size_t width = v.variables.size();
  if (values.size() != width)
    in.fail("expected " + std::to_string(width) + " values, found " + std::to_string(values.size()));
  for (std::size_t i = 0; i < width; ++i) {
    const std::string_view text = values[i];
    std::int64_t value = 0;
    StaKind kind = StaKind::kBoolean;
    if (text == "true" || text == "false") {
      value = text == "true" ? 1 : 0;
    } else {
      kind = StaKind::kInteger;
      if (!detail::parse_int(text, value)) {
        in.fail("expected an integer, true or false for variable '" + v.variables[i] + "', found '" +
                std::string(text) + "'");
      }
    }
    if (kinds[i] != StaKind::kUnknown && kinds[i] != kind) {
      in.fail("variable '" + v.variables[i] + "' is " + (kinds[i] == StaKind::kBoolean ? "boolean" : "an integer") +
              " in the states before, found '" + std::string(text) + "'");
    }
    kinds[i] = kind;
    v.columns[i].push_back(value);
  }
}

// The common line "s:(v,...,v)" — state `expected`, no spaces, each value an integer or true/false of the kind
// its variable had before — parsed in one pass into `values` and `kinds`. False for anything else, having
// changed nothing: the general path then reads the line and names what is wrong. (wlan5_TTM10_k2's .sta,
// 1,295,218 lines: split into fields first, it took a fifth of the whole check call.)
bool read_sta_line_fast(std::string_view line, std::uint64_t expected, std::vector<std::int64_t>& values,
                        std::vector<StaKind>& kinds, std::vector<StaKind>& line_kinds) {
  const char* p = line.data();
  const char* const end = p + line.size();
  std::uint64_t s = 0;
  const auto [after_state, state_error] = std::from_chars(p, end, s);
  if (state_error != std::errc() || after_state == p || s != expected || end - after_state < 2 ||
      after_state[0] != ':' || after_state[1] != '(')
    return false;
  p = after_state + 2;
  const std::size_t width = kinds.size();
  for (std::size_t i = 0; i < width; ++i) {
    std::int64_t value = 0;
    StaKind kind = StaKind::kInteger;
    if (p < end && (*p == 't' || *p == 'f')) {
      kind = StaKind::kBoolean;
      if (end - p >= 4 && std::memcmp(p, "true", 4) == 0) {
        value = 1;
        p += 4;
      } else if (end - p >= 5 && std::memcmp(p, "false", 5) == 0) {
        p += 5;
      } else {
        return false;
      }
    } else {
      const auto [after, error] = std::from_chars(p, end, value);
      if (error != std::errc() || after == p) return false;
      p = after;
    }
    if (kinds[i] != StaKind::kUnknown && kinds[i] != kind) return false;
    if (p == end || *p != (i + 1 < width ? ',' : ')')) return false;
    ++p;
    values[i] = value;
    line_kinds[i] = kind;
  }
  if (p != end || width == 0) return false;
  std::copy(line_kinds.begin(), line_kinds.end(), kinds.begin());
  return true;
}

void read_sta(const std::filesystem::path& path, Model& m, bool inflate_ahead) {
  LineReader in(path, inflate_ahead);
  const std::string_view head = header_line(in, nullptr);
  StateValuations v;
  std::vector<std::string_view> parts;
  split_commas(inside_parentheses(in, head, "the variable names"), parts);
  for (const std::string_view name : parts) {
    if (!detail::is_identifier(name)) in.fail("'" + std::string(name) + "' is not a variable name");
    if (v.variable_index(name) != StateValuations::kNoVariable)
      in.fail("variable '" + std::string(name) + "' is named twice");
    v.variables.emplace_back(name);
  }
  std::vector<StaKind> kinds(v.variables.size(), StaKind::kUnknown);
  v.columns.resize(v.variables.size());
  for (IntegerColumn& column : v.columns) column.reserve(m.state_count());
  std::uint64_t expected = 0;
  std::string_view line;
  std::vector<std::int64_t> values(v.variables.size());
  std::vector<StaKind> line_kinds(v.variables.size());
  while (in.next(line)) {
    if (expected < m.state_count() && read_sta_line_fast(line, expected, values, kinds, line_kinds)) {
      for (std::size_t i = 0; i < values.size(); ++i) v.columns[i].push_back(values[i]);
      ++expected;
      continue;
    }
    if (is_blank(line) || is_comment(line)) continue;
    const auto colon = line.find(':');
    std::uint64_t s = 0;
    if (colon == std::string_view::npos || !parse_uint(line.substr(0, colon), s)) in.fail("expected 's:(values)'");
    if (s != expected)
      in.fail("states must be listed in order 0, 1, ...; expected " + std::to_string(expected) + ", found " +
              std::to_string(s));
    check_state(in, s, m.state_count(), "state");
    split_commas(inside_parentheses(in, line.substr(colon + 1), "the state's values"), parts);
    read_sta_values(in, parts, v, kinds);
    ++expected;
  }
  if (expected != m.state_count()) {
    throw ModelError(in.name() + ": lists " + std::to_string(expected) + " states, the model has " +
                     std::to_string(m.state_count()));
  }
  for (const StaKind kind : kinds) v.is_boolean.push_back(kind == StaKind::kBoolean ? 1 : 0);
  m.set_state_valuations(std::move(v));
}

}  // namespace

ExplicitReadOptions ExplicitReadOptions::for_threads(unsigned threads) {
  ExplicitReadOptions options;
  options.inflate_ahead = threads == 0 ? std::thread::hardware_concurrency() > 1 : threads > 1;
  return options;
}

TraHeader read_tra_header(const std::filesystem::path& tra) {
  LineReader in(tra, false);
  bool mdp = false;
  return parse_tra_header(in, mdp);
}

Model read_prism_explicit(const PrismExplicitFiles& files, const ExplicitReadOptions& options) {
  const bool ahead = options.inflate_ahead;
  Model m = read_tra(files.tra, ahead);
  StateIndex initial = 0;
  if (!files.lab.empty()) {
    read_lab(files.lab, m, initial, ahead);
  } else {
    BitSet init(m.state_count());
    init.set(0);
    m.set_label("init", std::move(init));
  }
  m.set_initial_state(initial);
  if (!files.sta.empty()) read_sta(files.sta, m, ahead);
  std::map<std::string, std::vector<double>> rewards;
  std::vector<std::string> order;
  for (const auto& p : files.srew) read_srew(p, m, rewards, order, ahead);
  for (const auto& p : files.trew) read_trew(p, m, rewards, order, ahead);
  // The unnamed structure, if any, comes first (R=? with no name means the first structure).
  std::stable_sort(order.begin(), order.end(),
                   [](const std::string& a, const std::string& b) { return a.empty() && !b.empty(); });
  for (const auto& name : order) m.add_reward(RewardStructure{name, std::move(rewards[name])});
  return m;
}

PrismExplicitFiles find_prism_export(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw ModelError(dir.string() + ": not a folder");
  auto strip_gz = [](std::string name) {
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0) name.resize(name.size() - 3);
    return name;
  };
  auto ends_with = [](const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  PrismExplicitFiles files;
  for (const auto& p : entries) {
    const std::string name = strip_gz(p.filename().string());
    if (ends_with(name, ".tra")) {
      if (!files.tra.empty()) throw ModelError(dir.string() + ": more than one .tra file");
      files.tra = p;
    } else if (ends_with(name, ".lab")) {
      files.lab = p;
    } else if (ends_with(name, ".sta")) {
      files.sta = p;
    } else if (ends_with(name, ".srew")) {
      files.srew.push_back(p);
    } else if (ends_with(name, ".trew")) {
      files.trew.push_back(p);
    }
  }
  if (files.tra.empty()) throw ModelError(dir.string() + ": no .tra or .tra.gz file in the folder");
  return files;
}

void write_prism_tra(std::ostream& out, const Model& m) {
  // PRISM's layout per type: "S T" and "s t p [a]" for DTMCs (a CTMC's p is its rate), "S C T" and
  // "s k t p [a]" for MDPs, "S C T" and "s k t [a]" for LTSs (no probabilities).
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const ModelType type = m.type();
  const bool chain = type == ModelType::kDtmc || type == ModelType::kCtmc;
  const auto rates = m.rates();
  const bool with_transition_actions = !m.transition_action_ids().empty();
  out << "# Transitions ("
      << (type == ModelType::kDtmc   ? "DTMC"
          : type == ModelType::kCtmc ? "CTMC"
          : type == ModelType::kLts  ? "LTS"
                                     : "MDP")
      << ")\n";
  if (chain)
    out << m.state_count() << ' ' << m.transition_count() << '\n';
  else
    out << m.state_count() << ' ' << m.choice_count() << ' ' << m.transition_count() << '\n';
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        out << s << ' ';
        if (!chain) out << (c - gs[s]) << ' ';
        out << m.columns()[j];
        if (type != ModelType::kLts)
          out << ' ' << fmt17(type == ModelType::kCtmc && !rates.empty() ? rates[j] : m.values()[j]);
        const std::string_view action = with_transition_actions ? m.transition_action_name(j) : m.action_name(c);
        if (!action.empty()) out << ' ' << action;
        out << '\n';
      }
    }
  }
}

void write_prism_lab(std::ostream& out, const Model& m) {
  // "init" first, as PRISM writes it.
  std::vector<std::string> names;
  names.emplace_back("init");
  for (const auto& n : m.label_names()) {
    if (n == "init") continue;
    // The .lab header is split at spaces and each name read between quotes: a name must fit that.
    const bool writable = !n.empty() && std::none_of(n.begin(), n.end(), [](char c) {
      return c == ' ' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (!writable)
      throw ModelError("label '" + n + "' cannot be written to a .lab file (no spaces, quotes or control bytes)");
    names.push_back(n);
  }
  out << "# Labels\n";
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? " " : "") << i << "=\"" << names[i] << '"';
  out << '\n';
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    std::string line;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const BitSet* set = m.label(names[i]);
      const bool holds = names[i] == "init" ? s == m.initial_state() : set != nullptr && set->test(s);
      if (holds) line += ' ' + std::to_string(i);
    }
    if (!line.empty()) out << s << ':' << line << '\n';
  }
}

void write_prism_sta(std::ostream& out, const Model& m) {
  const StateValuations* v = m.state_valuations();
  if (v == nullptr) throw ModelError("the model has no state valuations to write");
  out << "# States\n(";
  for (std::size_t i = 0; i < v->variables.size(); ++i) out << (i ? "," : "") << v->variables[i];
  out << ")\n";
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    out << s << ":(";
    for (std::size_t i = 0; i < v->variables.size(); ++i) {
      const std::int64_t value = v->value(s, i);
      if (i != 0) out << ',';
      if (v->is_boolean[i] != 0)
        out << (value != 0 ? "true" : "false");
      else
        out << value;
    }
    out << ")\n";
  }
}

void write_prism_trew(std::ostream& out, const Model& m, const RewardStructure& reward) {
  // A declared structure (PRISM-language models) writes its transition rewards as PRISM does: a choice's
  // reward on each of its transitions for MDPs, each transition's own for DTMCs/CTMCs. Otherwise the
  // solver's per-choice values are written, which PRISM reads back as the same expectations.
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const ModelType type = m.type();
  const bool chain = type == ModelType::kDtmc || type == ModelType::kCtmc;
  const bool declared = !reward.transition_reward.empty();
  std::ostringstream body;
  std::size_t count = 0;
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      if (!chain || !declared) {
        const double r = declared ? reward.transition_reward[c] : reward.choice_reward[c];
        if (r == 0.0) continue;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          body << s << ' ';
          if (!chain) body << (c - gs[s]) << ' ';
          body << m.columns()[j] << ' ' << fmt17(r) << '\n';
          ++count;
        }
        continue;
      }
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        if (reward.transition_reward[j] == 0.0) continue;
        body << s << ' ' << m.columns()[j] << ' ' << fmt17(reward.transition_reward[j]) << '\n';
        ++count;
      }
    }
  }
  out << "# Reward structure" << (reward.name.empty() ? "" : " \"" + reward.name + "\"") << "\n# Transition rewards\n";
  if (chain)
    out << m.state_count() << ' ' << count << '\n';
  else
    out << m.state_count() << ' ' << m.choice_count() << ' ' << count << '\n';
  out << body.str();
}

void write_prism_srew(std::ostream& out, const Model& m, const RewardStructure& reward) {
  out << "# Reward structure" << (reward.name.empty() ? "" : " \"" + reward.name + "\"") << "\n# State rewards\n";
  std::size_t count = 0;
  for (const double r : reward.state_reward) count += r != 0.0 ? 1 : 0;
  out << m.state_count() << ' ' << count << '\n';
  for (std::size_t s = 0; s < reward.state_reward.size(); ++s) {
    if (reward.state_reward[s] != 0.0) out << s << ' ' << fmt17(reward.state_reward[s]) << '\n';
  }
}

}  // namespace carepath::mdp
