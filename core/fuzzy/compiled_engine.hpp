#pragma once
// A fuzzylite rule base compiled into flat arrays and evaluated without allocation.
//
// Data flow:  file (FLL/FIS/FCL) ──fuzzylite importer──▶ fl::Engine ──compile──▶ CompiledEngine
//             inputs ──process(inputs, outputs, workspace)──▶ outputs
//
// Evaluation reproduces fl::Engine::process() of fuzzylite 6.0 step by step (range locks,
// antecedents, rule weights, consequent hedges, implication, aggregation order, defuzzifier
// sampling, default / lock-previous), so outputs agree with fuzzylite to the last bits. The
// engine is immutable and can be shared between threads; all per-call state, including the
// previous output values that lock-previous needs, lives in the caller-owned Workspace.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/fuzzy/defuzzifier.hpp"
#include "core/fuzzy/hedge.hpp"
#include "core/fuzzy/load_error.hpp"
#include "core/fuzzy/norm.hpp"
#include "core/fuzzy/term.hpp"

namespace fl {
class Engine;
}

namespace fuzzynav::core::fuzzy {

class CompiledEngine;

struct CompileOptions {
  // true: every floating-point operation in fuzzylite's order; outputs are bit-identical to
  // fl::Engine::process(). false (the default): Centroid aggregates 16 samples at a time in
  // SIMD fused with the centroid sums, kept in partial sums instead of one running sum, and
  // folds Einstein norms as fractions (one division per sample, not two per fired term); same
  // samples, same formulas, results differ from fuzzylite's only in the last bits (tested to
  // 1e-9 of the output range, typically 1e-16).
  bool bit_exact = false;
};

// One fired consequent: the term of an output, its degree and its implication.
struct ActivatedTerm {
  std::uint32_t term = 0;  // global term index
  double degree = 0.0;
  TNorm implication = TNorm::kMinimum;
  bool has_implication = false;
};

// Caller-owned scratch memory and the memory between calls (previous output values).
class Workspace {
 public:
  Workspace() = default;
  // Forget previous outputs, as fl::Engine::restart() does.
  void reset() noexcept;

 private:
  friend class CompiledEngine;
  std::vector<double> input_values_;      // after lock-range
  std::vector<double> term_memberships_;  // per global term, input terms only (+ 1 scratch)
  bool nan_memberships_ = false;          // any of them NaN this call
  std::vector<double> output_values_;     // current value of each output (persists)
  std::vector<double> previous_values_;   // fl::OutputVariable::_previousValue
  std::vector<ActivatedTerm> activated_;  // per output, fixed slices
  std::vector<std::uint32_t> activated_count_;
  std::vector<double> stack_;                // antecedent evaluation
  std::vector<double> samples_;              // aggregated membership on the left grid
  std::vector<double> samples_right_;        // Bisector's right grid
  std::vector<double> samples_scratch_;      // one implication pass
  std::vector<std::uint32_t> firing_;        // rules of a block that fire, in order
  std::vector<double> rule_degrees_;         // their activation degrees
  std::vector<double> term_degree_;          // per global term, for grouped aggregation
  std::vector<std::uint32_t> touched_;       // terms with a degree this call
  std::vector<const double*> row_pointers_;  // their precomputed rows (or of the fired terms)
  std::vector<double> row_degrees_;          // and their grouped degrees
  std::vector<double> fast_degree_;          // per CompiledEngine::FastTarget, this call
};

class CompiledEngine {
 public:
  // Import (by extension: .fll, .fis, .fcl) and compile; throws LoadError "FILE:LINE: msg".
  static CompiledEngine load_file(const std::string& path, CompileOptions options = {});
  // Compile an engine already in memory; throws LoadError naming what is unsupported.
  static CompiledEngine compile(const fl::Engine& engine, CompileOptions options = {});
  bool bit_exact() const noexcept { return bit_exact_; }
  // Whether process() takes the grouped Maximum/Centroid path (see fast_ below); chosen at
  // compile time, never in bit-exact mode. For tests and benchmarks.
  bool fast_path() const noexcept { return fast_; }

  std::string_view name() const noexcept { return name_; }
  std::size_t input_count() const noexcept { return inputs_.size(); }
  std::size_t output_count() const noexcept { return outputs_.size(); }
  // Throw std::out_of_range naming the variable when there is none of that name.
  std::size_t input_index(std::string_view name) const;
  std::size_t output_index(std::string_view name) const;
  std::string_view input_name(std::size_t i) const { return inputs_.at(i).name; }
  std::string_view output_name(std::size_t i) const { return outputs_.at(i).name; }
  double input_min(std::size_t i) const noexcept { return inputs_[i].minimum; }
  double input_max(std::size_t i) const noexcept { return inputs_[i].maximum; }
  double output_min(std::size_t i) const noexcept { return outputs_[i].minimum; }
  double output_max(std::size_t i) const noexcept { return outputs_[i].maximum; }
  std::size_t rule_count() const noexcept { return rules_.size(); }
  std::size_t rule_block_count() const noexcept { return blocks_.size(); }

  // Allocates; make one per thread and reuse it for every call.
  Workspace make_workspace() const;

  // Real-time safe: no allocation, no exception, no lock. Requires inputs.size() ==
  // input_count(), outputs.size() == output_count() and a workspace of this engine; otherwise
  // every output is NaN. NaN and infinite inputs behave exactly as in fuzzylite.
  void process(std::span<const double> inputs, std::span<double> outputs,
               Workspace& ws) const noexcept;

 private:
  friend class EngineCompiler;

  struct Variable {
    std::string name;
    double minimum = 0.0;
    double maximum = 1.0;
    bool enabled = true;
    bool lock_range = false;
    std::uint32_t term_begin = 0;
    std::uint32_t term_end = 0;
  };
  struct Output : Variable {
    DefuzzifierKind defuzzifier = DefuzzifierKind::kCentroid;
    WeightedType weighted_type = WeightedType::kAutomatic;
    int resolution = 0;  // integral defuzzifiers
    bool has_aggregation = false;
    SNorm aggregation = SNorm::kMaximum;
    double default_value = 0.0;
    bool lock_previous = false;
    bool finite_range = true;       // min + max is finite; otherwise integral result is NaN
    std::uint32_t grid_begin = 0;   // row r of term t at grid_begin + (t - term_begin) * resolution
    std::uint32_t right_begin = 0;  // same for the Bisector's right-hand grid
    std::uint32_t x_begin = 0;      // sample abscissae in grid_x_
    std::uint32_t activated_begin = 0;
    std::uint32_t activated_capacity = 0;
  };
  // Support of a precomputed row: the samples [lo, hi) where membership is not exactly zero.
  struct RowInfo {
    std::uint32_t lo = 0;
    std::uint32_t hi = 0;
    bool has_nan = false;
    bool non_negative = true;
    bool unit = true;  // every sample in [0, 1]
  };
  struct Proposition {
    std::uint32_t variable = 0;
    std::uint32_t term = 0;  // global term index; unused when ends_with_any
    std::uint32_t hedge_begin = 0;
    std::uint32_t hedge_count = 0;
    bool is_output = false;  // degree read from that output's fired terms
    bool ends_with_any = false;
  };
  enum class OpCode : std::uint8_t { kProposition, kAnd, kOr };
  struct Instruction {
    OpCode op = OpCode::kProposition;
    std::uint32_t proposition = 0;
  };
  struct Conclusion {
    std::uint32_t output = 0;
    std::uint32_t term = 0;
    std::uint32_t hedge_begin = 0;
    std::uint32_t hedge_count = 0;
  };
  // Most antecedents are a left-deep chain of one operator over plain input propositions
  // ("a is x and b is y and c is z"); those fold straight over the term memberships in the
  // order fuzzylite's tree combines them. Everything else runs the postfix code.
  enum class Shape : std::uint8_t { kGeneric, kConjunction, kDisjunction };
  struct Rule {
    Shape shape = Shape::kGeneric;
    std::uint32_t load_begin = 0;  // term indices in loads_, for kConjunction / kDisjunction
    std::uint32_t load_count = 0;
    std::uint32_t code_begin = 0;  // postfix antecedent
    std::uint32_t code_count = 0;
    std::uint32_t conclusion_begin = 0;
    std::uint32_t conclusion_count = 0;
    double weight = 1.0;
    bool enabled = true;
  };
  struct RuleBlock {
    std::uint32_t rule_begin = 0;
    std::uint32_t rule_end = 0;
    TNorm conjunction = TNorm::kMinimum;
    SNorm disjunction = SNorm::kMaximum;
    TNorm implication = TNorm::kMinimum;
    bool has_implication = false;
    bool enabled = true;
    bool reads_outputs = false;  // some antecedent reads an output variable
    // Every rule is "p and q" over plain propositions, conjunction Minimum, loads contiguous.
    bool min_pairs = false;
  };

  CompiledEngine() = default;

  TermContext term_context(const Workspace& ws) const noexcept;
  void run_block(const RuleBlock& block, Workspace& ws) const noexcept;
  // weight x antecedent degree.
  double rule_activation(const Rule& rule, const RuleBlock& block, Workspace& ws) const noexcept;
  // The postfix interpreter, for rules of Shape::kGeneric.
  double antecedent(const Rule& rule, const RuleBlock& block, Workspace& ws) const noexcept;
  double proposition_degree(const Proposition& p, const Workspace& ws) const noexcept;
  double apply_hedges(std::uint32_t begin, std::uint32_t count, double x) const noexcept;
  void fire(const Rule& rule, const RuleBlock& block, double degree, Workspace& ws) const noexcept;
  void defuzzify(std::size_t o, Workspace& ws) const noexcept;
  // The fast path (see fast_): rule degrees grouped per output term, then Centroid; false,
  // with nothing changed, when a degree is infinite (the general path then runs).
  bool process_fast(std::span<double> outputs, Workspace& ws) const noexcept;
  template <std::uint32_t kArity, bool kWeighted>
  double fast_degrees(const Workspace& ws, double* degree) const noexcept;
  // fl::OutputVariable's bookkeeping around a defuzzified (or not fired) output.
  void store_output(std::size_t o, bool fired, double result, Workspace& ws) const noexcept;
  double integral(const Output& out, std::span<const ActivatedTerm> fired,
                  Workspace& ws) const noexcept;
  double weighted(const Output& out, std::span<const ActivatedTerm> fired,
                  const Workspace& ws) const noexcept;
  // Groups fired terms by term for Max-Min / Max-Product; the number of distinct terms, or -1
  // when the grouping would not be exact.
  int group(const Output& out, std::span<const ActivatedTerm> fired, bool right,
            Workspace& ws) const noexcept;
  // The grouping itself: per fired term the maximum degree into term_degree_ (NaN: none yet),
  // the distinct terms into touched_; returns their number. No degree may be NaN.
  static int group_degrees(std::span<const ActivatedTerm> fired, Workspace& ws) noexcept;
  // Centroid over grouped terms in one fused SIMD pass (CompileOptions::bit_exact false).
  double centroid_grouped(const Output& out, TNorm implication, int touched, std::uint32_t lo,
                          std::uint32_t hi, Workspace& ws) const noexcept;
  // Centroid under Maximum over Minimum / AlgebraicProduct, grouped per term; false (nothing
  // done) when NaN or the implications rule the grouping out.
  bool centroid_max(const Output& out, std::span<const ActivatedTerm> fired, Workspace& ws,
                    double& result) const noexcept;
  // Centroid over the fired terms in firing order in one fused SIMD pass, any aggregation and
  // implication but the Drastic and Nilpotent ones; false (nothing done) when a degree or a
  // row sample lies outside [0, 1] or the implications differ.
  bool centroid_fused(const Output& out, std::span<const ActivatedTerm> fired, std::uint32_t lo,
                      std::uint32_t hi, Workspace& ws, double& result) const noexcept;
  // Aggregated membership at samples [lo, hi) of the left (or right) grid into `y`.
  void aggregate(const Output& out, std::span<const ActivatedTerm> fired, bool right,
                 std::uint32_t lo, std::uint32_t hi, double* y, Workspace& ws) const noexcept;

  std::string name_;
  double eps_ = 1e-6;
  bool bit_exact_ = false;
  std::vector<Variable> inputs_;
  std::vector<Output> outputs_;
  std::vector<Term> terms_;
  std::vector<std::string> term_names_;
  std::vector<DiscretePoint> points_;
  std::vector<double> coefficients_;
  struct InputTerm {
    std::uint32_t term = 0;
    std::uint32_t input = 0;
  };
  std::vector<InputTerm> input_terms_used_;   // input terms that rules read
  std::vector<InputTerm> input_terms_other_;  // those that are no Triangle or Trapezoid
  // The Triangle and Trapezoid terms among them, in groups of four SIMD lanes: per group
  // a[4] b[4] c[4] d[4] height[4] kind[4] (1.0: trapezoid); padding lanes write to the slot
  // after the last term.
  std::vector<double> shape_params_;
  std::vector<std::uint32_t> shape_input_;
  std::vector<std::uint32_t> shape_term_;
  std::vector<Proposition> propositions_;
  std::vector<Hedge> hedges_;
  std::vector<Instruction> code_;
  std::vector<std::uint32_t> loads_;
  std::vector<Conclusion> conclusions_;
  std::vector<Rule> rules_;
  std::vector<double> rule_weight_;         // rules_[r].weight, flat for the min-pairs loop
  std::vector<std::uint8_t> rule_enabled_;  // rules_[r].enabled
  std::vector<RuleBlock> blocks_;
  std::vector<double> grid_x_;     // per integral output: its sample abscissae
  std::vector<double> grid_;       // precomputed output-term memberships
  std::vector<RowInfo> row_info_;  // per global term (output terms of integral outputs)
  std::size_t max_stack_ = 0;
  std::size_t max_resolution_ = 0;

  // The fast path, chosen at compile time (never in bit-exact mode): every output is an
  // enabled Centroid under Maximum aggregation, every enabled rule a Minimum chain of at most
  // three plain input propositions with unhedged conclusions, implications Minimum or
  // AlgebraicProduct. Maximum aggregation of those implications is exact per term
  // (max_k T(m, d_k) == T(m, max_k d_k), see group()), and max is order-free without NaN, so
  // the rules are grouped by the output term they conclude at compile time: at run time
  // each term's degree is one max-fold over its rules' degrees, with no firing list, no
  // activation records and no grouping. Same values as the general default-mode path.
  struct FastTarget {
    std::uint32_t rule_begin = 0;  // its rules' entries in fast_loads_ / fast_weight_
    std::uint32_t rule_end = 0;
    std::uint32_t row = 0;  // the term's precomputed row in grid_
    std::uint32_t lo = 0;   // and its support, from row_info_
    std::uint32_t hi = 0;
  };
  struct FastOutput {
    std::uint32_t target_begin = 0;
    std::uint32_t target_end = 0;
    std::uint32_t resolution = 0;
    std::uint32_t x_begin = 0;
    TNorm implication = TNorm::kMinimum;
    bool non_negative = true;  // every row sample of its terms (degrees here are >= macheps)
  };
  bool fast_ = false;
  std::uint32_t fast_arity_ = 0;           // loads per rule entry (short chains padded)
  bool fast_weighted_ = false;             // some rule weight is not 1
  std::vector<std::uint32_t> fast_loads_;  // term indices, fast_arity_ per rule entry
  std::vector<double> fast_weight_;        // per rule entry
  std::vector<FastTarget> fast_targets_;   // by output, then term
  std::vector<FastOutput> fast_outputs_;   // per output
};

// Inline: called per output from both the general path and the fast path (fast_path.cpp).
inline void CompiledEngine::store_output(std::size_t o, bool fired, double result,
                                         Workspace& ws) const noexcept {
  const Output& out = outputs_[o];
  double& value = ws.output_values_[o];
  double& previous = ws.previous_values_[o];
  if (is_finite(value)) previous = value;
  if (!fired) result = out.lock_previous && !std::isnan(previous) ? previous : out.default_value;
  value = out.lock_range ? fl_bound(result, out.minimum, out.maximum) : result;
}

}  // namespace fuzzynav::core::fuzzy
