// The bench tools' common start: a corpus case study's explicit export with its properties file's labels,
// and the target label — or a message naming what is missing (the corpus lives in ../shared).
#pragma once

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace carepath::bench {

struct CorpusCase {
  mdp::Model model;
  mdp::BitSet target;
};

/// Reads EXPORT_DIR's model, defines PROPS's labels on it and takes LABEL's states; throws
/// std::runtime_error naming the folder or label that is not there (reader errors pass through).
inline CorpusCase read_corpus_case(const std::string& dir, const std::string& props, const std::string& label) {
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir + ": no such folder (the corpus lives in ../shared/reference/benchmarks)");
  CorpusCase c{mdp::read_prism_explicit(mdp::find_prism_export(dir)), {}};
  const mdp::PropertiesFile file = mdp::read_properties(props);
  mdp::define_labels(c.model, file, file.constants);
  const mdp::BitSet* states = c.model.label(label);
  if (states == nullptr) throw std::runtime_error("no label \"" + label + "\" in the model or " + props);
  c.target = *states;
  return c;
}

}  // namespace carepath::bench
