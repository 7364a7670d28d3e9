// fl::Engine -> CompiledEngine: resolves every name, pointer and virtual call of the
// fuzzylite object graph into indices and enums, and samples output terms on the
// defuzzifier's grid. Anything fuzzylite 6.0 has that fuzzynav does not reproduce is refused
// here, naming it, so that evaluation never meets an unsupported case.
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/fuzzy/compiled_engine.hpp"

namespace fuzzynav::core::fuzzy {

namespace {

constexpr int kMaxResolution = 1'000'000;

[[noreturn]] void refuse(const std::string& message, const std::string& token = {},
                         const std::string& context = {}) {
  throw LoadError({}, 0, message, token, context);
}

}  // namespace

std::optional<DefuzzifierKind> defuzzifier_from_name(std::string_view class_name) noexcept {
  if (class_name == "Centroid") return DefuzzifierKind::kCentroid;
  if (class_name == "Bisector") return DefuzzifierKind::kBisector;
  if (class_name == "MeanOfMaximum") return DefuzzifierKind::kMeanOfMaximum;
  if (class_name == "SmallestOfMaximum") return DefuzzifierKind::kSmallestOfMaximum;
  if (class_name == "LargestOfMaximum") return DefuzzifierKind::kLargestOfMaximum;
  if (class_name == "WeightedAverage") return DefuzzifierKind::kWeightedAverage;
  if (class_name == "WeightedSum") return DefuzzifierKind::kWeightedSum;
  return std::nullopt;
}

std::string_view name_of(DefuzzifierKind kind) noexcept {
  switch (kind) {
    case DefuzzifierKind::kCentroid:
      return "Centroid";
    case DefuzzifierKind::kBisector:
      return "Bisector";
    case DefuzzifierKind::kMeanOfMaximum:
      return "MeanOfMaximum";
    case DefuzzifierKind::kSmallestOfMaximum:
      return "SmallestOfMaximum";
    case DefuzzifierKind::kLargestOfMaximum:
      return "LargestOfMaximum";
    case DefuzzifierKind::kWeightedAverage:
      return "WeightedAverage";
    case DefuzzifierKind::kWeightedSum:
      return "WeightedSum";
  }
  return "";
}

class EngineCompiler {
 public:
  EngineCompiler(const fl::Engine& engine, CompileOptions options)
      : engine_(engine), options_(options) {}

  CompiledEngine run() {
    e_.name_ = engine_.getName();
    e_.eps_ = fl::fuzzylite::macheps();
    e_.bit_exact_ = options_.bit_exact;
    if (engine_.numberOfOutputVariables() == 0) refuse("engine has no output variables");
    for (const fl::InputVariable* in : engine_.inputVariables()) {
      CompiledEngine::Variable v;
      variable_common(*in, v);
      e_.inputs_.push_back(std::move(v));
    }
    for (const fl::OutputVariable* out : engine_.outputVariables()) add_output(*out);
    for (const fl::RuleBlock* block : engine_.ruleBlocks()) add_block(*block);
    std::uint32_t begin = 0;
    for (auto& out : e_.outputs_) {
      out.activated_begin = begin;
      begin += out.activated_capacity;
    }
    sample_outputs();
    group_shapes();
    for (const auto& rule : e_.rules_) {
      e_.rule_weight_.push_back(rule.weight);
      e_.rule_enabled_.push_back(rule.enabled ? 1 : 0);
    }
    if (!options_.bit_exact) plan_fast();
    return std::move(e_);
  }

 private:
  void variable_common(const fl::Variable& var, CompiledEngine::Variable& v) {
    v.name = var.getName();
    v.minimum = var.getMinimum();
    v.maximum = var.getMaximum();
    v.enabled = var.isEnabled();
    v.lock_range = var.isLockValueInRange();
    v.term_begin = static_cast<std::uint32_t>(e_.terms_.size());
    for (const fl::Term* t : var.terms()) {
      e_.terms_.push_back(convert_term(*t, var.getName()));
      e_.term_names_.push_back(t->getName());
    }
    v.term_end = static_cast<std::uint32_t>(e_.terms_.size());
  }

  Term convert_term(const fl::Term& t, const std::string& variable) {
    const std::string cls = t.className();
    const auto kind = term_kind_from_name(cls);
    if (!kind) {
      refuse("term <" + t.getName() + "> of variable <" + variable + ">: " + cls +
                 " terms are not supported",
             t.getName(), cls);
    }
    Term r;
    r.kind = *kind;
    r.height = t.getHeight();
    auto& p = r.p;
    switch (*kind) {
      case TermKind::kTriangle: {
        const auto& x = dynamic_cast<const fl::Triangle&>(t);
        p = {x.getVertexA(), x.getVertexB(), x.getVertexC(), 0.0};
        break;
      }
      case TermKind::kTrapezoid: {
        const auto& x = dynamic_cast<const fl::Trapezoid&>(t);
        p = {x.getVertexA(), x.getVertexB(), x.getVertexC(), x.getVertexD()};
        break;
      }
      case TermKind::kRamp: {
        const auto& x = dynamic_cast<const fl::Ramp&>(t);
        p = {x.getStart(), x.getEnd(), 0.0, 0.0};
        break;
      }
      case TermKind::kRectangle: {
        const auto& x = dynamic_cast<const fl::Rectangle&>(t);
        p = {x.getStart(), x.getEnd(), 0.0, 0.0};
        break;
      }
      case TermKind::kDiscrete: {
        const auto& x = dynamic_cast<const fl::Discrete&>(t);
        if (x.xy().empty()) {
          refuse("Discrete term <" + t.getName() + "> of variable <" + variable + "> has no points",
                 t.getName(), cls);
        }
        r.pool_begin = static_cast<std::uint32_t>(e_.points_.size());
        r.pool_count = static_cast<std::uint32_t>(x.xy().size());
        e_.points_.insert(e_.points_.end(), x.xy().begin(), x.xy().end());
        break;
      }
      case TermKind::kConstant:
        p[0] = dynamic_cast<const fl::Constant&>(t).getValue();
        break;
      case TermKind::kLinear: {
        const auto& x = dynamic_cast<const fl::Linear&>(t);
        if (x.getEngine() != &engine_) {
          refuse("Linear term <" + t.getName() + "> of variable <" + variable +
                     "> does not refer to this engine",
                 t.getName(), cls);
        }
        r.pool_begin = static_cast<std::uint32_t>(e_.coefficients_.size());
        r.pool_count = static_cast<std::uint32_t>(x.coefficients().size());
        e_.coefficients_.insert(e_.coefficients_.end(), x.coefficients().begin(),
                                x.coefficients().end());
        break;
      }
      case TermKind::kSigmoid: {
        const auto& x = dynamic_cast<const fl::Sigmoid&>(t);
        p = {x.getInflection(), x.getSlope(), 0.0, 0.0};
        break;
      }
      case TermKind::kSigmoidProduct: {
        const auto& x = dynamic_cast<const fl::SigmoidProduct&>(t);
        p = {x.getLeft(), x.getRising(), x.getFalling(), x.getRight()};
        break;
      }
      case TermKind::kSigmoidDifference: {
        const auto& x = dynamic_cast<const fl::SigmoidDifference&>(t);
        p = {x.getLeft(), x.getRising(), x.getFalling(), x.getRight()};
        break;
      }
      case TermKind::kConcave: {
        const auto& x = dynamic_cast<const fl::Concave&>(t);
        p = {x.getInflection(), x.getEnd(), 0.0, 0.0};
        break;
      }
      case TermKind::kGaussian: {
        const auto& x = dynamic_cast<const fl::Gaussian&>(t);
        p = {x.getMean(), x.getStandardDeviation(), 0.0, 0.0};
        break;
      }
      case TermKind::kGaussianProduct: {
        const auto& x = dynamic_cast<const fl::GaussianProduct&>(t);
        p = {x.getMeanA(), x.getStandardDeviationA(), x.getMeanB(), x.getStandardDeviationB()};
        break;
      }
      case TermKind::kCosine: {
        const auto& x = dynamic_cast<const fl::Cosine&>(t);
        p = {x.getCenter(), x.getWidth(), 0.0, 0.0};
        break;
      }
      case TermKind::kSShape: {
        const auto& x = dynamic_cast<const fl::SShape&>(t);
        p = {x.getStart(), x.getEnd(), 0.0, 0.0};
        break;
      }
      case TermKind::kZShape: {
        const auto& x = dynamic_cast<const fl::ZShape&>(t);
        p = {x.getStart(), x.getEnd(), 0.0, 0.0};
        break;
      }
      case TermKind::kPiShape: {
        const auto& x = dynamic_cast<const fl::PiShape&>(t);
        p = {x.getBottomLeft(), x.getTopLeft(), x.getTopRight(), x.getBottomRight()};
        break;
      }
      case TermKind::kBell: {
        const auto& x = dynamic_cast<const fl::Bell&>(t);
        p = {x.getCenter(), x.getWidth(), x.getSlope(), 0.0};
        break;
      }
      case TermKind::kSpike: {
        const auto& x = dynamic_cast<const fl::Spike&>(t);
        p = {x.getCenter(), x.getWidth(), 0.0, 0.0};
        break;
      }
      case TermKind::kBinary: {
        const auto& x = dynamic_cast<const fl::Binary&>(t);
        p = {x.getStart(), x.getDirection(), 0.0, 0.0};
        break;
      }
    }
    return r;
  }

  void add_output(const fl::OutputVariable& var) {
    CompiledEngine::Output o;
    variable_common(var, o);
    const std::string& name = var.getName();
    o.default_value = var.getDefaultValue();
    o.lock_previous = var.isLockPreviousValue();
    const fl::Defuzzifier* d = var.getDefuzzifier();
    if (d == nullptr) refuse("output variable <" + name + "> has no defuzzifier", name);
    const auto kind = defuzzifier_from_name(d->className());
    if (!kind) {
      refuse("output variable <" + name + ">: defuzzifier " + d->className() + " is not supported",
             d->className());
    }
    o.defuzzifier = *kind;
    if (const auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(d)) {
      o.resolution = integral->getResolution();
      if (o.resolution > kMaxResolution) {
        refuse("output variable <" + name + ">: resolution " + std::to_string(o.resolution) +
                   " exceeds " + std::to_string(kMaxResolution),
               d->className());
      }
    } else if (const auto* w = dynamic_cast<const fl::WeightedDefuzzifier*>(d)) {
      switch (w->getType()) {
        case fl::WeightedDefuzzifier::Automatic:
          o.weighted_type = WeightedType::kAutomatic;
          break;
        case fl::WeightedDefuzzifier::TakagiSugeno:
          o.weighted_type = WeightedType::kTakagiSugeno;
          break;
        case fl::WeightedDefuzzifier::Tsukamoto:
          o.weighted_type = WeightedType::kTsukamoto;
          break;
      }
    }
    if (const fl::SNorm* agg = var.getAggregation()) {
      const auto s = snorm_from_name(agg->className());
      if (!s) {
        refuse(
            "output variable <" + name + ">: aggregation " + agg->className() + " is not supported",
            agg->className());
      }
      o.has_aggregation = true;
      o.aggregation = *s;
    } else if (is_integral(o.defuzzifier)) {
      refuse("output variable <" + name + ">: defuzzifier " + d->className() +
                 " needs an aggregation operator",
             name);
    }
    if (is_integral(o.defuzzifier)) {
      for (const fl::Term* t : var.terms()) {
        if (t->className() == "Linear") {
          refuse("term <" + t->getName() + "> of output variable <" + name +
                     ">: Linear terms need a weighted defuzzifier",
                 t->getName(), "Linear");
        }
      }
    }
    e_.outputs_.push_back(std::move(o));
  }

  std::uint32_t input_of(const fl::Variable* v, bool& is_output) const {
    const auto& ins = engine_.inputVariables();
    for (std::size_t i = 0; i < ins.size(); ++i) {
      if (ins[i] == v) {
        is_output = false;
        return static_cast<std::uint32_t>(i);
      }
    }
    const auto& outs = engine_.outputVariables();
    for (std::size_t i = 0; i < outs.size(); ++i) {
      if (outs[i] == v) {
        is_output = true;
        return static_cast<std::uint32_t>(i);
      }
    }
    refuse("rule refers to variable <" + v->getName() + "> of another engine", v->getName());
  }

  std::uint32_t term_of(const CompiledEngine::Variable& v, const fl::Variable& var,
                        const fl::Term* term) const {
    for (std::size_t i = 0; i < var.terms().size(); ++i) {
      if (var.terms()[i] == term) return v.term_begin + static_cast<std::uint32_t>(i);
    }
    refuse("rule refers to a term that variable <" + var.getName() + "> does not have",
           var.getName());
  }

  std::uint32_t add_hedges(const std::vector<fl::Hedge*>& hedges, const std::string& rule) {
    const auto begin = static_cast<std::uint32_t>(e_.hedges_.size());
    for (const fl::Hedge* h : hedges) {
      const auto hedge = hedge_from_name(h->name());
      if (!hedge) refuse("hedge <" + h->name() + "> is not supported", rule);
      e_.hedges_.push_back(*hedge);
    }
    return begin;
  }

  // Antecedent tree -> postfix code; returns the stack depth it needs.
  std::size_t emit(const fl::Expression* node, const fl::RuleBlock& block, const std::string& rule,
                   std::size_t depth) {
    if (node == nullptr) refuse("rule has an empty antecedent", rule);
    if (node->type() == fl::Expression::Proposition) {
      const auto* prop = static_cast<const fl::Proposition*>(node);
      CompiledEngine::Proposition p;
      p.variable = input_of(prop->variable, p.is_output);
      p.hedge_count = static_cast<std::uint32_t>(prop->hedges.size());
      p.hedge_begin = add_hedges(prop->hedges, rule);
      p.ends_with_any = !prop->hedges.empty() && prop->hedges.back()->name() == "any";
      if (!p.ends_with_any) {
        if (prop->term == nullptr) refuse("rule has a proposition without a term", rule);
        if (p.is_output) {
          p.term = term_of(e_.outputs_[p.variable], *prop->variable, prop->term);
        } else {
          p.term = term_of(e_.inputs_[p.variable], *prop->variable, prop->term);
          const bool known = std::any_of(e_.input_terms_used_.begin(), e_.input_terms_used_.end(),
                                         [&](const auto& u) { return u.term == p.term; });
          if (!known) e_.input_terms_used_.push_back({p.term, p.variable});
        }
      }
      e_.code_.push_back({CompiledEngine::OpCode::kProposition,
                          static_cast<std::uint32_t>(e_.propositions_.size())});
      e_.propositions_.push_back(p);
      return depth + 1;
    }
    const auto* op = static_cast<const fl::Operator*>(node);
    const bool is_and = op->name == fl::Rule::andKeyword();
    if (!is_and && op->name != fl::Rule::orKeyword()) {
      refuse("operator <" + op->name + "> is not supported", rule);
    }
    if (is_and && block.getConjunction() == nullptr) {
      refuse("rule block <" + block.getName() + "> has no conjunction for rule: " + rule, rule);
    }
    if (!is_and && block.getDisjunction() == nullptr) {
      refuse("rule block <" + block.getName() + "> has no disjunction for rule: " + rule, rule);
    }
    const std::size_t left = emit(op->left, block, rule, depth);
    const std::size_t right = emit(op->right, block, rule, depth + 1);
    e_.code_.push_back({is_and ? CompiledEngine::OpCode::kAnd : CompiledEngine::OpCode::kOr, 0});
    return std::max(left, right);
  }

  template <typename Norm, typename Lookup>
  Norm norm_or_refuse(const Norm fallback, const fl::Norm* norm, Lookup lookup, bool& present,
                      const char* what, const fl::RuleBlock& block) {
    present = norm != nullptr;
    if (!present) return fallback;
    const auto n = lookup(norm->className());
    if (!n) {
      refuse("rule block <" + block.getName() + ">: " + what + " " + norm->className() +
                 " is not supported",
             norm->className());
    }
    return *n;
  }

  void add_block(const fl::RuleBlock& block) {
    CompiledEngine::RuleBlock b;
    b.enabled = block.isEnabled();
    if (const fl::Activation* a = block.getActivation(); a && a->className() != "General") {
      refuse("rule block <" + block.getName() + ">: activation " + a->className() +
                 " is not supported (only General)",
             a->className());
    }
    bool present = false;
    b.conjunction = norm_or_refuse(TNorm::kMinimum, block.getConjunction(), tnorm_from_name,
                                   present, "conjunction", block);
    b.disjunction = norm_or_refuse(SNorm::kMaximum, block.getDisjunction(), snorm_from_name,
                                   present, "disjunction", block);
    b.implication = norm_or_refuse(TNorm::kMinimum, block.getImplication(), tnorm_from_name,
                                   b.has_implication, "implication", block);
    b.rule_begin = static_cast<std::uint32_t>(e_.rules_.size());
    for (const fl::Rule* rule : block.rules()) add_rule(*rule, block, b);
    b.rule_end = static_cast<std::uint32_t>(e_.rules_.size());
    b.min_pairs = b.conjunction == TNorm::kMinimum && block.getConjunction() != nullptr;
    block_min_conjunction_.push_back(b.min_pairs);
    for (std::uint32_t r = b.rule_begin; r < b.rule_end; ++r) {
      const auto& rule = e_.rules_[r];
      const auto& first = e_.rules_[b.rule_begin];
      b.min_pairs = b.min_pairs && rule.shape == CompiledEngine::Shape::kConjunction &&
                    rule.load_count == 2 &&
                    rule.load_begin == first.load_begin + 2 * (r - b.rule_begin);
      for (std::uint32_t k = rule.code_begin; k < rule.code_begin + rule.code_count; ++k) {
        const auto& ins = e_.code_[k];
        if (ins.op == CompiledEngine::OpCode::kProposition &&
            e_.propositions_[ins.proposition].is_output) {
          b.reads_outputs = true;
        }
      }
    }
    e_.blocks_.push_back(b);
  }

  void add_rule(const fl::Rule& rule, const fl::RuleBlock& block,
                const CompiledEngine::RuleBlock& b) {
    const std::string text = rule.getText();
    if (!rule.isLoaded()) {
      // The importers log and keep rules that fail to parse; parse again to say why.
      fl::Rule probe(text);
      try {
        probe.load(&engine_);
      } catch (const std::exception& ex) {
        std::string what = ex.what();
        what = what.substr(0, what.find("\n{"));
        refuse(what, text);
      }
      refuse("rule could not be loaded: " + text, text);
    }
    CompiledEngine::Rule r;
    r.weight = rule.getWeight();
    r.enabled = rule.isEnabled();
    r.code_begin = static_cast<std::uint32_t>(e_.code_.size());
    e_.max_stack_ =
        std::max(e_.max_stack_, emit(rule.getAntecedent()->getExpression(), block, text, 0));
    r.code_count = static_cast<std::uint32_t>(e_.code_.size()) - r.code_begin;
    classify(r);
    r.conclusion_begin = static_cast<std::uint32_t>(e_.conclusions_.size());
    for (const fl::Proposition* prop : rule.getConsequent()->conclusions()) {
      CompiledEngine::Conclusion c;
      bool is_output = false;
      c.output = input_of(prop->variable, is_output);
      if (!is_output)
        refuse("consequent names input variable <" + prop->variable->getName() + ">", text);
      if (prop->term == nullptr) refuse("consequent without a term", text);
      auto& out = e_.outputs_[c.output];
      c.term = term_of(out, *prop->variable, prop->term);
      c.hedge_count = static_cast<std::uint32_t>(prop->hedges.size());
      c.hedge_begin = add_hedges(prop->hedges, text);
      if (is_integral(out.defuzzifier) && !b.has_implication) {
        refuse(
            "rule block <" + block.getName() + "> has no implication for output <" + out.name + ">",
            text);
      }
      ++out.activated_capacity;
      e_.conclusions_.push_back(c);
    }
    r.conclusion_count = static_cast<std::uint32_t>(e_.conclusions_.size()) - r.conclusion_begin;
    e_.rules_.push_back(r);
  }

  // A rule whose postfix code is "p p op p op ..." with one operator and plain propositions
  // (enabled input, no hedge) is a left fold over their memberships.
  void classify(CompiledEngine::Rule& r) {
    const auto* code = e_.code_.data() + r.code_begin;
    const std::uint32_t n = r.code_count;
    auto plain = [&](const CompiledEngine::Instruction& ins) {
      if (ins.op != CompiledEngine::OpCode::kProposition) return false;
      const auto& p = e_.propositions_[ins.proposition];
      return !p.is_output && !p.ends_with_any && p.hedge_count == 0 &&
             e_.inputs_[p.variable].enabled;
    };
    if (n == 0 || n % 2 == 0 || !plain(code[0])) return;
    const CompiledEngine::OpCode op = n > 1 ? code[2].op : CompiledEngine::OpCode::kAnd;
    if (op == CompiledEngine::OpCode::kProposition) return;
    for (std::uint32_t k = 1; k < n; k += 2) {
      if (!plain(code[k]) || code[k + 1].op != op) return;
    }
    r.shape = op == CompiledEngine::OpCode::kAnd ? CompiledEngine::Shape::kConjunction
                                                 : CompiledEngine::Shape::kDisjunction;
    r.load_begin = static_cast<std::uint32_t>(e_.loads_.size());
    e_.loads_.push_back(e_.propositions_[code[0].proposition].term);
    for (std::uint32_t k = 1; k < n; k += 2) {
      e_.loads_.push_back(e_.propositions_[code[k].proposition].term);
    }
    r.load_count = static_cast<std::uint32_t>(e_.loads_.size()) - r.load_begin;
  }

  // Triangle and Trapezoid input terms into SIMD groups of four terms of one kind
  // (CompiledEngine::process), so that each group computes one shape's formula only.
  void group_shapes() {
    std::vector<CompiledEngine::InputTerm> triangles;
    std::vector<CompiledEngine::InputTerm> trapezoids;
    for (const auto& used : e_.input_terms_used_) {
      const TermKind kind = e_.terms_[used.term].kind;
      if (kind == TermKind::kTriangle) {
        triangles.push_back(used);
      } else if (kind == TermKind::kTrapezoid) {
        trapezoids.push_back(used);
      } else {
        e_.input_terms_other_.push_back(used);
      }
    }
    add_shape_groups(triangles, 0.0);
    add_shape_groups(trapezoids, 1.0);
  }

  void add_shape_groups(const std::vector<CompiledEngine::InputTerm>& shapes, double kind) {
    const auto padding = static_cast<std::uint32_t>(e_.terms_.size());
    for (std::size_t g = 0; g < shapes.size(); g += 4) {
      double lane[6][4] = {{0, 0, 0, 0}, {1, 1, 1, 1}, {2, 2, 2, 2},
                           {3, 3, 3, 3}, {1, 1, 1, 1}, {kind, kind, kind, kind}};
      for (std::size_t l = 0; l < 4; ++l) {
        if (g + l >= shapes.size()) {
          e_.shape_input_.push_back(0);
          e_.shape_term_.push_back(padding);
          continue;
        }
        const Term& t = e_.terms_[shapes[g + l].term];
        const bool trapezoid = t.kind == TermKind::kTrapezoid;
        lane[0][l] = t.p[0];
        lane[1][l] = t.p[1];
        lane[2][l] = t.p[2];
        lane[3][l] = trapezoid ? t.p[3] : t.p[2];
        lane[4][l] = t.height;
        lane[5][l] = trapezoid ? 1.0 : 0.0;
        e_.shape_input_.push_back(shapes[g + l].input);
        e_.shape_term_.push_back(shapes[g + l].term);
      }
      for (const auto& row : lane) e_.shape_params_.insert(e_.shape_params_.end(), row, row + 4);
    }
  }

  // CompiledEngine::fast_: whether the engine qualifies, and its rules grouped per output
  // term (disabled rules and blocks never fire and are left out).
  void plan_fast() {
    std::vector<std::uint8_t> has_implication(e_.outputs_.size(), 0);
    std::vector<TNorm> implication(e_.outputs_.size(), TNorm::kMinimum);
    std::uint32_t arity = 1;
    for (std::size_t bi = 0; bi < e_.blocks_.size(); ++bi) {
      const auto& b = e_.blocks_[bi];
      if (!b.enabled) continue;
      if (b.reads_outputs || !b.has_implication) return;
      if (b.implication != TNorm::kMinimum && b.implication != TNorm::kAlgebraicProduct) return;
      for (std::uint32_t r = b.rule_begin; r < b.rule_end; ++r) {
        const auto& rule = e_.rules_[r];
        if (!rule.enabled) continue;
        const bool single = rule.shape != CompiledEngine::Shape::kGeneric && rule.load_count == 1;
        const bool chain = rule.shape == CompiledEngine::Shape::kConjunction &&
                           block_min_conjunction_[bi] && rule.load_count <= 3;
        if (!single && !chain) return;
        arity = std::max(arity, rule.load_count);
        for (std::uint32_t c = rule.conclusion_begin;
             c < rule.conclusion_begin + rule.conclusion_count; ++c) {
          const auto& conclusion = e_.conclusions_[c];
          if (conclusion.hedge_count != 0) return;
          if (has_implication[conclusion.output] &&
              implication[conclusion.output] != b.implication) {
            return;
          }
          has_implication[conclusion.output] = 1;
          implication[conclusion.output] = b.implication;
        }
      }
    }
    for (std::size_t o = 0; o < e_.outputs_.size(); ++o) {
      const auto& out = e_.outputs_[o];
      if (!out.enabled || out.defuzzifier != DefuzzifierKind::kCentroid || !out.has_aggregation ||
          out.aggregation != SNorm::kMaximum || !out.finite_range) {
        return;
      }
      for (std::uint32_t t = out.term_begin; t < out.term_end; ++t) {
        const auto& info = e_.row_info_[t];
        if (info.has_nan) return;
        if (implication[o] == TNorm::kAlgebraicProduct && !info.non_negative) return;
      }
    }
    e_.fast_arity_ = arity;
    for (std::size_t o = 0; o < e_.outputs_.size(); ++o) {
      const auto& out = e_.outputs_[o];
      CompiledEngine::FastOutput fo;
      fo.implication = implication[o];
      fo.resolution = static_cast<std::uint32_t>(std::max(0, out.resolution));
      fo.x_begin = out.x_begin;
      fo.target_begin = static_cast<std::uint32_t>(e_.fast_targets_.size());
      for (std::uint32_t t = out.term_begin; t < out.term_end; ++t) {
        CompiledEngine::FastTarget target;
        target.row = out.grid_begin +
                     (t - out.term_begin) * static_cast<std::uint32_t>(std::max(0, out.resolution));
        fo.non_negative = fo.non_negative && e_.row_info_[t].non_negative;
        target.lo = e_.row_info_[t].lo;
        target.hi = e_.row_info_[t].hi;
        target.rule_begin = static_cast<std::uint32_t>(e_.fast_weight_.size());
        for (const auto& b : e_.blocks_) {
          if (!b.enabled) continue;
          for (std::uint32_t r = b.rule_begin; r < b.rule_end; ++r) {
            const auto& rule = e_.rules_[r];
            if (!rule.enabled) continue;
            for (std::uint32_t c = rule.conclusion_begin;
                 c < rule.conclusion_begin + rule.conclusion_count; ++c) {
              if (e_.conclusions_[c].output != o || e_.conclusions_[c].term != t) continue;
              // Short chains repeat their first load: min(a, a) == a.
              for (std::uint32_t k = 0; k < arity; ++k) {
                const std::uint32_t at = k < rule.load_count ? k : 0;
                e_.fast_loads_.push_back(e_.loads_[rule.load_begin + at]);
              }
              e_.fast_weight_.push_back(rule.weight);
              e_.fast_weighted_ = e_.fast_weighted_ || rule.weight != 1.0;
            }
          }
        }
        target.rule_end = static_cast<std::uint32_t>(e_.fast_weight_.size());
        // A term no rule concludes can never fire.
        if (target.rule_end > target.rule_begin) e_.fast_targets_.push_back(target);
      }
      fo.target_end = static_cast<std::uint32_t>(e_.fast_targets_.size());
      e_.fast_outputs_.push_back(fo);
    }
    e_.fast_ = true;
  }

  // Every output term of an integral output, sampled where fuzzylite's defuzzifier samples.
  void sample_outputs() {
    e_.row_info_.assign(e_.terms_.size(), CompiledEngine::RowInfo{});
    const TermContext ctx{e_.points_, e_.coefficients_, {}, e_.eps_};
    for (auto& out : e_.outputs_) {
      if (!is_integral(out.defuzzifier)) continue;
      out.finite_range = is_finite(out.minimum + out.maximum);
      const int resolution = std::max(0, out.resolution);
      if (!out.finite_range) continue;
      e_.max_resolution_ = std::max(e_.max_resolution_, static_cast<std::size_t>(resolution));
      const double minimum = out.minimum;
      const double maximum = out.maximum;
      const double dx = (maximum - minimum) / out.resolution;
      out.x_begin = static_cast<std::uint32_t>(e_.grid_x_.size());
      for (int i = 0; i < resolution; ++i) e_.grid_x_.push_back(minimum + (i + 0.5) * dx);
      out.grid_begin = static_cast<std::uint32_t>(e_.grid_.size());
      for (std::uint32_t t = out.term_begin; t < out.term_end; ++t) {
        auto& info = e_.row_info_[t];
        info.lo = static_cast<std::uint32_t>(resolution);
        info.hi = 0;
        for (int i = 0; i < resolution; ++i) {
          const double m = membership(e_.terms_[t], e_.grid_x_[out.x_begin + i], ctx);
          e_.grid_.push_back(m);
          if (std::isnan(m)) info.has_nan = true;
          if (m < 0.0) info.non_negative = false;
          if (!(m >= 0.0 && m <= 1.0)) info.unit = false;
          if (m != 0.0) {  // NaN counts as support
            info.lo = std::min(info.lo, static_cast<std::uint32_t>(i));
            info.hi = static_cast<std::uint32_t>(i) + 1;
          }
        }
        if (info.lo > info.hi) info.lo = info.hi;
      }
      out.right_begin = static_cast<std::uint32_t>(e_.grid_.size());
      if (out.defuzzifier == DefuzzifierKind::kBisector) {
        for (std::uint32_t t = out.term_begin; t < out.term_end; ++t) {
          for (int j = 0; j < resolution; ++j) {
            e_.grid_.push_back(membership(e_.terms_[t], maximum - (j + 0.5) * dx, ctx));
          }
        }
      }
    }
  }

  const fl::Engine& engine_;
  CompileOptions options_;
  CompiledEngine e_;
  std::vector<std::uint8_t> block_min_conjunction_;  // per block: Minimum conjunction given
};

CompiledEngine CompiledEngine::compile(const fl::Engine& engine, CompileOptions options) {
  return EngineCompiler(engine, options).run();
}

}  // namespace fuzzynav::core::fuzzy
