// Reading and writing explicit models: PRISM's -exportmodel files (.tra, .lab, .sta, .srew, .trew, each
// optionally .gz) and Storm's DRN text format, for DTMCs and MDPs. Errors are "file:line: what is wrong".
#pragma once

#include <carepath/mdp/model.hpp>

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace carepath::mdp {

/// The most bits (labels × states) a .lab file's labels may take: 2^32, 512 MiB. A header declaring more
/// is refused before anything is sized by it.
inline constexpr std::uint64_t kMaxLabelBits = std::uint64_t{1} << 32;

struct PrismExplicitFiles {
  std::filesystem::path tra;                ///< required
  std::filesystem::path lab;                ///< optional (without it: only "init" = state 0)
  std::vector<std::filesystem::path> srew;  ///< state rewards; "# Reward structure "name"" names each
  std::vector<std::filesystem::path> trew;  ///< transition rewards
  /// Optional: the variables' values per state (Model::state_valuations). Last, so that aggregate
  /// initialisers written before it existed keep their meaning.
  std::filesystem::path sta{};
};

/// How the explicit readers may use a second thread. The model read is the same either way, and so is any
/// error but the line at which zlib's error on a corrupt .gz file is reported.
struct ExplicitReadOptions {
  /// A gzip file of 1 MiB or more is inflated on a second thread, a few blocks ahead of the parsing
  /// (docs/benchmarks.md: wlan5_TTM10_k2's 11.7 MB .tra.gz). False: everything on the calling thread.
  bool inflate_ahead = true;
  /// For a thread count as `carepath check --threads` and Python's `threads` give it: 1 keeps one thread;
  /// 0 (one per core) inflates ahead on a machine of more than one core, 2 or more always.
  [[nodiscard]] static ExplicitReadOptions for_threads(unsigned threads);
};

/// The counts a .tra file's first line announces: a DTMC's or CTMC's choices are its states.
struct TraHeader {
  std::uint64_t states = 0, choices = 0, transitions = 0;
};

/// Reads only a .tra[.gz] file's header line, as read_prism_explicit checks it (so as to size memory before
/// the whole file is read). Throws ModelError("file:line: ...") on a header read_prism_explicit refuses.
[[nodiscard]] TraHeader read_tra_header(const std::filesystem::path& tra);

/// Reads PRISM explicit files. A reward file without a name header belongs to the unnamed structure;
/// files naming the same structure are summed into one. Throws ModelError("file:line: ...").
[[nodiscard]] Model read_prism_explicit(const PrismExplicitFiles& files, const ExplicitReadOptions& options = {});

/// The files of one `prism -exportmodel DIR/NAME.all` folder: the one NAME.tra[.gz] in `dir`, its .lab and .sta, and
/// every .srew/.trew beside it (in name order). Throws ModelError naming the folder when there is no .tra.
[[nodiscard]] PrismExplicitFiles find_prism_export(const std::filesystem::path& dir);

/// Writes the model back in PRISM's explicit format with 17 significant digits, in the layout of its type
/// (DTMC, CTMC with its rates, MDP, LTS) and with per-transition actions where the model has them.
void write_prism_tra(std::ostream& out, const Model& model);
void write_prism_lab(std::ostream& out, const Model& model);
/// Writes the state valuations as a .sta file; throws ModelError when the model has none.
void write_prism_sta(std::ostream& out, const Model& model);
/// Writes one reward structure as .trew and .srew files. A structure with its declared parts
/// (RewardStructure::state_reward / transition_reward, as PRISM-language models have) is written as PRISM
/// writes it; otherwise the per-choice rewards go to the .trew (a DTMC's on each transition of the state
/// with the same value, which PRISM reads as the same expectation) and the .srew is all zero.
void write_prism_trew(std::ostream& out, const Model& model, const RewardStructure& reward);
void write_prism_srew(std::ostream& out, const Model& model, const RewardStructure& reward);

/// Storm's DRN ("@type: DTMC" or "MDP", "@nr_states", "@model", "state s [rewards] labels", "action a
/// [rewards]", "t : p"). Choice rewards come from "action" lines, state rewards are folded in.
[[nodiscard]] Model read_drn(const std::filesystem::path& path, const ExplicitReadOptions& options = {});
void write_drn(std::ostream& out, const Model& model);

}  // namespace carepath::mdp
