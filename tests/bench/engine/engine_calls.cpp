// fuzzynav-engine-calls FILE [N] [--exact]: N (default 2560) CompiledEngine::process() calls
// on 256 uniform random rows (the benchmark's seed), after 256 warm-up calls. For counting
// instructions per evaluation, noise-free on a shared machine:
//   valgrind --tool=callgrind --toggle-collect='*run_calls*' fuzzynav-engine-calls FILE
// then the total Ir divided by N.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/fuzzy/compiled_engine.hpp"

namespace {

namespace fz = fuzzynav::core::fuzzy;

[[gnu::noinline]] void run_calls(const fz::CompiledEngine& e,
                                 const std::vector<std::vector<double>>& rows, fz::Workspace& ws,
                                 std::vector<double>& out, int n) {
  for (int k = 0; k < n; ++k) e.process(rows[static_cast<std::size_t>(k) % rows.size()], out, ws);
}

[[gnu::noinline]] void warm_up(const fz::CompiledEngine& e,
                               const std::vector<std::vector<double>>& rows, fz::Workspace& ws,
                               std::vector<double>& out) {
  for (const auto& row : rows) e.process(row, out, ws);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE [N] [--exact]\n", argv[0]);
    return 64;
  }
  int n = 2560;
  bool exact = false;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--exact") {
      exact = true;
    } else {
      n = std::atoi(argv[i]);
    }
  }
  try {
    const auto e = fz::CompiledEngine::load_file(argv[1], fz::CompileOptions{exact});
    std::mt19937_64 rng(42);
    std::vector<std::vector<double>> rows(256, std::vector<double>(e.input_count()));
    for (auto& row : rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        std::uniform_real_distribution<double> u(e.input_min(i), e.input_max(i));
        row[i] = u(rng);
      }
    }
    auto ws = e.make_workspace();
    std::vector<double> out(e.output_count());
    warm_up(e, rows, ws, out);
    run_calls(e, rows, ws, out, n);
    std::printf("%s: %d evaluations, path %s, last output %.17g\n", argv[1], n,
                e.fast_path() ? "fast" : "general", out.empty() ? 0.0 : out[0]);
  } catch (const fz::LoadError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 65;
  }
  return 0;
}
