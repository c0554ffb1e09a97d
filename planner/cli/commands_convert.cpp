// `carepath convert`: one model from a PRISM-language file, PRISM's explicit files or Storm's DRN, written
// as DRN or as PRISM explicit files (each written atomically); what is read back is the same model.
#include "commands.hpp"
#include "common.hpp"
#include "prism_runner.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/prism_language.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace carepath::cli {
namespace {

struct ConvertOptions {
  std::string model;  // positional: a PRISM-language model
  std::vector<std::string> constants;
  std::string tra, lab, sta, drn, explicit_dir;
  std::vector<std::string> srew, trew;
  std::string to;      // drn | prism
  std::string output;  // drn: the file; prism: the path without extension (DIR/NAME)
};

mdp::Model read_input(const ConvertOptions& o) {
  const int inputs =
      (o.model.empty() ? 0 : 1) + (o.drn.empty() ? 0 : 1) + (o.tra.empty() ? 0 : 1) + (o.explicit_dir.empty() ? 0 : 1);
  if (inputs != 1) throw std::invalid_argument("give one model: MODEL.prism, --tra FILE, --drn FILE or --explicit DIR");
  if (!o.constants.empty() && o.model.empty()) throw std::invalid_argument("--const goes with a PRISM-language model");
  if (!o.model.empty()) {
    PrismRequest request;
    request.model_path = o.model;
    request.constants = const_options(o.constants);
    const PrismSources sources = read_prism_sources(request);
    const auto settings = model_settings(sources, request);
    if (settings.size() != 1)
      throw std::invalid_argument("convert writes one model: give each of the model's constants one value");
    return mdp::prism::build(sources.model, settings.front(), request.build).model;
  }
  if (!o.drn.empty()) return mdp::read_drn(o.drn);
  if (!o.explicit_dir.empty()) return mdp::read_prism_explicit(mdp::find_prism_export(o.explicit_dir));
  return mdp::read_prism_explicit(explicit_files(o));
}

template <class Write>
std::string text_of(Write&& write) {
  std::ostringstream out;
  write(out);
  return out.str();
}

int run_convert(const ConvertOptions& o) {
  const mdp::Model model = read_input(o);
  std::vector<std::pair<std::string, std::string>> files;  // every file's text first, then the writes
  if (o.to == "drn") {
    files.emplace_back(o.output, text_of([&](std::ostream& out) { mdp::write_drn(out, model); }));
  } else {
    files.emplace_back(o.output + ".tra", text_of([&](std::ostream& out) { mdp::write_prism_tra(out, model); }));
    files.emplace_back(o.output + ".lab", text_of([&](std::ostream& out) { mdp::write_prism_lab(out, model); }));
    if (model.state_valuations() != nullptr)
      files.emplace_back(o.output + ".sta", text_of([&](std::ostream& out) { mdp::write_prism_sta(out, model); }));
    // One .srew/.trew pair per structure, named as PRISM's -exportmodel names them (BASE.rew_NAME.*).
    for (std::size_t i = 0; i < model.rewards().size(); ++i) {
      const auto& r = model.rewards()[i];
      const std::string base = model.rewards().size() == 1 && r.name.empty()
                                   ? o.output
                                   : o.output + ".rew_" + (r.name.empty() ? "unnamed" + std::to_string(i + 1) : r.name);
      files.emplace_back(base + ".srew", text_of([&](std::ostream& out) { mdp::write_prism_srew(out, model, r); }));
      files.emplace_back(base + ".trew", text_of([&](std::ostream& out) { mdp::write_prism_trew(out, model, r); }));
    }
  }
  for (const auto& [path, text] : files) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    core::write_file_atomically(path, text);
  }
  fmt::print("{} states, {} choices, {} transitions: wrote {} file{}\n", model.state_count(), model.choice_count(),
             model.transition_count(), files.size(), files.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace

Command register_convert(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* sub =
      app.add_subcommand("convert", "Convert a model between PRISM's language, PRISM's explicit files and Storm's DRN");
  sub->add_option("model", o->model, "PRISM-language model file (dtmc, mdp, ctmc)");
  sub->add_option("--const", o->constants, "The PRISM-language model's constants, NAME=VALUE[,NAME=VALUE...]");
  sub->add_option("--tra", o->tra, "PRISM transitions file (.tra, or .tra.gz)");
  sub->add_option("--lab", o->lab, "PRISM labels file (.lab)");
  sub->add_option("--sta", o->sta, "PRISM states file (.sta)");
  sub->add_option("--srew", o->srew, "PRISM state rewards (repeatable)");
  sub->add_option("--trew", o->trew, "PRISM transition rewards (repeatable)");
  sub->add_option("--drn", o->drn, "Storm DRN file");
  sub->add_option("--explicit", o->explicit_dir, "Folder written by prism -exportmodel DIR/NAME.all");
  sub->add_option("--to", o->to, "drn (one file) or prism (NAME.tra, .lab, .sta, .srew, .trew)")
      ->required()
      ->check(CLI::IsMember({"drn", "prism"}));
  sub->add_option("-o,--output", o->output, "drn: the file to write; prism: DIR/NAME, the files' common path")
      ->required();
  return {sub, [o] { return run_convert(*o); }};
}

}  // namespace carepath::cli
