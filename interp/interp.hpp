// evomotion interp: the genome language.
//
// The contract of the interp layer. It knows nothing of physics, GL or Guile:
// genomes are flat postfix arrays over a registry of protected primitives and
// named input slots that the host supplies. Everything random takes an Rng as
// its first argument; nothing here keeps hidden state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "interp/primitive_table.hpp"

namespace evo {

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

/// An error in text the user supplied: where it is and what was expected there.
class ParseError : public std::runtime_error {
 public:
  /// Builds "FILE:LINE:COL: MESSAGE" (FILE omitted when empty; LINE/COL are 1-based).
  ParseError(std::string file, int line, int column, std::string message);
  /// The file name given to the reader, or empty.
  const std::string& file() const { return file_; }
  /// 1-based line of the offending text.
  int line() const { return line_; }
  /// 1-based column (in characters, not bytes) of the offending text.
  int column() const { return column_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// A misuse of the API (bad option, unknown name, inconsistent sizes).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// ---------------------------------------------------------------------------
// Random numbers
// ---------------------------------------------------------------------------

/// What a random stream is used for; part of the key that names a stream.
enum class Purpose : uint32_t {
  Init = 1,       ///< generation 0: creating individuals
  Breed = 2,      ///< selection and variation of one child
  Regenerate = 3, ///< fresh genomes for oversized children
  Experiment = 4, ///< anything a user or test asks for
  Tune = 5,       ///< constant tuning: the normal draws of one CMA-ES candidate (seed, iteration, candidate)
  TuneSeed = 6,   ///< constant tuning within a run: the tune seed of one generation (run seed, generation, 0)
  Island = 7,     ///< the island model: island j breeds with the seed of the stream (run seed, 0, j, Island)
  Migrate = 8,    ///< the island model: the random topology of the migration after generation g (run seed, g, 0, Migrate)
  Steady = 9,     ///< asynchronous steady state: the seed of its children's streams (run seed, 0, 0, Steady)
};

/// The one engine type: xoshiro256** seeded through SplitMix64.
/// Satisfies UniformRandomBitGenerator, but use the member draws below:
/// they are defined bit-for-bit here, unlike std:: distributions.
class Rng {
 public:
  using result_type = uint64_t;
  /// An engine seeded from a single 64-bit value.
  explicit Rng(uint64_t seed = 0);
  /// The stream named by (run seed, generation, individual index, purpose).
  /// Streams are derived, not stateful: the same key always gives the same stream.
  static Rng stream(uint64_t seed, uint64_t generation, uint64_t index, Purpose purpose);
  /// Next 64 random bits.
  uint64_t next();
  /// Same as next(), for <random> compatibility.
  uint64_t operator()() { return next(); }
  static constexpr uint64_t min() { return 0; }
  static constexpr uint64_t max() { return ~uint64_t{0}; }
  /// Uniform double in [0, 1), 53 random bits.
  double uniform();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be > 0. Unbiased (rejection).
  uint64_t below(uint64_t n);
  /// True with probability p.
  bool chance(double p);
  /// Standard normal draw (Box-Muller, deterministic).
  double normal();

 private:
  uint64_t s_[4];
};

// ---------------------------------------------------------------------------
// Primitives and operator sets
// ---------------------------------------------------------------------------

/// Every primitive the interpreter knows, one per row of EVO_PRIMITIVES
/// (interp/primitive_table.hpp), in the table's order. Semantics are in docs/interp.md.
enum class Op : uint8_t {
#define EVO_OP_ENUMERATOR(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) NAME,
  EVO_PRIMITIVES(EVO_OP_ENUMERATOR)
#undef EVO_OP_ENUMERATOR
  Count_ ///< number of primitives; not a primitive
};

/// Divisors with magnitude below this make (/ a b) return 1.
inline constexpr double kDivEpsilon = 1e-9;
/// Every intermediate and final value is clamped to [-kValueLimit, kValueLimit].
inline constexpr double kValueLimit = 1e12;

/// A registry entry: a primitive's name, arity and opcode, and its forms in the languages a
/// controller is translated to (interp/primitive_table.hpp's C and SCHEME columns).
struct Primitive {
  Op op;                    ///< opcode
  std::string name;         ///< canonical name as read and printed, e.g. "iflz"
  int arity;                ///< number of arguments, 1..3
  std::string c_form;       ///< C99 text: A, B, C the arguments, P the prefix, e.g. "P_div(A, B)"
  std::string scheme_form;  ///< Scheme expression of a, b, c, e.g. "(if (< a 0.0) b c)"
};

/// The registry of all built-in primitives, indexed by Op.
const std::vector<Primitive>& primitives();

/// Every built-in primitive's name, in registry order, space separated (for error messages).
std::string primitive_names_text();
namespace detail {
/// Every primitive's arity, indexed by Op.
inline constexpr int kArity[] = {
#define EVO_OP_ARITY(NAME, TEXT, ARITY, REF, FAST, PACKED, NONNEG, RULE, CFORM, SCHEME) ARITY,
    EVO_PRIMITIVES(EVO_OP_ARITY)
#undef EVO_OP_ARITY
};
}  // namespace detail
/// The arity of `op`, as primitive(op).arity, without the registry lookup (for per-node
/// loops); -1 for an invalid opcode (primitive(op) throws for it).
constexpr int arity_of(Op op) {
  return static_cast<size_t>(op) < static_cast<size_t>(Op::Count_) ? detail::kArity[static_cast<size_t>(op)] : -1;
}
/// The registry entry of one opcode.
const Primitive& primitive(Op op);
/// Applies a primitive to its arguments with the protected, clamped semantics.
/// `args` holds arity(op) finite values. The result is finite.
double apply(Op op, const double* args);

/// A chosen set of primitives, the input slots the host supplies, and the
/// range of ephemeral random constants.
struct OperatorSet {
  std::vector<Op> ops;              ///< primitives allowed (in generation and reading)
  std::vector<std::string> inputs;  ///< input slot names, canonical text, e.g. "time" or "(pos y root)"
  double const_min = -5.0;          ///< lower bound of ephemeral constants
  double const_max = 5.0;           ///< upper bound of ephemeral constants
  double const_share = 0.5;         ///< chance a terminal is a constant rather than an input (if inputs exist)
  /// The input slots that generation and point mutation draw, ascending; empty: every slot.
  /// Reading accepts every slot of `inputs` (a slot left out here is still a sensor), so a
  /// set can withhold an input from evolution, e.g. "time" for the thesis's terminals (4.0.4.1).
  std::vector<uint16_t> terminals;

  /// True if `op` is in the set.
  bool has(Op op) const;
  /// How many input slots generation draws: terminals.size(), or inputs.size() if empty.
  size_t drawn_count() const { return terminals.empty() ? inputs.size() : terminals.size(); }
  /// The k-th drawn input slot (k < drawn_count()).
  uint16_t drawn_slot(size_t k) const { return terminals.empty() ? static_cast<uint16_t>(k) : terminals[k]; }
  /// The input slot index of a canonical name, or -1.
  int input_index(std::string_view name) const;
};

/// The thesis's set (appendix E): + - * / abs iflz > <, constants in [-5, 5].
OperatorSet thesis_operators(std::vector<std::string> inputs = {});
/// Builds a set from primitive names. An unknown name throws UsageError listing the known ones.
OperatorSet make_operator_set(const std::vector<std::string>& names, std::vector<std::string> inputs = {},
                              double const_min = -5.0, double const_max = 5.0);
/// Looks up a primitive by name; returns false if unknown.
bool find_primitive(std::string_view name, Op* out);

// ---------------------------------------------------------------------------
// Genomes
// ---------------------------------------------------------------------------

/// What a node is.
enum class NodeKind : uint8_t {
  Const,  ///< a constant: `value`
  Input,  ///< an input slot: `slot`
  Apply,  ///< a primitive applied to the `arity(op)` subtrees before it
};

/// One node of a postfix genome. A node's subtree occupies the `length`
/// nodes ending at it: [i - length + 1, i].
struct Node {
  double value = 0.0;    ///< Const: the constant
  uint32_t length = 1;   ///< size of the subtree rooted here, this node included
  uint16_t slot = 0;     ///< Input: slot index into OperatorSet::inputs
  NodeKind kind = NodeKind::Const;
  Op op = Op::Add;       ///< Apply: the primitive

  /// Number of children (0 for terminals); throws UsageError for an invalid opcode.
  int arity() const;
  /// Structural equality; constants compare by bit pattern.
  bool operator==(const Node& o) const;
  bool operator!=(const Node& o) const { return !(*this == o); }
};

inline int Node::arity() const {
  if (kind != NodeKind::Apply) return 0;
  const int k = arity_of(op);
  return k >= 0 ? k : primitive(op).arity;  // an invalid opcode: primitive() throws
}

/// A genome: a flat postfix array of nodes. The root is the last node.
/// Invariants: non-empty, lengths consistent. S-expression text exists only
/// at the reader/printer edge.
struct Genome {
  std::vector<Node> nodes;

  /// Number of nodes.
  size_t size() const { return nodes.size(); }
  /// Depth: a single terminal has depth 1.
  int depth() const;
  /// Structural equality.
  bool operator==(const Genome& o) const { return nodes == o.nodes; }
  bool operator!=(const Genome& o) const { return !(*this == o); }
  /// Index of the first node of the subtree rooted at i.
  size_t subtree_begin(size_t i) const { return i + 1 - nodes[i].length; }
  /// Throws UsageError if lengths/arity are inconsistent or a slot is outside `ops.inputs`.
  void validate(const OperatorSet& ops) const;
};

/// A constant genome.
Genome constant_genome(double value);
/// Recomputes every node's `length` from arities (after manual edits).
void recompute_lengths(Genome& g);

/// A structural hash of a genome (stable across runs and machines).
uint64_t hash(const Genome& g);

// ---------------------------------------------------------------------------
// Reader and printer
// ---------------------------------------------------------------------------

/// Options for reading S-expression text.
struct ReadOptions {
  std::string file;        ///< file name for error messages, or empty
  int max_depth = 1000;    ///< deeper nesting is an error (kMaxGenomeDepth fits inside)
  int first_line = 1;      ///< line number of the text's first character (for embedded text)
  int first_column = 1;    ///< column of the text's first character
};

/// The deepest genome evomotion writes: a genome of this depth nests depth-1 lists, which fit
/// in a `.gp` file's (controller (dof NAME GENOME)) inside the default ReadOptions::max_depth
/// with a level to spare. write_controller_file refuses deeper genomes; breeding treats them as
/// oversized (Limits::admits), so every file a run writes reads back.
inline constexpr int kMaxGenomeDepth = 998;

/// A generic S-expression datum with its source position: the value language of genomes,
/// `.gp` files, their metadata and the definition specs (sim/spec.hpp). Its written form is
/// Scheme's for the same kinds, so Guile's `read` and `write` agree with read_data and
/// print_datum: numbers, symbols, lists, strings "..." and vectors #(...). Booleans are the
/// symbols #t and #f.
struct Datum {
  enum class Kind : uint8_t {
    List,    ///< (ITEM ...)
    Symbol,  ///< a name; #t and #f are the booleans
    Number,  ///< a finite double
    String,  ///< "TEXT" (escapes \\ \" \n \t \r)
    Vector,  ///< #(ITEM ...)
  };
  Kind kind = Kind::Symbol;
  std::string text;            ///< Symbol: the name; Number: the literal as written; String: its characters
  double number = 0.0;         ///< Number: the value (finite)
  std::vector<Datum> items;    ///< List and Vector: the elements
  int line = 0;                ///< 1-based line where the datum starts
  int column = 0;              ///< 1-based column where the datum starts

  /// A symbol.
  static Datum symbol(std::string name);
  /// #t or #f.
  static Datum boolean(bool b);
  /// A real number: text as format_number, with ".0" added to an integral value ("20.0"),
  /// so that a host that keeps exact integers apart (Scheme) reads it back as a real. Throws
  /// UsageError for a non-finite value.
  static Datum real(double v);
  /// An integer, its text every digit.
  static Datum integer(long long v);
  /// A string.
  static Datum string(std::string chars);
  /// A list of `items`.
  static Datum list(std::vector<Datum> items);
  /// A vector of `items`.
  static Datum vector(std::vector<Datum> items);

  /// True for the symbol `name`.
  bool is_symbol(std::string_view name) const { return kind == Kind::Symbol && text == name; }
  /// True for #t or #f.
  bool is_boolean() const { return is_symbol("#t") || is_symbol("#f"); }
  /// True for a Number whose literal is an integer (digits with an optional sign).
  bool is_integer_literal() const;
};

/// Reads every datum in `text` (numbers, symbols, strings, lists, vectors, `;` comments).
/// Throws ParseError on unbalanced parentheses, bad numbers, non-finite numbers, unclosed
/// strings or unknown escapes, invalid UTF-8 or nesting deeper than `opt.max_depth`. Never
/// recurses on the input's nesting.
std::vector<Datum> read_data(std::string_view text, const ReadOptions& opt = {});

/// The canonical text of a datum: items joined by single spaces, an integer literal with
/// every digit (leading zeros dropped, "-0" kept), any other number format_number's shortest
/// text, strings with \\ \" \n \t \r escaped. read_data of it gives the datum back (numbers
/// bit for bit). Iterative: never recurses on the nesting.
std::string print_datum(const Datum& d);
/// A short description of a datum's kind and text for messages ("the symbol foo", "a list").
std::string describe_datum(const Datum& d);

/// Converts one datum into a genome over `ops`. Throws ParseError (positioned
/// at the datum) on unknown operators or inputs, wrong arity, or constants
/// outside [-kValueLimit, kValueLimit].
Genome datum_to_genome(const Datum& d, const OperatorSet& ops, const std::string& file = {});

/// Reads exactly one genome from `text`. Trailing data is an error.
Genome read_genome(std::string_view text, const OperatorSet& ops, const ReadOptions& opt = {});

/// Prints a number in the canonical form: shortest text that reads back to the same double.
std::string format_number(double v);
/// Prints a genome in canonical text, e.g. "(+ (abs (pos y root)) 2.5)".
/// Iterative: never recurses on the genome's depth.
std::string print_genome(const Genome& g, const OperatorSet& ops);

// ---------------------------------------------------------------------------
// Evaluation
// ---------------------------------------------------------------------------

/// The reference evaluator: a plain recursive walk over the tree.
/// `inputs` holds one value per input slot; non-finite inputs count as 0 and
/// inputs are clamped like every value. The result is finite.
double eval_reference(const Genome& g, const double* inputs);

/// A genome compiled once into a flat program and evaluated by a tight loop.
/// Gives bit-for-bit the same results as eval_reference. A Program owns scratch
/// space: use one Program per thread.
class Program {
 public:
  Program() = default;
  /// Compiles `g`.
  explicit Program(const Genome& g) { compile(g); }
  /// Compiles `g` into this program, replacing its code and reusing its buffers, for one
  /// Program evaluating many genomes in turn: the same code as Program(g). If it throws
  /// (an inconsistent genome), the program is left empty.
  void compile(const Genome& g);
  /// Evaluates on `inputs` (one value per slot). The result is finite.
  double eval(const double* inputs) const;
  /// Evaluates on `n` rows of inputs: row r starts at `inputs + r * stride` and its value goes
  /// to `out[r]`. Bit for bit eval() of each row (the same operations on each row, in the same
  /// order), but instruction by instruction over blocks of rows, so the dispatch is paid once
  /// per instruction and block instead of once per instruction and row. A program with a lazy
  /// iflz (whose branch depends on the row) falls back to eval() per row.
  void eval_rows(const double* inputs, size_t stride, size_t n, double* out) const;
  /// Number of instructions.
  size_t size() const { return code_.size(); }

 private:
  struct Instr {
    double value;     // PushConst value
    uint32_t arg;     // PushInput slot
    uint8_t code;     // opcode (Op values, then push codes)
  };
  struct Seg {
    size_t start;   // first instruction of the subtree's code
    bool terminal;  // the segment is a single push
  };
  /// compile() without the clean-up on a throw.
  void compile_into(const Genome& g);
  /// eval_rows' work on one block of rows (interp/program_block.inc), with SSE2 (two rows an
  /// instruction) or AVX (four; interp/program_avx.cpp): false for an instruction it cannot run.
  static bool run_block_sse2(const Instr* code, size_t ncode, const double* cols, double* base, size_t mm);
  static bool run_block_avx(const Instr* code, size_t ncode, const double* cols, double* base, size_t mm);
  /// True if run_block_avx is built and the processor runs it (AVX).
  static bool avx_rows();
  std::vector<Instr> code_;
  std::vector<Seg> segs_;  // compile()'s scratch: the pending subtrees
  mutable std::vector<double> stack_;
  mutable std::vector<double> rows_;  // eval_rows' scratch: one block of rows per stack slot
  bool jumps_ = false;                // the code holds a lazy iflz's jumps
  size_t slots_ = 0;                  // input slots the code reads (the highest read + 1)
};

// ---------------------------------------------------------------------------
// Generation and limits
// ---------------------------------------------------------------------------

/// The thesis's GrowthLimitType.
enum class LimitType : uint8_t { Size, Depth };

/// What the buffer of Limits is a share of.
enum class BufferOf : uint8_t {
  Limit,    ///< of `max`: one fixed bound floor(max * (1 + buffer)) (evomotion's default)
  Current,  ///< of the current size (4.0.4.4, "a percentage based on the current size"): a
            ///< child genome may reach floor(max + buffer * S), S the size (or depth) of the
            ///< genome of the same DOF in the parent it carries, before this breeding
};

/// Size or depth limit with the thesis's buffer (4.0.4.4).
struct Limits {
  LimitType type = LimitType::Size;  ///< what is limited
  int max = 200;                     ///< MaxNodeGrowth: nodes (Size) or levels (Depth)
  double buffer = 0.10;              ///< children may exceed `max` by this share
  BufferOf buffer_of = BufferOf::Limit;  ///< what `buffer` is a share of
  /// The hard bound a child must satisfy: floor(max * (1 + buffer)) (BufferOf::Limit).
  int bound() const;
  /// The bound for a child whose parent genome measures `current` (size or depth, as `type`):
  /// bound() under BufferOf::Limit, floor(max + buffer * current) under BufferOf::Current.
  int bound(long current) const;
  /// admits(g) with bound(measure(parent)) in place of bound(): the check breeding makes.
  bool admits(const Genome& g, const Genome& parent) const;
  /// The measure the limit applies to: g's size (Size) or depth (Depth).
  long measure(const Genome& g) const;
  /// True if `g` is within bound() and, whatever the limit, no deeper than kMaxGenomeDepth
  /// (checked only where bound() exceeds it: a smaller size or depth bound implies it).
  bool admits(const Genome& g) const;
};

/// Grow method: any node may be chosen until the limit, then terminals.
/// `limit` is nodes (Size) or depth (Depth). Result never exceeds it.
Genome grow(Rng& rng, const OperatorSet& ops, LimitType type, int limit);
/// Full method: functions until the limit is reached, then terminals.
Genome full(Rng& rng, const OperatorSet& ops, LimitType type, int limit);
/// A random terminal (constant or input).
Node random_terminal(Rng& rng, const OperatorSet& ops);
/// Ramped half-and-half (Koza): individual `index` gets limit
/// min_limit + (index / 2) % (max_limit - min_limit + 1), full for even index and grow for odd,
/// so every limit of the ramp gets both methods in equal shares.
Genome ramped(Rng& rng, const OperatorSet& ops, LimitType type, int min_limit, int max_limit, size_t index);

// ---------------------------------------------------------------------------
// Variation
// ---------------------------------------------------------------------------

/// Subtree crossover: swaps a random subtree of `a` with one of `b`.
/// `internal_bias` is the chance of choosing a function node where there is one (Koza's 90%).
std::pair<Genome, Genome> crossover(Rng& rng, const Genome& a, const Genome& b, double internal_bias = 0.9);

/// How crossover chooses the cut point in each genome (BreedOptions::crossover_point).
enum class CrossoverPoint : uint8_t {
  Koza,     ///< Koza's 90/10: a function node with probability 0.9 where there is one, else a
            ///< terminal (evomotion's default)
  Uniform,  ///< any node, uniformly: thesis 3.0.3.2, "A random element is selected in each tree"
};
/// Subtree crossover with the cut points chosen by `point`: Koza is crossover(rng, a, b, 0.9)
/// exactly (the same draws); Uniform draws each cut point uniformly over the genome's nodes
/// (one draw per genome, `a` first).
std::pair<Genome, Genome> crossover(Rng& rng, const Genome& a, const Genome& b, CrossoverPoint point);
/// Point mutation of one random node: a function becomes another of the same arity,
/// a constant is perturbed (normal, sd 10% of the constant range) or redrawn, an input becomes another input.
Genome point_mutation(Rng& rng, const Genome& g, const OperatorSet& ops);
/// Subtree (branch) mutation: a random subtree is replaced by a grown one of at most
/// `max_subtree` nodes.
Genome subtree_mutation(Rng& rng, const Genome& g, const OperatorSet& ops, int max_subtree = 15);

/// What to do with a child that breaks the limits.
enum class OversizePolicy : uint8_t {
  Koza,        ///< evomotion's per-genome Koza: the oversized DOF genome is replaced by the
               ///< same DOF's genome of the parent the child carries; its other DOFs stay
  Regenerate,  ///< replace the oversized DOF genome with a fresh random genome (thesis 5.5)
  Mixed,       ///< evomotion's own: per oversized genome a coin, Regenerate with probability
               ///< `regenerate_share`, else Koza (per genome)
  KozaChild,   ///< Koza 1992 as thesis 5.5 describes it: the whole child is discarded and
               ///< replaced by a copy of the parent it carries (crossover: `first` <- a,
               ///< `second` <- b; reproduction: the copied parent), mutations included
};

/// What BreedOptions::mutation_rate is the chance of.
enum class MutationScope : uint8_t {
  Genome,  ///< each DOF genome of every bred child (crossover or reproduction) mutates with
           ///< the rate (evomotion's default)
  Child,   ///< each child of crossover mutates with the rate, one DOF genome drawn uniformly
           ///< (thesis 4.0.4.4: mutation "on the newly produced children produced via
           ///< crossover"; 5.3.2 and appendix D: rate 0.1); children of reproduction stay copies
};

// ---------------------------------------------------------------------------
// Controllers
// ---------------------------------------------------------------------------

/// One genome per named degree of freedom, in order.
struct Controller {
  std::vector<std::string> dofs;  ///< DOF names
  std::vector<Genome> genomes;    ///< one per DOF, same order
  bool operator==(const Controller& o) const { return dofs == o.dofs && genomes == o.genomes; }
  bool operator!=(const Controller& o) const { return !(*this == o); }
};

/// A structural hash of a controller (DOF names and genomes).
uint64_t hash(const Controller& c);
/// A random controller: each DOF's genome by ramped half-and-half from `rng`.
Controller random_controller(Rng& rng, const std::vector<std::string>& dofs, const OperatorSet& ops,
                             const Limits& limits, size_t index = 0);
/// As above with explicit ramp depths: each DOF's genome is fresh_genome(rng, ops, limits,
/// min_depth, max_depth, index). Throws UsageError on an empty or duplicated DOF list.
Controller random_controller(Rng& rng, const std::vector<std::string>& dofs, const OperatorSet& ops,
                             const Limits& limits, size_t index, int min_depth, int max_depth);
/// A fresh genome within limits.max (so limits.admits() holds): ramped half-and-half over
/// depths [min_depth, max_depth] (capped at limits.max for a Depth limit; under a Size limit
/// capped where a full tree could exceed 64 * limits.max nodes); if that has more than
/// limits.max nodes under a Size limit, grown within limits.max nodes instead.
/// Used for initialisation and regeneration. Throws UsageError on bad bounds.
Genome fresh_genome(Rng& rng, const OperatorSet& ops, const Limits& limits, int min_depth, int max_depth,
                    size_t index);
/// Homologous crossover (4.0.4.3): DOF d of `a` is crossed only with DOF d of `b`, by subtree
/// crossover, for every DOF. `first` is `a` carrying material from `b`, `second` the reverse.
/// Throws UsageError unless both DOF lists are equal (and match their genome counts).
std::pair<Controller, Controller> crossover(Rng& rng, const Controller& a, const Controller& b,
                                            double internal_bias = 0.9);
/// Homologous crossover of `k` of the DOF genomes (BreedOptions::crossover_dofs): with k = 0 or
/// k >= the DOF count every DOF is crossed and no DOF is drawn (with CrossoverPoint::Koza the
/// same draws and result as crossover(rng, a, b, 0.9)); otherwise k distinct DOFs are drawn
/// uniformly from `rng` first (a partial Fisher-Yates shuffle of the DOF indices: k draws), then
/// crossed in DOF order, cut points by `point`. An uncrossed DOF keeps `a`'s genome in `first`
/// and `b`'s in `second`. With `varied` (one flag per DOF), only DOFs whose flag is set are
/// drawn or crossed (k at most their count; k = 0 crosses all of them), the others copied:
/// BreedOptions::mirror. Throws UsageError as the overload above.
std::pair<Controller, Controller> crossover(Rng& rng, const Controller& a, const Controller& b, size_t k,
                                            CrossoverPoint point, const std::vector<unsigned char>* varied = nullptr);
/// Mutates each DOF genome independently with probability `rate`: subtree mutation (at most
/// `max_subtree` new nodes) with probability `subtree_share`, else point mutation. Adds the
/// number of mutated genomes to *mutations, and of subtree-mutated ones to *subtree, when given.
Controller mutate(Rng& rng, const Controller& c, const OperatorSet& ops, double rate,
                  double subtree_share = 0.5, int max_subtree = 15, size_t* mutations = nullptr,
                  size_t* subtree = nullptr);
/// The same on a controller given up by the caller: mutated in place and returned, without
/// the copy (the same draws and result as the overload above). With `varied` (one flag per
/// DOF), a DOF whose flag is clear is skipped without a draw (BreedOptions::mirror).
Controller mutate(Rng& rng, Controller&& c, const OperatorSet& ops, double rate,
                  double subtree_share = 0.5, int max_subtree = 15, size_t* mutations = nullptr,
                  size_t* subtree = nullptr, const std::vector<unsigned char>* varied = nullptr);
/// One flag per DOF: 0 for a name holding "left" whose twin (left/right exchanged) is also a DOF,
/// which BreedOptions::mirror leaves to the run loop; 1 for the others. UsageError if none.
std::vector<unsigned char> mirror_varied_dofs(const std::vector<std::string>& dofs);

// ---------------------------------------------------------------------------
// Constants (the numbers constant tuning changes: docs/tuning-constants.md)
// ---------------------------------------------------------------------------

/// The number of constant nodes over all of `c`'s genomes.
size_t constant_count(const Controller& c);
/// The value of every constant node of `c`, in the constant order: DOF by DOF in `c.dofs`'s
/// order and, within a genome, in postfix array order, which is the order the constants appear
/// in the genome's printed text, left to right.
std::vector<double> controller_constants(const Controller& c);
/// `c` with its constants replaced by `values`, in the constant order: the structure (nodes,
/// kinds, operators, slots, lengths) is unchanged. Throws UsageError unless `values` has
/// constant_count(c) entries, each finite and of magnitude at most kValueLimit (what a .gp
/// file holds), or if `c` has another number of genomes than DOFs.
Controller with_constants(const Controller& c, const std::vector<double>& values);

// ---------------------------------------------------------------------------
// Simplifier
// ---------------------------------------------------------------------------

/// What simplify() did.
struct SimplifyResult {
  Genome genome;            ///< the simplified genome (same value on every input)
  size_t removed = 0;       ///< nodes removed
  double intron_share = 0;  ///< removed / original size
};

/// Folds constant subtrees and removes identities: x*1, x+0, x-0, x/1,
/// (abs (abs x)), iflz with a constant condition, and the like. The result
/// evaluates to exactly the same value as `g` on every input.
SimplifyResult simplify(const Genome& g);

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

/// Writes `contents` to `path` without ever leaving a partial file: write to a
/// temporary name in the same directory, fsync, rename, fsync the directory.
/// Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, std::string_view contents);
/// The largest file read_file reads: 256 MiB.
inline constexpr size_t kMaxReadFileBytes = size_t{256} << 20;
/// Reads a whole regular file of at most kMaxReadFileBytes; throws std::runtime_error naming
/// the path on failure, for a missing file, a directory, a FIFO, a device (it never blocks
/// on a FIFO nor reads /dev/zero without end) or a larger file.
std::string read_file(const std::string& path);

}  // namespace evo

// Parts of this contract of their own: breeding (BreedOptions, breed, the options' table) and
// controller files (.gp: ControllerFile, read_controller_file, write_controller_file, names).
#include "interp/breed.hpp"
#include "interp/controller_file.hpp"
