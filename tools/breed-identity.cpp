// tools/breed-identity.cpp: breeds 40 generations of 200 three-DOF controllers under each
// oversize policy and prints a hash of every generation's population. Linked against two
// builds of the interp library, identical output means identical breeding (used to show that
// recording lineage origins in breed() changed no draw; docs/laboratory.md, "Lineage"):
//   c++ -O2 -std=c++20 -ffp-contract=off -I OLD_SOURCE tools/breed-identity.cpp OLD_BUILD/lib/libevo_interp.a -o before
//   c++ -O2 -std=c++20 -ffp-contract=off -I . tools/breed-identity.cpp build/lib/libevo_interp.a -o after
//   ./before > before.txt && ./after > after.txt && cmp before.txt after.txt
#include <cmath>
#include <cstdio>
#include "interp/interp.hpp"
using namespace evo;
int main() {
  const std::vector<std::string> dofs = {"a", "b", "c"};
  OperatorSet ops = make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos"}, {"x", "y", "z"});
  for (int policy = 0; policy < 3; ++policy) {
    BreedOptions opt;
    opt.oversize = static_cast<OversizePolicy>(policy);
    opt.limits = Limits{LimitType::Size, 40, 0.1};
    opt.mutation_rate = 0.2;
    std::vector<Controller> pop;
    for (size_t i = 0; i < 200; ++i) {
      Rng rng = Rng::stream(11, 0, i, Purpose::Init);
      pop.push_back(random_controller(rng, dofs, ops, opt.limits, i, 2, 6));
    }
    uint64_t all = 0;
    for (uint64_t g = 0; g < 40; ++g) {
      std::vector<double> f(pop.size());
      for (size_t i = 0; i < pop.size(); ++i) {
        const double in[3] = {0.3, -1.2, 2.5};
        double s = 0;
        for (const Genome& gen : pop[i].genomes) s += eval_reference(gen, in);
        f[i] = -std::abs(s - 1.0) - 0.001 * static_cast<double>(pop[i].genomes[0].size());
      }
      BreedStats st;
      pop = breed(11, g, pop, f, ops, opt, &st);
      uint64_t h = 0;
      for (const Controller& c : pop) h = h * 1000003u ^ hash(c);
      all ^= h + g;
      std::printf("policy %d gen %2llu hash %016llx crossovers %zu mutations %zu koza %zu regen %zu\n", policy,
                  static_cast<unsigned long long>(g), static_cast<unsigned long long>(h), st.crossovers, st.mutations,
                  st.oversize_koza, st.oversize_regenerated);
    }
  }
}
