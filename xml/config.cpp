// evomotion xml: the thesis's configuration file (appendix D), read into a ThesisConfig.
#include <tinyxml2.h>

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include "xml/xml.hpp"

namespace evo::xml {

using tinyxml2::XMLElement;

OperatorSet ThesisConfig::operator_set(std::vector<std::string> inputs) const {
  return make_operator_set(operators, std::move(inputs), -5.0, 5.0);
}

sim::WorldDef ThesisConfig::world(sim::WorldDef base) const {
  base.gravity = sim::Vec3{0.0, gravity, 0.0};
  return base;
}

sim::EpisodeDef ThesisConfig::episode(sim::EpisodeDef base) const {
  base.max_steps = max_steps;
  return base;
}

using detail::leaf_text;
using detail::parse_integer;
using detail::parse_real;
using detail::symbol_primitive;
using detail::upper;

namespace {

/// Largest accepted Generations, PopulationSize, MaxNodeGrowth and TournamentSize.
constexpr long long kMaxCount = 1000000;
/// Largest accepted MaxSimSteps.
constexpr long long kMaxSteps = 100000000;
/// Largest accepted |Gravity| (m/s^2).
constexpr double kMaxGravity = 1000.0;

/// One operator group of appendix D: its element names, arity and default symbols.
struct Group {
  const char* group;                  ///< e.g. "BinaryOperators"
  const char* item;                   ///< e.g. "BinaryOperator"
  int arity;                          ///< 2
  const char* arity_name;             ///< "binary"
  std::vector<std::string> defaults;  ///< interp names used when the group is missing
};

/// The three groups in file order, with the thesis's operators (4.0.4.1) as defaults.
std::vector<Group> groups() {
  return {{"BinaryOperators", "BinaryOperator", 2, "binary", {"+", "-", "*", "/"}},
          {"UnaryOperators", "UnaryOperator", 1, "unary", {"abs"}},
          {"TernaryOperators", "TernaryOperator", 3, "ternary", {"iflz"}}};
}

/// The names of `ops` as appendix D symbols, space separated, for messages.
std::string symbols(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) {
    if (!s.empty()) s += ' ';
    Op op{};
    s += find_primitive(n, &op) ? detail::primitive_symbol(op) : upper(n);
  }
  return s;
}

/// The reading of one file: where messages go.
class ConfigReader {
 public:
  /// A reader filling `cfg` for messages naming `file`.
  ConfigReader(const std::string& file, ThesisConfig& cfg) : file_(file), cfg_(cfg) {}

  /// Records a warning.
  void warn(int line, std::string message) { cfg_.warnings.push_back({file_, line, std::move(message)}); }
  /// Throws a ParseError.
  [[noreturn]] void fail(int line, const std::string& message) const { throw ParseError(file_, line, 1, message); }

  /// The children of `parent` named in `known`, in that order (nullptr when absent). A
  /// repeated known element is an error; an unknown one a warning.
  std::vector<const XMLElement*> children(const XMLElement* parent, std::initializer_list<const char*> known) {
    std::vector<const XMLElement*> found(known.size(), nullptr);
    for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
      size_t k = 0;
      for (const char* name : known) {
        if (std::string_view(name) == e->Name()) break;
        ++k;
      }
      if (k == known.size()) {
        warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <" + parent->Name() + "> ignored");
      } else if (found[k]) {
        fail(e->GetLineNum(), std::string("<") + e->Name() + "> given twice (first at line " +
                                  std::to_string(found[k]->GetLineNum()) + ")");
      } else {
        found[k] = e;
      }
    }
    return found;
  }

  /// Reads an integer element into *out if present, else warns that `deflt` is used.
  /// `where` names the missing element's context; `line` is where to report it.
  void integer(const XMLElement* e, const char* name, long long lo, long long hi, int* out, int missing_line) {
    if (!e) {
      warn(missing_line, std::string("<") + name + "> missing: using the default " + std::to_string(*out));
      return;
    }
    int line = 0;
    const std::string text = leaf_text(e, file_, &line);
    const std::string kind = lo >= 1 ? "a positive integer" : "an integer";
    long long v = 0;
    if (!parse_integer(text, &v)) fail(line, std::string(name) + ": expected " + kind + ", got '" + text + "'");
    if (v < lo || v > hi)
      fail(line, std::string(name) + ": " + text + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    *out = static_cast<int>(v);
  }

  /// Reads a real element in [lo, hi] into *out if present, else warns that the default is used.
  void real(const XMLElement* e, const char* name, double lo, double hi, double* out, int missing_line) {
    if (!e) {
      warn(missing_line, std::string("<") + name + "> missing: using the default " + format_number(*out));
      return;
    }
    int line = 0;
    const std::string text = leaf_text(e, file_, &line);
    double v = 0;
    if (!parse_real(text, &v)) fail(line, std::string(name) + ": expected a number, got '" + text + "'");
    if (v < lo || v > hi)
      fail(line, std::string(name) + ": " + text + " is out of range [" + format_number(lo) + ", " +
                     format_number(hi) + "]");
    *out = v;
  }

  /// Reads GrowthLimitType (SIZE or DEPTH, any case).
  void limit_type(const XMLElement* e, int missing_line) {
    LimitType& t = cfg_.breed.limits.type;
    if (!e) {
      warn(missing_line, std::string("<GrowthLimitType> missing: using the default ") +
                             (t == LimitType::Size ? "SIZE" : "DEPTH"));
      return;
    }
    int line = 0;
    const std::string text = leaf_text(e, file_, &line);
    const std::string u = upper(text);
    if (u == "SIZE") t = LimitType::Size;
    else if (u == "DEPTH") t = LimitType::Depth;
    else fail(line, "GrowthLimitType: expected SIZE or DEPTH, got '" + text + "'");
  }

  /// Reads GeneticVariables.
  void variables(const XMLElement* v, int root_line) {
    const int at = v ? v->GetLineNum() : root_line;
    std::vector<const XMLElement*> c(7, nullptr);
    if (v) {
      c = children(v, {"Generations", "PopulationSize", "MaxNodeGrowth", "GrowthLimitType", "TournamentSize",
                       "CrossOverRate", "MutationRate"});
    } else {
      warn(root_line, "<GeneticVariables> missing: every genetic variable takes its default");
    }
    integer(c[0], "Generations", 1, kMaxCount, &cfg_.generations, at);
    integer(c[1], "PopulationSize", 2, kMaxCount, &cfg_.population, at);
    integer(c[2], "MaxNodeGrowth", 1, kMaxCount, &cfg_.breed.limits.max, at);
    limit_type(c[3], at);
    integer(c[4], "TournamentSize", 1, kMaxCount, &cfg_.breed.tournament, at);
    real(c[5], "CrossOverRate", 0.0, 1.0, &cfg_.breed.crossover_rate, at);
    real(c[6], "MutationRate", 0.0, 1.0, &cfg_.breed.mutation_rate, at);
    if (cfg_.breed.tournament > cfg_.population)
      warn(c[4] ? c[4]->GetLineNum() : at,
           "TournamentSize " + std::to_string(cfg_.breed.tournament) + " exceeds PopulationSize " +
               std::to_string(cfg_.population) + " (tournaments draw without replacement, so each is the whole population)");
  }

  /// Reads GeneticOperators into cfg_.operators.
  void operators(const XMLElement* g, int root_line) {
    std::vector<std::string> names;
    if (!g) {
      warn(root_line, "<GeneticOperators> missing: using the default operators " + symbols(cfg_.operators));
      return;
    }
    const std::vector<Group> gs = groups();
    const std::vector<const XMLElement*> c = children(g, {gs[0].group, gs[1].group, gs[2].group});
    for (size_t k = 0; k < gs.size(); ++k) {
      const Group& grp = gs[k];
      if (!c[k]) {
        warn(g->GetLineNum(), std::string("<") + grp.group + "> missing: using the default " + grp.arity_name +
                                  " operators " + symbols(grp.defaults));
        for (const std::string& d : grp.defaults) add(names, d, g->GetLineNum());
        continue;
      }
      for (const XMLElement* e = c[k]->FirstChildElement(); e; e = e->NextSiblingElement()) {
        if (std::string_view(e->Name()) != grp.item) {
          warn(e->GetLineNum(), std::string("unknown element <") + e->Name() + "> in <" + grp.group + "> ignored");
          continue;
        }
        int line = 0;
        const std::string sym = leaf_text(e, file_, &line);
        Op op{};
        if (sym.empty()) {
          warn(line, std::string("empty <") + grp.item + "> discarded");
        } else if (!symbol_primitive(sym, &op)) {
          warn(line, "unknown operator '" + sym + "' discarded");
        } else if (primitive(op).arity != grp.arity) {
          const int a = primitive(op).arity;
          warn(line, "operator '" + sym + "' is " + (a == 1 ? "unary" : a == 2 ? "binary" : "ternary") +
                         ", not " + grp.arity_name + ": discarded");
        } else {
          add(names, primitive(op).name, line, sym);
        }
      }
    }
    if (names.empty()) fail(g->GetLineNum(), "GeneticOperators: no usable operators");
    cfg_.operators = std::move(names);
  }

  /// Appends `name` unless already present (then warns about the repeat `sym`).
  void add(std::vector<std::string>& names, const std::string& name, int line, const std::string& sym = {}) {
    for (const std::string& n : names)
      if (n == name) {
        warn(line, "operator '" + (sym.empty() ? name : sym) + "' listed twice: the repeat is ignored");
        return;
      }
    names.push_back(name);
  }

  /// Reads Physics.
  void physics(const XMLElement* p, int root_line) {
    const int at = p ? p->GetLineNum() : root_line;
    const XMLElement* gravity = p ? children(p, {"Gravity"})[0] : nullptr;
    real(gravity, "Gravity", -kMaxGravity, kMaxGravity, &cfg_.gravity, at);
  }

  /// Reads Other.
  void other(const XMLElement* o, int root_line) {
    const int at = o ? o->GetLineNum() : root_line;
    const XMLElement* steps = o ? children(o, {"MaxSimSteps"})[0] : nullptr;
    integer(steps, "MaxSimSteps", 1, kMaxSteps, &cfg_.max_steps, at);
  }

 private:
  const std::string& file_;
  ThesisConfig& cfg_;
};

}  // namespace

ThesisConfig read_thesis_config(std::string_view text, const std::string& file) {
  tinyxml2::XMLDocument doc;
  const XMLElement* root = detail::parse_document(doc, text, file, "GENETIC-CONFIG-FILE");
  ThesisConfig cfg;
  ConfigReader r(file, cfg);
  const int at = root->GetLineNum();
  const std::vector<const XMLElement*> s = r.children(root, {"GeneticVariables", "GeneticOperators", "Physics", "Other"});
  r.variables(s[0], at);
  r.operators(s[1], at);
  r.physics(s[2], at);
  r.other(s[3], at);
  return cfg;
}

ThesisConfig read_thesis_config_file(const std::string& path) { return read_thesis_config(read_file(path), path); }

}  // namespace evo::xml
