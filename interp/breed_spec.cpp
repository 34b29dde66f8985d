// The breeding options table (interp/interp.hpp, BreedOption): the one place an option is
// defined. Adding an option: its BreedOptions field (interp.hpp), its row here, its range in
// validate(BreedOptions) and its use (breed.cpp).
#include <charconv>
#include <limits>

#include "interp/interp.hpp"

namespace evo {
namespace {

[[noreturn]] void expected(const std::string& what) { throw UsageError("must be " + what); }

int int_of(const Datum& v) {
  int n = 0;
  const char* b = v.text.data() + (!v.text.empty() && v.text[0] == '+');
  const char* e = v.text.data() + v.text.size();
  if (!v.is_integer_literal() || std::from_chars(b, e, n).ptr != e) expected("an integer");
  return n;
}

double real_of(const Datum& v) {
  if (v.kind != Datum::Kind::Number) expected("a real number");
  return v.number;
}

template <class E, size_t N>
E enum_of(const EnumName<E> (&table)[N], const Datum& v) {
  if (v.kind == Datum::Kind::Symbol)
    for (const EnumName<E>& r : table)
      if (v.text == r.name) return r.value;
  std::string names;
  for (size_t i = 0; i < N; ++i) names += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  expected(names);
}

template <class E, size_t N>
Datum enum_datum(const EnumName<E> (&table)[N], E v) {
  for (const EnumName<E>& r : table)
    if (r.value == v) return Datum::symbol(r.name);
  return Datum::symbol("");
}

const BreedOption kBreedOptions[] = {
    {"tournament", BreedOption::Recorded::Always, "tournament size, an integer >= 1",
     [](BreedOptions& o, const Datum& v) { o.tournament = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.tournament); }},
    {"crossover", BreedOption::Recorded::Always, "the chance a child comes from crossover (else reproduction), in [0, 1]",
     [](BreedOptions& o, const Datum& v) { o.crossover_rate = real_of(v); },
     [](const BreedOptions& o) { return Datum::real(o.crossover_rate); }},
    {"mutation", BreedOption::Recorded::Always, "the chance, per child DOF genome, of mutation, in [0, 1]",
     [](BreedOptions& o, const Datum& v) { o.mutation_rate = real_of(v); },
     [](const BreedOptions& o) { return Datum::real(o.mutation_rate); }},
    {"limit", BreedOption::Recorded::Always, "size or depth: what max-size limits",
     [](BreedOptions& o, const Datum& v) { o.limits.type = enum_of(kLimitTypeNames, v); },
     [](const BreedOptions& o) { return enum_datum(kLimitTypeNames, o.limits.type); }},
    {"max-size", BreedOption::Recorded::Always, "the genome limit, nodes or levels, an integer >= 1",
     [](BreedOptions& o, const Datum& v) { o.limits.max = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.limits.max); }},
    {"oversize", BreedOption::Recorded::Always,
     "koza, regenerate, mixed (an oversized child genome is repaired: docs/evolution.md) or koza-child (the whole "
     "child is replaced by a copy of its parent, thesis 5.5)",
     [](BreedOptions& o, const Datum& v) { o.oversize = enum_of(kOversizeNames, v); },
     [](const BreedOptions& o) { return enum_datum(kOversizeNames, o.oversize); }},
    {"elitism", BreedOption::Recorded::Always, "the best individuals copied unchanged, an integer >= 0",
     [](BreedOptions& o, const Datum& v) { o.elitism = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.elitism); }},
    {"selection", BreedOption::Recorded::Always, "tournament or roulette",
     [](BreedOptions& o, const Datum& v) { o.selection = enum_of(kSelectionNames, v); },
     [](const BreedOptions& o) { return enum_datum(kSelectionNames, o.selection); }},
    {"init-min", BreedOption::Recorded::Always, "the least depth of generation 0's and regenerated genomes, in [1, 100]",
     [](BreedOptions& o, const Datum& v) { o.init_min = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.init_min); }},
    {"init-max", BreedOption::Recorded::Always, "the greatest depth of generation 0's and regenerated genomes, in [init-min, 100]",
     [](BreedOptions& o, const Datum& v) { o.init_max = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.init_max); }},
    {"mutation-scope", BreedOption::Recorded::WhenChanged,
     "genome (the mutation chance applies to each DOF genome of every child) or child (to each crossover child, "
     "one genome drawn: the thesis preset)",
     [](BreedOptions& o, const Datum& v) { o.mutation_scope = enum_of(kMutationScopeNames, v); },
     [](const BreedOptions& o) { return enum_datum(kMutationScopeNames, o.mutation_scope); }},
    {"buffer-of", BreedOption::Recorded::WhenChanged, "limit (the buffer is a share of max-size) or current (of the parent genome's size, 4.0.4.4)",
     [](BreedOptions& o, const Datum& v) { o.limits.buffer_of = enum_of(kBufferOfNames, v); },
     [](const BreedOptions& o) { return enum_datum(kBufferOfNames, o.limits.buffer_of); }},
    {"crossover-dofs", BreedOption::Recorded::WhenChanged,
     "all (every DOF genome of a pair is crossed) or k, an integer >= 1 and at most the DOFs: k DOF genomes, drawn "
     "uniformly from the pair's breeding stream, are crossed and the others copied",
     [](BreedOptions& o, const Datum& v) {
       if (v.is_symbol("all")) {
         o.crossover_dofs = 0;
         return;
       }
       if (!v.is_integer_literal() || v.number < 1) expected("all or a positive integer (the DOF genomes crossed)");
       o.crossover_dofs = int_of(v);
     },
     [](const BreedOptions& o) { return o.crossover_dofs == 0 ? Datum::symbol("all") : Datum::integer(o.crossover_dofs); }},
    {"crossover-point", BreedOption::Recorded::WhenChanged,
     "koza (a function node with chance 0.9, else a terminal: Koza 1992) or uniform (any node: thesis 3.0.3.2's "
     "\"a random element\"): where crossover cuts each crossed genome",
     [](BreedOptions& o, const Datum& v) { o.crossover_point = enum_of(kCrossoverPointNames, v); },
     [](const BreedOptions& o) { return enum_datum(kCrossoverPointNames, o.crossover_point); }},
    {"islands", BreedOption::Recorded::WithIslands,
     "the island model: the population is this many equal islands (of pop / islands individuals each), bred apart "
     "with migration between them, an integer >= 1 (1: one population)",
     [](BreedOptions& o, const Datum& v) { o.islands = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.islands); }},
    {"migrants", BreedOption::Recorded::WithIslands,
     "islands > 1: the best individuals each island receives at a migration (replacing its worst), an integer in "
     "[0, the island population]",
     [](BreedOptions& o, const Datum& v) { o.migrants = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.migrants); }},
    {"migration-every", BreedOption::Recorded::WithIslands,
     "islands > 1: the generations between migrations, an integer >= 1 (a migration before breeding from "
     "generation g when g + 1 is a multiple)",
     [](BreedOptions& o, const Datum& v) { o.migration_every = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.migration_every); }},
    {"topology", BreedOption::Recorded::WithIslands,
     "islands > 1: ring (island j receives from j - 1), random (from its predecessor on a ring in an order drawn "
     "from the run's seed at each migration) or full (the best of all the other islands together)",
     [](BreedOptions& o, const Datum& v) { o.topology = enum_of(kTopologyNames, v); },
     [](const BreedOptions& o) { return enum_datum(kTopologyNames, o.topology); }},
    {"mirror", BreedOption::Recorded::WhenChanged,
     "#t or #f: left-right mirror symmetry (each left DOF with a right twin is not bred but rewritten as its twin's "
     "mirror image: docs/evolution.md, \"Mirror symmetry\")",
     [](BreedOptions& o, const Datum& v) {
       if (!v.is_symbol("#t") && !v.is_symbol("#f")) expected("#t or #f");
       o.mirror = v.is_symbol("#t");
     },
     [](const BreedOptions& o) { return Datum::boolean(o.mirror); }},
    {"steady-state", BreedOption::Recorded::WhenChanged,
     "#t: asynchronous steady state (a child bred and sent as soon as any evaluation returns, entering the "
     "population in place of its worst; every pop arrivals a generation: docs/evolution.md), #f: generational",
     [](BreedOptions& o, const Datum& v) {
       if (!v.is_boolean()) expected("#t or #f");
       o.steady_state = v.is_symbol("#t");
     },
     [](const BreedOptions& o) { return Datum::boolean(o.steady_state); }},
    {"in-flight", BreedOption::Recorded::WhenChanged,
     "steady-state: the evaluations kept in flight, an integer >= 0 (0: the evaluator's slots, recorded as that "
     "number when the run starts)",
     [](BreedOptions& o, const Datum& v) { o.in_flight = int_of(v); },
     [](const BreedOptions& o) { return Datum::integer(o.in_flight); }},
    {"arrival", BreedOption::Recorded::WhenChanged,
     "steady-state: any (children enter as their evaluations return, the order recorded for replay) or in-order "
     "(in the order they were bred: the same on any machine)",
     [](BreedOptions& o, const Datum& v) { o.arrival = enum_of(kArrivalNames, v); },
     [](const BreedOptions& o) { return enum_datum(kArrivalNames, o.arrival); }},
    {"subtree-mutation-share", BreedOption::Recorded::Never, "the share of mutations that are subtree (else point), in [0, 1]",
     [](BreedOptions& o, const Datum& v) { o.subtree_mutation_share = real_of(v); },
     [](const BreedOptions& o) { return Datum::real(o.subtree_mutation_share); }},
    {"buffer", BreedOption::Recorded::Never, "the share by which children may exceed max-size (thesis 4.0.4.4), >= 0",
     [](BreedOptions& o, const Datum& v) { o.limits.buffer = real_of(v); },
     [](const BreedOptions& o) { return Datum::real(o.limits.buffer); }},
    {"regenerate-share", BreedOption::Recorded::Never, "mixed: the share of oversized genomes regenerated (else Koza), in [0, 1]",
     [](BreedOptions& o, const Datum& v) { o.regenerate_share = real_of(v); },
     [](const BreedOptions& o) { return Datum::real(o.regenerate_share); }},
};

}  // namespace

std::span<const BreedOption> breed_options() { return kBreedOptions; }

const BreedOption* find_breed_option(std::string_view key) {
  for (const BreedOption& r : kBreedOptions)
    if (key == r.key) return &r;
  return nullptr;
}

void apply_breed_option(BreedOptions& o, std::string_view key, const Datum& value) {
  const BreedOption* row = find_breed_option(key);
  if (!row) {
    std::string known;
    for (const BreedOption& r : kBreedOptions) known += (known.empty() ? "" : " ") + std::string(r.key);
    throw UsageError("unknown breeding option " + std::string(key) + "; known: " + known);
  }
  try {
    row->read(o, value);
  } catch (const UsageError& e) {
    throw UsageError("breeding option " + std::string(key) + " " + e.what() + ", not " + print_datum(value));
  }
}

}  // namespace evo
