// fuzzylite vs fuzzynav on the same engines and the same inputs, in one run:
// fuzzylite/<engine> times fl::Engine (setValue, process, getValue), fuzzynav/<engine> times
// CompiledEngine::process. Afterwards a table gives the ratio per engine and whether the
// outputs on the benchmark inputs are bit-identical.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/fuzzy/compiled_engine.hpp"

namespace {

namespace fz = fuzzynav::core::fuzzy;

constexpr std::size_t kRows = 256;
constexpr double kInfinityNs = 1e300;  // a ring of inputs, so branches are not learnt by heart

struct Case {
  std::string name;
  std::filesystem::path file;
  std::unique_ptr<fl::Engine> reference;
  std::unique_ptr<fz::CompiledEngine> compiled;        // default options
  std::unique_ptr<fz::CompiledEngine> compiled_exact;  // CompileOptions::bit_exact
  std::vector<std::vector<double>> rows;
  bool mamdani_centroid = false;
  std::size_t identical = 0;        // default engine's outputs bit-identical to fuzzylite
  std::size_t identical_exact = 0;  // bit-exact engine's
  std::size_t compared = 0;
  double worst = 0.0;  // default engine: max |difference| / output range
};

std::vector<std::filesystem::path> engine_files() {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path examples = "/usr/share/doc/fuzzylite/examples";
  if (std::filesystem::exists(examples)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(examples)) {
      const auto& p = entry.path();
      if (p.extension() != ".fll" || p.string().find("/original/") != std::string::npos) continue;
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  files.emplace_back(std::filesystem::path(FUZZYNAV_BENCH_ENGINE_DIR) / "paper_like.fll");
  return files;
}

std::string case_name(const std::filesystem::path& file) {
  const std::string s = file.string();
  const std::string marker = "/examples/";
  const std::size_t at = s.find(marker);
  if (at == std::string::npos) return file.stem().string();
  std::string rel = s.substr(at + marker.size());
  rel.resize(rel.size() - 4);  // .fll
  std::replace(rel.begin(), rel.end(), '/', '.');
  return rel;
}

std::vector<std::unique_ptr<Case>> load_cases() {
  fl::fuzzylite::setLogging(false);
  std::vector<std::unique_ptr<Case>> cases;
  for (const auto& file : engine_files()) {
    auto c = std::make_unique<Case>();
    c->name = case_name(file);
    c->file = file;
    try {
      c->compiled = std::make_unique<fz::CompiledEngine>(fz::CompiledEngine::load_file(file));
      c->compiled_exact = std::make_unique<fz::CompiledEngine>(
          fz::CompiledEngine::load_file(file, fz::CompileOptions{true}));
    } catch (const fz::LoadError& e) {
      std::fprintf(stderr, "skipping %s: %s\n", c->name.c_str(), e.what());
      continue;
    }
    c->reference.reset(fl::FllImporter().fromFile(file.string()));
    std::mt19937_64 rng(42);
    c->rows.assign(kRows, std::vector<double>(c->compiled->input_count()));
    for (auto& row : c->rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        std::uniform_real_distribution<double> u(c->compiled->input_min(i),
                                                 c->compiled->input_max(i));
        row[i] = u(rng);
      }
    }
    c->mamdani_centroid = true;
    for (const fl::OutputVariable* out : c->reference->outputVariables()) {
      c->mamdani_centroid = c->mamdani_centroid && out->getDefuzzifier() &&
                            out->getDefuzzifier()->className() == "Centroid";
    }
    // Same inputs in the same order through all three: count bit-identical outputs.
    auto ws = c->compiled->make_workspace();
    auto ws_exact = c->compiled_exact->make_workspace();
    std::vector<double> out(c->compiled->output_count());
    std::vector<double> out_exact(out.size());
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    for (const auto& row : c->rows) {
      for (std::size_t i = 0; i < row.size(); ++i)
        c->reference->getInputVariable(i)->setValue(row[i]);
      c->reference->process();
      c->compiled->process(row, out, ws);
      c->compiled_exact->process(row, out_exact, ws_exact);
      for (std::size_t o = 0; o < out.size(); ++o) {
        const double a = c->reference->getOutputVariable(o)->getValue();
        ++c->compared;
        if (same(a, out[o])) ++c->identical;
        if (same(a, out_exact[o])) ++c->identical_exact;
        const double range = c->compiled->output_max(o) - c->compiled->output_min(o);
        if (!same(a, out[o])) c->worst = std::max(c->worst, std::abs(a - out[o]) / range);
      }
    }
    c->reference->restart();
    cases.push_back(std::move(c));
  }
  return cases;
}

void bench_fuzzylite(benchmark::State& state, Case* c) {
  fl::Engine& e = *c->reference;
  const std::size_t n_in = e.numberOfInputVariables();
  const std::size_t n_out = e.numberOfOutputVariables();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& row = c->rows[k++ % kRows];
    for (std::size_t i = 0; i < n_in; ++i) e.getInputVariable(i)->setValue(row[i]);
    e.process();
    for (std::size_t o = 0; o < n_out; ++o)
      benchmark::DoNotOptimize(e.getOutputVariable(o)->getValue());
  }
}

void bench_compiled(benchmark::State& state, const fz::CompiledEngine& e, Case* c) {
  auto ws = e.make_workspace();
  std::vector<double> out(e.output_count());
  std::size_t k = 0;
  for (auto _ : state) {
    e.process(c->rows[k++ % kRows], out, ws);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
void bench_fuzzynav(benchmark::State& state, Case* c) {
  bench_compiled(state, *c->compiled, c);
}
void bench_fuzzynav_exact(benchmark::State& state, Case* c) {
  bench_compiled(state, *c->compiled_exact, c);
}

double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// Shared machines make separate timings drift apart. This alternates batches of kRows
// evaluations under fuzzylite and fuzzynav for `budget_s` of CPU time and keeps each one's
// fastest batch: both see the same conditions, and the fastest batch is the least disturbed.
struct Interleaved {
  double fuzzylite_ns = 0.0;
  double fuzzynav_ns = 0.0;
};
Interleaved interleaved(Case& c, double budget_s) {
  fl::Engine& ref = *c.reference;
  const fz::CompiledEngine& e = *c.compiled;
  auto ws = e.make_workspace();
  std::vector<double> out(e.output_count());
  double best_fl = kInfinityNs;
  double best_fz = kInfinityNs;
  const double start = thread_cpu_ns();
  double sink = 0.0;
  while (thread_cpu_ns() - start < budget_s * 1e9) {
    const double t0 = thread_cpu_ns();
    for (const auto& row : c.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) ref.getInputVariable(i)->setValue(row[i]);
      ref.process();
      sink += ref.getOutputVariable(0)->getValue();
    }
    const double t1 = thread_cpu_ns();
    for (const auto& row : c.rows) {
      e.process(row, out, ws);
      sink += out[0];
    }
    const double t2 = thread_cpu_ns();
    best_fl = std::min(best_fl, t1 - t0);
    best_fz = std::min(best_fz, t2 - t1);
  }
  benchmark::DoNotOptimize(sink);
  return {best_fl / kRows, best_fz / kRows};
}

// Console output as usual, plus the per-run times for the closing table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // CPU time per evaluation; with --benchmark_repetitions the median of the repetitions.
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type != Run::RT_Iteration && !median) continue;
      ns_[run.run_name.str()] =
          run.GetAdjustedCPUTime() * (run.time_unit == benchmark::kMicrosecond   ? 1e3
                                      : run.time_unit == benchmark::kMillisecond ? 1e6
                                                                                 : 1.0);
    }
  }
  double ns(const std::string& name) const {
    const auto it = ns_.find(name);
    return it == ns_.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  // --interleave_s=S: CPU seconds of alternating batches per engine for the table (default 0.3).
  double interleave_s = 0.3;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--interleave_s=", 0) == 0) {
      interleave_s = std::stod(arg.substr(15));
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      --i;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const auto cases = load_cases();
  for (const auto& c : cases) {
    benchmark::RegisterBenchmark(("fuzzylite/" + c->name).c_str(), bench_fuzzylite, c.get());
    benchmark::RegisterBenchmark(("fuzzynav/" + c->name).c_str(), bench_fuzzynav, c.get());
    benchmark::RegisterBenchmark(("fuzzynav_exact/" + c->name).c_str(), bench_fuzzynav_exact,
                                 c.get());
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::printf(
      "\nCPU ns per evaluation; ratio = fuzzylite / fuzzynav. fuzzynav: default engine "
      "(fused SIMD Centroid; path: fast = CompiledEngine::fast_path(), the rules grouped per "
      "output term at compile time); exact: CompileOptions::bit_exact. identical: outputs "
      "bit-identical to fuzzylite on the %zu benchmark inputs; max diff: of the output range; "
      "interleaved: fastest of alternating %zu-evaluation batches (robust on a loaded machine), "
      "the column the target is judged on (the verdict needs both ratios >= 20x).\n",
      kRows, kRows);
  std::printf("%-40s %10s %9s %7s %9s %7s %9s %9s %9s %11s %-7s %s\n", "engine", "fuzzylite",
              "fuzzynav", "ratio", "exact", "ratio", "identical", "id.exact", "max diff",
              "interleaved", "path", "Mamdani+Centroid>=20x");
  for (const auto& c : cases) {
    const double a = reporter.ns("fuzzylite/" + c->name);
    const double b = reporter.ns("fuzzynav/" + c->name);
    const double x = reporter.ns("fuzzynav_exact/" + c->name);
    if (std::isnan(a) || std::isnan(b)) continue;  // filtered out
    const Interleaved il = interleaved(*c, interleave_s);
    const double ratio = il.fuzzylite_ns / il.fuzzynav_ns;
    const bool met = ratio >= 20.0 && a / b >= 20.0;
    std::printf(
        "%-40s %10.1f %9.1f %6.1fx %9.1f %6.1fx %4zu/%-4zu %4zu/%-4zu %9.1e %10.1fx %-7s %s\n",
        c->name.c_str(), a, b, a / b, x, a / x, c->identical, c->compared, c->identical_exact,
        c->compared, c->worst, ratio, c->compiled->fast_path() ? "fast" : "general",
        c->mamdani_centroid ? (met ? "yes" : "NO") : "-");
  }
  benchmark::Shutdown();
  return 0;
}
