// evomotion interp: breeding, a part of the interp contract (interp/interp.hpp includes it
// at its end, and it includes interp/interp.hpp): selection, BreedOptions and their table,
// breed() (interp/breed.cpp, interp/breed_spec.cpp).
#pragma once

#include "interp/interp.hpp"

namespace evo {

// ---------------------------------------------------------------------------
// Breeding
// ---------------------------------------------------------------------------

/// How parents are chosen.
enum class Selection : uint8_t { Tournament, Roulette };

/// Where the island model's migrants go (BreedOptions::topology): island j receives from
/// island j - 1 (ring), from its predecessor on a ring in an order drawn anew at each migration
/// (random), or the best of all the other islands together (full). See docs/evolution.md.
enum class Topology : uint8_t { Ring, Random, Full };

/// In which order the children of an asynchronous steady-state run (BreedOptions::steady_state)
/// enter the population: as their evaluations return (any: the order depends on the machine and
/// is recorded, so that the run can be replayed), or in the order they were bred (in-order: a
/// fixed order, the same on any machine). See docs/evolution.md, "Asynchronous steady state".
enum class Arrival : uint8_t { Any, InOrder };

/// Settings of one breeding step. Defaults follow the thesis (5.3.2).
struct BreedOptions {
  Selection selection = Selection::Tournament;
  int tournament = 10;              ///< tournament size
  double crossover_rate = 0.9;      ///< chance a child comes from crossover (else reproduction)
  int crossover_dofs = 0;           ///< DOF genomes crossed per crossover: 0 every DOF, else k in [1, DOFs], drawn
  CrossoverPoint crossover_point = CrossoverPoint::Koza;  ///< how each crossed genome's cut point is chosen
  double mutation_rate = 0.1;       ///< chance of mutation, per child DOF genome or per child (mutation_scope)
  MutationScope mutation_scope = MutationScope::Genome; ///< what mutation_rate applies to
  double subtree_mutation_share = 0.5; ///< share of mutations that are subtree (else point)
  int elitism = 1;                  ///< best individuals copied unchanged
  Limits limits;                    ///< size/depth limit with buffer
  OversizePolicy oversize = OversizePolicy::Mixed;
  double regenerate_share = 0.5;    ///< Mixed: share handled by Regenerate
  int init_min = 2;                 ///< Regenerate: ramp bounds for fresh genomes (depth)
  int init_max = 6;
  int islands = 1;                  ///< the island model: the population is this many equal islands, bred apart
  int migrants = 5;                 ///< islands > 1: the best individuals each island receives at a migration
  int migration_every = 5;          ///< islands > 1: a migration before breeding from generation g when g + 1 is a multiple
  Topology topology = Topology::Ring; ///< islands > 1: which islands an island's migrants come from
  /// Left-right mirror symmetry (docs/evolution.md, "Mirror symmetry"): the DOFs that
  /// mirror_varied_dofs flags 0 (a "left" name with a "right" twin) are neither crossed nor
  /// mutated, but copied from the first parent; the run loop then rewrites each as its twin's
  /// mirror image ((evomotion mirror)).
  bool mirror = false;
  bool steady_state = false;        ///< asynchronous steady state: one child bred per returning evaluation (evolve's loop)
  int in_flight = 0;                ///< steady_state: evaluations kept in flight (0: evolve takes the evaluator's slots)
  Arrival arrival = Arrival::Any;   ///< steady_state: the order children enter the population
};

/// Throws UsageError naming the option unless every field of `o` is in its range (tournament
/// and elitism in [0, 2^20] (tournament >= 1), rates and shares in [0, 1], limits.max in
/// [1, 2^20] and at most kMaxGenomeDepth for a depth limit, limits.buffer finite and >= 0,
/// 1 <= init_min <= init_max <= 100): the one validation of breeding options, which
/// apply_breed_option and breed() call.
void validate(const BreedOptions& o);

/// How a child of breed() was made.
enum class BreedOp : uint8_t {
  Elite,         ///< copied unchanged: one of the best
  Reproduction,  ///< a copy of a selected parent (then possibly mutated)
  Crossover,     ///< homologous crossover of two selected parents (then possibly mutated)
};

/// One row of an enum's name table: a value and the symbol hosts and files spell it with.
/// Each enum named outside C++ has one such table (as MuJoCo's mj*STRING arrays).
template <class E>
struct EnumName {
  E value;           ///< the enum value
  const char* name;  ///< its symbol
};

/// The names of the breeding enums.
inline constexpr EnumName<LimitType> kLimitTypeNames[] = {{LimitType::Size, "size"}, {LimitType::Depth, "depth"}};
inline constexpr EnumName<Selection> kSelectionNames[] = {{Selection::Tournament, "tournament"},
                                                          {Selection::Roulette, "roulette"}};
inline constexpr EnumName<OversizePolicy> kOversizeNames[] = {{OversizePolicy::Koza, "koza"},
                                                              {OversizePolicy::Regenerate, "regenerate"},
                                                              {OversizePolicy::Mixed, "mixed"},
                                                              {OversizePolicy::KozaChild, "koza-child"}};
inline constexpr EnumName<MutationScope> kMutationScopeNames[] = {{MutationScope::Genome, "genome"},
                                                                  {MutationScope::Child, "child"}};
inline constexpr EnumName<BufferOf> kBufferOfNames[] = {{BufferOf::Limit, "limit"}, {BufferOf::Current, "current"}};
inline constexpr EnumName<CrossoverPoint> kCrossoverPointNames[] = {{CrossoverPoint::Koza, "koza"},
                                                                    {CrossoverPoint::Uniform, "uniform"}};
inline constexpr EnumName<Topology> kTopologyNames[] = {
    {Topology::Ring, "ring"}, {Topology::Random, "random"}, {Topology::Full, "full"}};
inline constexpr EnumName<Arrival> kArrivalNames[] = {{Arrival::Any, "any"}, {Arrival::InOrder, "in-order"}};
inline constexpr EnumName<BreedOp> kBreedOpNames[] = {
    {BreedOp::Elite, "elite"}, {BreedOp::Reproduction, "reproduction"}, {BreedOp::Crossover, "crossover"}};

/// One breeding option: a row of the options table (interp/breed_spec.cpp), the one place an
/// option is defined. Its key is the symbol of an options alist and the keyword of the Scheme
/// side's evolve; its datum is what a run's settings and checkpoints record.
struct BreedOption {
  /// Whether the option is an evolve keyword and when a run's settings record it.
  enum class Recorded {
    Always,       ///< an evolve keyword, always recorded
    WhenChanged,  ///< an evolve keyword added since runs were first recorded: recorded when not its default,
                  ///< so that older settings and checkpoints read as before
    WithIslands,  ///< an evolve keyword of the island model: recorded for a run of more than one island
    Never,        ///< not an evolve keyword: set only through options alists
  };
  const char* key;    ///< the option's name
  Recorded recorded;  ///< evolve keyword? recorded when?
  const char* doc;    ///< the values it accepts and what they do
  /// Sets the field from `value`; throws UsageError on a datum of the wrong shape (ranges
  /// are validate(BreedOptions)'s).
  void (*read)(BreedOptions& o, const Datum& value);
  /// Its value (of BreedOptions{}: its default).
  Datum (*write)(const BreedOptions& o);
};

/// The options table, in its order.
std::span<const BreedOption> breed_options();
/// The row of `key`, or nullptr.
const BreedOption* find_breed_option(std::string_view key);
/// Applies one option: throws UsageError "breeding option KEY ..." for an unknown key or a
/// malformed value. Ranges are checked once the options are all applied: validate(o).
void apply_breed_option(BreedOptions& o, std::string_view key, const Datum& value);

/// Where one child of breed() came from: its operator, its parents (indices into the parent
/// population) and what changed it afterwards. Recording it draws nothing.
struct Origin {
  BreedOp op = BreedOp::Reproduction;
  int64_t parents[2] = {-1, -1};  ///< Crossover: the parent it carries (first) and the donor; else parents[0] only
  uint32_t point_mutations = 0;   ///< DOF genomes point-mutated
  uint32_t subtree_mutations = 0; ///< DOF genomes subtree-mutated
  uint32_t koza = 0;              ///< oversized DOF genomes restored from parents[0] (Koza; KozaChild: the whole child was)
  uint32_t regenerated = 0;       ///< oversized DOF genomes replaced by fresh ones
};

/// Counts of what a breed step did, for statistics, and where each child came from.
struct BreedStats {
  size_t crossovers = 0, reproductions = 0, mutations = 0;
  size_t oversize_koza = 0, oversize_regenerated = 0;
  std::vector<Origin> origins;  ///< one per child, in population order (lineage)
};

/// One generation of breeding: returns the next population of the same size.
/// Child i draws only from Rng::stream(seed, generation, i, Purpose::Breed),
/// so the result is independent of thread count or evaluation order.
/// (Slots after the elites are bred in fixed pairs: both children of a pair, whose first
/// slot is i, draw from stream i; regenerated genomes from their own Regenerate streams.
/// See docs/evolution.md.)
/// Higher fitness is better; NaN and -inf rank worst and are never chosen as elite.
/// With opt.islands = N > 1 the population is N islands of n / N consecutive individuals
/// (n must be a multiple of N, opt.migrants at most n / N, opt.elitism at most n / N): when
/// opt.migrants > 0 and generation + 1 is a multiple of opt.migration_every, each island's worst
/// opt.migrants are first replaced by copies of the best of its source islands (opt.topology;
/// every island's emigrants are chosen before any is replaced); then island j is bred as a
/// population of its own from the seed Rng::stream(seed, 0, j, Purpose::Island).next(), its
/// children in its own slots. Origins are indices into `pop` (an immigrant's: its source's
/// slot). migration_sources gives the topology.
std::vector<Controller> breed(uint64_t seed, uint64_t generation, const std::vector<Controller>& pop,
                              const std::vector<double>& fitness, const OperatorSet& ops,
                              const BreedOptions& opt, BreedStats* stats = nullptr);
/// breed() over parents held elsewhere (`pop[i]` is individual i, never null): no copy of
/// the population is made. The same result as breed() for the same individuals.
std::vector<Controller> breed_from(uint64_t seed, uint64_t generation, const std::vector<const Controller*>& pop,
                              const std::vector<double>& fitness, const OperatorSet& ops,
                              const BreedOptions& opt, BreedStats* stats = nullptr);
/// The islands each of `islands` islands receives migrants from at the migration after
/// `generation` (opt.topology; Random draws from Rng::stream(seed, generation, 0, Purpose::Migrate)).
std::vector<std::vector<size_t>> migration_sources(uint64_t seed, uint64_t generation, size_t islands, Topology topology);
/// One child of an asynchronous steady-state run (docs/evolution.md, "Asynchronous steady
/// state"): child `t` of the run draws only from Rng::stream(s, t, 0, Purpose::Breed) (and its
/// Regenerate streams, keyed (t, 0, DOF)), s = Rng::stream(seed, 0, 0, Purpose::Steady).next(),
/// with breed()'s unit of one slot: crossover (first child kept) or reproduction, mutation,
/// limits, oversize policy. Selection is over the whole of `pop`; elitism and islands do not
/// apply (validate(opt) is still run, and the population checked as breed() checks it, but for
/// the DOF names: only their count is compared with pop[0]'s, so that a child per evaluation
/// costs no comparison of every individual's names).
Controller breed_child(uint64_t seed, uint64_t t, const std::vector<const Controller*>& pop,
                       const std::vector<double>& fitness, const OperatorSet& ops, const BreedOptions& opt,
                       Origin* origin = nullptr);
/// The slot a steady-state child of fitness `f` replaces in a population of `fitness`: the
/// worst (NaN, then -inf, then the lowest; ties to the higher slot), or npos if `f` is worse
/// than it (the child does not enter). NaN children never enter.
size_t steady_replacement(const std::vector<double>& fitness, double f);
/// Tournament selection: index of the best of `size` uniform draws (NaN worst).
size_t tournament_select(Rng& rng, const std::vector<double>& fitness, int size);
/// Roulette selection over fitness shifted to be non-negative (NaN weight 0).
size_t roulette_select(Rng& rng, const std::vector<double>& fitness);
/// Index of the best fitness (NaN worst); 0 for all-NaN.
size_t best_index(const std::vector<double>& fitness);

}  // namespace evo
