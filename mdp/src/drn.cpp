// Storm's DRN text format ("@type: DTMC" or "MDP", "@model", "state s [rewards] labels", "action a
// [rewards]", "t : p"): reader with "file:line: problem" errors, and writer.
#include <carepath/mdp/explicit_io.hpp>

#include "explicit_fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

namespace carepath::mdp {

namespace {
// Parses "[a, b, c]" at the start of `rest`; returns the values and advances `rest` past it.
bool parse_bracket(LineReader& in, std::string_view& rest, std::vector<double>& values) {
  const auto start = rest.find_first_not_of(" \t");
  if (start == std::string_view::npos || rest[start] != '[') return false;
  const auto close = rest.find(']', start);
  if (close == std::string_view::npos) in.fail("unclosed '['");
  std::string_view inner = rest.substr(start + 1, close - start - 1);
  values.clear();
  while (!inner.empty()) {
    const auto comma = inner.find(',');
    std::string_view item = inner.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    double v = 0;
    if (!parse_double(item, v)) in.fail("expected a finite reward value, found '" + std::string(item) + "'");
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    inner.remove_prefix(comma + 1);
  }
  rest.remove_prefix(close + 1);
  return true;
}
}  // namespace

namespace {

// A name as DRN writes it: bare when it is letters, digits and _ . - (and not empty), otherwise in double
// quotes as Storm writes a label with a space. Names with a quotation mark or a control byte have no form
// (Storm refuses them too): ModelError naming what.
bool bare_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
  });
}
std::string drn_name(std::string_view name, const char* what) {
  if (bare_name(name)) return std::string(name);
  for (const char c : name) {
    if (c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw ModelError(std::string(what) + " '" + std::string(name) +
                       "' cannot be written to DRN: it holds a quotation mark or a control byte");
  }
  std::string quoted(1, '"');  // (appended, not "\"" + name + "\"": GCC 12 warns of a false overlap there)
  quoted.append(name);
  quoted.push_back('"');
  return quoted;
}

// The next name of a line of names: bare (up to whitespace) or "quoted" (up to the closing quote).
bool next_name(LineReader& in, std::string_view& rest, std::string& name) {
  std::size_t i = 0;
  while (i < rest.size() && (rest[i] == ' ' || rest[i] == '\t')) ++i;
  rest.remove_prefix(i);
  if (rest.empty()) return false;
  if (rest.front() == '"') {
    const auto close = rest.find('"', 1);
    if (close == std::string_view::npos) in.fail("unterminated quoted name");
    name.assign(rest.substr(1, close - 1));
    rest.remove_prefix(close + 1);
    if (!rest.empty() && rest.front() != ' ' && rest.front() != '\t') in.fail("expected a space after a quoted name");
    return true;
  }
  std::size_t j = 0;
  while (j < rest.size() && rest[j] != ' ' && rest[j] != '\t') ++j;
  name.assign(rest.substr(0, j));
  rest.remove_prefix(j);
  return true;
}

// The comment write_drn puts before "@model" to list every label, those that hold in no state too (DRN has
// no place for them; Storm reads it as a comment).
constexpr std::string_view kLabelsComment = "//labels:";

// What the lines before "@model" say.
struct DrnHeader {
  std::string type;  // "DTMC" or "MDP"
  std::vector<std::string> reward_names;
  std::vector<std::string> labels;  // from the labels comment, when there is one
  std::uint64_t states = 0;
};

DrnHeader read_drn_header(LineReader& in) {
  DrnHeader h;
  std::string_view line;
  bool in_model = false;
  std::string pending;  // section header waiting for its value line
  while (!in_model && in.next(line)) {
    if (line.substr(0, kLabelsComment.size()) == kLabelsComment) {
      std::string_view rest = line.substr(kLabelsComment.size());
      for (std::string name; next_name(in, rest, name);) h.labels.push_back(name);
      continue;
    }
    if (line.substr(0, 2) == "//" || is_blank(line)) continue;
    if (line.substr(0, 5) == "@type") {
      const auto colon = line.find(':');
      std::string_view v = colon == std::string_view::npos ? std::string_view{} : line.substr(colon + 1);
      while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
      h.type = std::string(v);
      if (h.type != "DTMC" && h.type != "MDP") in.fail("unsupported model type '" + h.type + "' (DTMC and MDP are)");
    } else if (line == "@model") {
      in_model = true;
    } else if (line.front() == '@') {
      pending = std::string(line);
    } else if (pending == "@reward_models") {
      std::string_view rest = line;
      for (std::string name; next_name(in, rest, name);) h.reward_names.push_back(name);
      pending.clear();
    } else if (pending == "@nr_states") {
      if (!parse_uint(line, h.states)) in.fail("expected the number of states");
      pending.clear();
    } else {
      pending.clear();
    }
  }
  if (h.type.empty()) in.fail("missing '@type'");
  if (!in_model) in.fail("missing '@model'");
  if (h.states == 0) in.fail("missing or zero '@nr_states'");
  if (h.states > kMaxEntries) in.fail("model too large for 32-bit indices");
  return h;
}

// The "@model" section, line by line, into a ModelBuilder, its labels and rewards. Sized by the states the
// file lists, not by its header (see read_tra): rewards grow a state at a time and each label keeps its
// states until the model is built.
class DrnBody {
 public:
  DrnBody(LineReader& in, const DrnHeader& header)
      : in_(in), h_(header), choice_rewards_(header.reward_names.size()), state_rewards_(header.reward_names.size()) {
    for (const auto& name : header.labels) {
      if (labels_.try_emplace(name).second) label_order_.push_back(name);
    }
  }

  void read() {
    std::string_view line;
    while (in_.next(line)) {
      if (line.substr(0, 2) == "//" || is_blank(line)) continue;
      Fields f(line);
      std::string_view word;
      f.next(word);
      if (word == "state") {
        state_line(f);
      } else if (word == "action") {
        action_line(f);
      } else {
        transition_line(word, f);
      }
    }
    if (!any_state_ || current_ + 1 != h_.states)
      in_.fail("the header announces " + std::to_string(h_.states) + " states, the file lists " +
               std::to_string(any_state_ ? current_ + 1 : 0));
  }

  Model finish() {
    b_.set_initial_state(initial_);
    Model m;
    attributed([&] { b_.finish_into(m); });
    if (h_.type == "DTMC" && !m.is_dtmc()) throw ModelError(in_.name() + ": a DTMC state has more than one action");
    for (const auto& name : label_order_) {
      BitSet holds(m.state_count());
      for (const StateIndex s : labels_[name]) holds.set(s);
      m.set_label(name, std::move(holds));
    }
    if (!have_init_) {
      BitSet init(m.state_count());
      init.set(0);
      m.set_label("init", std::move(init));
    }
    const auto gs = m.group_start();
    for (std::size_t i = 0; i < h_.reward_names.size(); ++i) {
      for (std::size_t s = 0; s < m.state_count(); ++s) {
        for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) choice_rewards_[i][c] += state_rewards_[i][s];
      }
      m.add_reward(RewardStructure{h_.reward_names[i], std::move(choice_rewards_[i])});
    }
    return m;
  }

 private:
  template <class Call>
  void attributed(Call&& call) {
    try {
      call();
    } catch (const ModelError& e) {
      in_.fail(e.what());
    }
  }

  // "state s [rewards] labels"
  void state_line(Fields& f) {
    const std::uint64_t s = field_uint(in_, f, "the state index");
    if (s != (any_state_ ? current_ + 1 : 0))
      in_.fail("states must be listed in order 0, 1, ...; found " + std::to_string(s));
    check_state(in_, s, h_.states, "state");
    attributed([&] { b_.add_state(); });
    for (auto& r : state_rewards_) r.push_back(0.0);  // index s: states come in order
    current_ = s;
    any_state_ = true;
    choice_open_ = false;
    std::string_view rest = f.rest();
    if (parse_bracket(in_, rest, values_)) {
      if (values_.size() != h_.reward_names.size())
        in_.fail("expected " + std::to_string(h_.reward_names.size()) + " state rewards");
      for (std::size_t i = 0; i < values_.size(); ++i) state_rewards_[i][s] = values_[i];
    }
    for (std::string name; next_name(in_, rest, name);) add_label(name, s);
  }

  void add_label(const std::string& name, std::uint64_t s) {
    if (name == "init") {
      if (have_init_) in_.fail("a second initial state");
      initial_ = static_cast<StateIndex>(s);
      have_init_ = true;
    }
    auto [it, inserted] = labels_.try_emplace(name);
    if (inserted) label_order_.push_back(name);
    it->second.push_back(static_cast<StateIndex>(s));
  }

  // "action a [rewards]"
  void action_line(Fields& f) {
    if (!any_state_) in_.fail("'action' before any 'state'");
    std::string_view action;
    if (!f.next(action)) in_.fail("missing the action name");
    std::string_view rest = f.rest();
    std::vector<double> rew;
    if (parse_bracket(in_, rest, rew) && rew.size() != h_.reward_names.size()) {
      in_.fail("expected " + std::to_string(h_.reward_names.size()) + " action rewards");
    }
    attributed([&] { b_.add_choice(h_.type == "MDP" ? action : std::string_view{}); });
    for (std::size_t i = 0; i < h_.reward_names.size(); ++i)
      choice_rewards_[i].push_back(i < rew.size() ? rew[i] : 0.0);
    choice_open_ = true;
  }

  // "t : p"
  void transition_line(std::string_view word, Fields& f) {
    std::uint64_t t = 0;
    if (!parse_uint(word, t))
      in_.fail("expected 'state', 'action' or 'target : probability', found '" + std::string(word) + "'");
    std::string_view colon;
    if (!f.next(colon) || colon != ":") in_.fail("expected ':' after the target state");
    const double p = field_double(in_, f, "the probability");
    no_more(in_, f);
    check_state(in_, t, h_.states, "target state");
    if (!choice_open_) {
      if (h_.type != "DTMC") in_.fail("transition before any 'action' of the state");
      attributed([&] { b_.add_choice(); });
      for (auto& cr : choice_rewards_) cr.push_back(0.0);
      choice_open_ = true;
    }
    attributed([&] { b_.add_transition(static_cast<StateIndex>(t), p); });
  }

  LineReader& in_;
  const DrnHeader& h_;
  ModelBuilder b_;
  std::vector<std::vector<double>> choice_rewards_, state_rewards_;
  std::map<std::string, std::vector<StateIndex>> labels_;
  std::vector<std::string> label_order_;
  StateIndex initial_ = 0;
  bool have_init_ = false;
  std::uint64_t current_ = 0;
  bool any_state_ = false, choice_open_ = false;
  std::vector<double> values_;
};

}  // namespace

Model read_drn(const std::filesystem::path& path, const ExplicitReadOptions& options) {
  LineReader in(path, options.inflate_ahead);
  const DrnHeader header = read_drn_header(in);
  DrnBody body(in, header);
  body.read();
  return body.finish();
}

void write_drn(std::ostream& out, const Model& m) {
  const bool dtmc = m.is_dtmc();
  // Names first (a name that cannot be written throws before anything is written).
  std::vector<std::string> labels, rewards;
  for (const auto& name : m.label_names()) labels.push_back(drn_name(name, "label"));
  for (const auto& r : m.rewards())
    rewards.push_back(r.name.empty() ? std::string(2, '"') : drn_name(r.name, "reward structure"));
  out << "// Exported by carepath\n" << kLabelsComment;
  for (const auto& name : labels) out << ' ' << name;
  out << "\n@type: " << (dtmc ? "DTMC" : "MDP") << "\n@parameters\n\n@reward_models\n";
  for (std::size_t i = 0; i < rewards.size(); ++i) out << (i ? " " : "") << rewards[i];
  out << "\n@nr_states\n" << m.state_count() << "\n@nr_choices\n" << m.choice_count() << "\n@model\n";
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    out << "state " << s;
    if (s == m.initial_state()) out << " init";
    const auto names = m.label_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] != "init" && m.label(names[i])->test(s)) out << ' ' << labels[i];
    }
    out << '\n';
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      out << "\taction ";
      const bool named = !m.action_name(c).empty();
      if (named && !dtmc)
        out << m.action_name(c);
      else
        out << (c - gs[s]);
      if (!m.rewards().empty()) {
        out << " [";
        for (std::size_t i = 0; i < m.rewards().size(); ++i)
          out << (i ? ", " : "") << fmt17(m.rewards()[i].choice_reward[c]);
        out << ']';
      }
      out << '\n';
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j)
        out << "\t\t" << m.columns()[j] << " : " << fmt17(m.values()[j]) << '\n';
    }
  }
}

}  // namespace carepath::mdp
