// write_prism_model: the York generator's text layout, line for line.
#include <carepath/planner/prism_export.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <ostream>

namespace carepath::planner {
namespace {
// The shortest digits that read back to x, laid out as Python's repr does (fixed notation for exponents
// -4..15, else d.dde-XX), without a trailing ".0": 0.0002, 7e-05, 2, 0 — as the York generator wrote them.
std::string shortest(double x) {
  if (x == 0.0) return "0";
  char buffer[40];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::scientific);
  const std::string sci(buffer, r.ptr);  // e.g. "2e-04", "9.14e-03", "1.5e+00"
  const auto e = sci.find('e');
  std::string digits = sci.substr(0, e);
  const int exponent = std::stoi(sci.substr(e + 1));
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  const bool negative = !digits.empty() && digits[0] == '-';
  if (negative) digits.erase(0, 1);
  // Built by appending (GCC 12 warns falsely of overlapping copies in chained operator+ here).
  std::string out;
  if (negative) out.push_back('-');
  if (exponent >= -4 && exponent < 16) {
    if (exponent < 0) {
      out.append("0.");
      out.append(static_cast<std::size_t>(-exponent - 1), '0');
      out.append(digits);
    } else if (static_cast<std::size_t>(exponent) + 1 >= digits.size()) {
      out.append(digits);
      out.append(static_cast<std::size_t>(exponent) + 1 - digits.size(), '0');
    } else {
      out.append(digits, 0, static_cast<std::size_t>(exponent) + 1);
      out.push_back('.');
      out.append(digits, static_cast<std::size_t>(exponent) + 1, std::string::npos);
    }
  } else {
    out.push_back(digits[0]);
    if (digits.size() > 1) {
      out.push_back('.');
      out.append(digits, 1, std::string::npos);
    }
    out.push_back('e');
    out.push_back(exponent < 0 ? '-' : '+');
    if (std::abs(exponent) < 10) out.push_back('0');
    out.append(std::to_string(std::abs(exponent)));
  }
  return out;
}
}  // namespace

std::vector<std::uint32_t> policy_from_path(const core::Environment& env, std::span<const core::NodeId> path) {
  std::vector<std::uint32_t> actions(env.node_count() + 1, 1);
  actions[0] = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto out = env.out_edges(path[i]);
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out[k].to == path[i + 1]) actions[path[i]] = static_cast<std::uint32_t>(k + 1);
    }
  }
  return actions;
}

void write_prism_model(std::ostream& out, const core::Environment& env, const core::HeatOverlay* overlay,
                       core::NodeId start, core::NodeId final_node, std::span<const std::uint32_t> actions,
                       const std::string& comment) {
  const std::size_t n = env.node_count();
  out << "// York-shaped navigation MDP (written by carepath)\n";
  if (!comment.empty()) out << "// " << comment << "\n";
  out << "mdp\n\n// Model parameters\n";
  out << "const int start = " << start << ";\nconst int final = " << final_node << ";\n\n";
  out << "// Create action selections\n";
  for (core::NodeId u = 1; u <= n; ++u) {
    out << "const int a_s" << u << " = " << (u < actions.size() ? actions[u] : 1)
        << "; \t// Selected action in the range 1 to " << env.degree(u) << ";\n";
  }
  out << "\n\n\nmodule workflow\n\tend : bool init false;\n\ts : [0.." << n << "] init " << start << ";\n\n";
  for (core::NodeId u = 1; u <= n; ++u) {
    const core::EdgeId first = env.first_out_edge(u);
    for (std::size_t k = 0; k < env.degree(u); ++k) {
      const core::EdgeId e = first + static_cast<core::EdgeId>(k);
      const core::NodeId v = env.edge(e).to;
      const core::OutcomeTriple& t = core::outcome_of(env, overlay, e);
      out << "\t[s" << u << "_s" << v << "] (s=" << u << ") & (a_s" << u << "=" << (k + 1) << ") & (!end) -> "
          << shortest(t.success) << ":(s'=" << v << ") + " << shortest(t.retry) << ":(s'=" << u << ") + "
          << shortest(t.fail) << ":(s'=0); \n";
    }
  }
  out << "\n\t[end] (!end) & (s=0 | s=final) -> (end'=true);\n\nendmodule\n\n\n\nrewards \"distance\" \n";
  for (core::NodeId u = 1; u <= n; ++u) {
    for (const auto& e : env.out_edges(u))
      out << "\t[s" << u << "_s" << e.to << "] true : " << shortest(e.distance) << ";\n";
  }
  out << "endrewards\n";
}

}  // namespace carepath::planner
