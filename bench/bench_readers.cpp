// Benchmarks of the explicit readers' speed in MB/s of file (issue 23's target: >= 300 MB/s of plain .tra
// text): a generated DTMC written as PRISM writes it, plain and gzip-compressed, and the corpus exports.
#include <benchmark/benchmark.h>

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/model.hpp>

#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using namespace carepath;
namespace fs = std::filesystem;

// A DTMC of `states` states with one to three successors each and PRISM-like probabilities (0.98 / 0.02,
// thirds, 1), written as `prism -exportmodel` writes it: its .tra text. Successors lie within 256 states
// after the source, as in PRISM's breadth-first state order (random ones everywhere would measure cache
// misses of the predecessor lists' build rather than reading).
std::string generated_tra(std::uint32_t states) {
  mdp::ModelBuilder b;
  std::uint64_t x = 88172645463325252ull;  // xorshift64: the same file on every run
  auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return x;
  };
  for (std::uint32_t s = 0; s < states; ++s) {
    b.add_state();
    b.add_choice();
    auto successor = [&] { return static_cast<mdp::StateIndex>((s + 1 + next() % 256) % states); };
    const mdp::StateIndex t1 = successor(), t2 = successor();
    switch (next() % 3) {
      case 0:
        b.add_transition(t1, 0.98);
        b.add_transition(t2 == t1 ? (t1 + 1) % states : t2, 0.02);
        break;
      case 1: {
        const mdp::StateIndex t3 = successor();
        if (t1 == t2 || t2 == t3 || t1 == t3) {
          b.add_transition(t1, 1.0);
        } else {
          b.add_transition(t1, 1.0 / 3.0);
          b.add_transition(t2, 1.0 / 3.0);
          b.add_transition(t3, 1.0 - 2.0 / 3.0);
        }
        break;
      }
      default:
        b.add_transition(t1, 1.0);
        break;
    }
  }
  mdp::Model m;
  b.finish_into(m);
  std::ostringstream out;
  mdp::write_prism_tra(out, m);
  return out.str();
}

struct GeneratedFiles {
  fs::path plain, compressed;
  std::uintmax_t plain_bytes = 0, compressed_bytes = 0;
};

const GeneratedFiles& generated_files() {
  static const GeneratedFiles files = [] {
    GeneratedFiles f;
    const fs::path dir = fs::temp_directory_path() / ("carepath-bench-readers-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string text = generated_tra(400000);
    f.plain = dir / "generated.tra";
    f.compressed = dir / "generated.tra.gz";
    std::ofstream(f.plain, std::ios::binary) << text;
    gzFile gz = gzopen(f.compressed.string().c_str(), "wb6");
    gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
    gzclose(gz);
    f.plain_bytes = fs::file_size(f.plain);
    f.compressed_bytes = fs::file_size(f.compressed);
    return f;
  }();
  return files;
}

void read_tra_file(benchmark::State& state, const fs::path& path, std::uintmax_t bytes,
                   mdp::ExplicitReadOptions options = {}) {
  mdp::PrismExplicitFiles files;
  files.tra = path;
  std::size_t transitions = 0;
  for (auto _ : state) {
    const mdp::Model m = mdp::read_prism_explicit(files, options);
    transitions = m.transition_count();
    benchmark::DoNotOptimize(transitions);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * static_cast<std::int64_t>(state.iterations()));
  state.counters["transitions"] = static_cast<double>(transitions);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

// Plain .tra text, 400,000 states (~15 MB): bytes per second of the file.
void BM_ReadTraPlain(benchmark::State& state) {
  const GeneratedFiles& f = generated_files();
  read_tra_file(state, f.plain, f.plain_bytes);
}
BENCHMARK(BM_ReadTraPlain)->Unit(benchmark::kMillisecond);

// The same text gzip-compressed: bytes per second of the uncompressed text, beside zlib's own
// decompression of it (BM_GunzipOnly), which bounds it on one thread. Argument 1: inflated on a second
// thread while this one parses (ExplicitReadOptions::inflate_ahead, the default); 0: one thread.
void BM_ReadTraGzip(benchmark::State& state) {
  const GeneratedFiles& f = generated_files();
  mdp::ExplicitReadOptions options;
  options.inflate_ahead = state.range(0) != 0;
  read_tra_file(state, f.compressed, f.plain_bytes, options);
  state.counters["compressed_MB"] = static_cast<double>(f.compressed_bytes) / 1e6;
}
BENCHMARK(BM_ReadTraGzip)->ArgName("inflate_ahead")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GunzipOnly(benchmark::State& state) {
  const GeneratedFiles& f = generated_files();
  std::string buffer(1 << 18, '\0');
  for (auto _ : state) {
    gzFile gz = gzopen(f.compressed.string().c_str(), "rb");
    std::uint64_t total = 0;
    for (int got = 0; (got = gzread(gz, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0;)
      total += static_cast<std::uint64_t>(got);
    gzclose(gz);
    benchmark::DoNotOptimize(total);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(f.plain_bytes) * static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_GunzipOnly)->Unit(benchmark::kMillisecond);

}  // namespace
