#!/usr/bin/python3
"""bench/quartic_deap.py: Koza's quartic symbolic regression with DEAP, for bench/vs-deap.

DEAP's standard gp symbolic-regression setup (DEAP's own examples/gp/symbreg.py: PrimitiveTree,
genHalfAndHalf, eaSimple, staticLimit on height 17) with the settings bench/vs-deap compares
(see bench/README.md, "vs-deap: how the comparison is made fair"):

  target x^4 + x^3 + x^2 + x on 20 points evenly spaced in [-1, 1] (examples/quartic.scm's)
  function set + - * and protected / (1 when |denominator| < 1e-9, as evomotion's), terminal x
  population 500, 50 generations (generation 0 and 49 bred ones, as evomotion's #:generations 50),
  tournament 7
  crossover 0.9 (Koza's 90% function-node bias: cxOnePointLeafBiased, termpb 0.1, copied here
  with a fix for Python 3.11, see cx_one_point_leaf_biased),
  mutation 0.1 (half subtree - mutUniform with genGrow(0, 2) -, half point - mutNodeReplacement)
  ramped half-and-half over heights 2..6, static height limit 17 (DEAP's default) with Koza's
  oversize policy (the parent is kept)
  fitness: the sum of absolute errors (Koza's standardised fitness), minimised
  success: some individual evaluated in the run hits all 20 points within 0.01

Runs seeds FIRST..FIRST+RUNS-1 in this process and prints `name: value unit` lines.

  /usr/bin/python3 bench/quartic_deap.py [--runs N] [--first N] [--pop N] [--generations N]
"""
import argparse
from collections import defaultdict
from functools import partial
import math
import operator
from operator import eq, lt
import random
import sys
import time

from deap import algorithms, base, creator, gp, tools

POINTS = [2.0 * i / 19 - 1.0 for i in range(20)]
TARGETS = [x ** 4 + x ** 3 + x ** 2 + x for x in POINTS]


def protected_div(a, b):
    """a / b, or 1 when |b| < 1e-9 (evomotion's protected division)."""
    return 1.0 if abs(b) < 1e-9 else a / b


def cx_one_point_leaf_biased(ind1, ind2, termpb):
    """DEAP 1.3.1's gp.cxOnePointLeafBiased (Koza's crossover: a function node with probability
    1 - termpb), copied with one fix: it calls random.sample on a set, which Python 3.11 rejects
    (TypeError), so the common types are sorted into a list first. Same draws otherwise."""
    if len(ind1) < 2 or len(ind2) < 2:
        return ind1, ind2
    terminal_op = partial(eq, 0)
    primitive_op = partial(lt, 0)
    arity_op1 = terminal_op if random.random() < termpb else primitive_op
    arity_op2 = terminal_op if random.random() < termpb else primitive_op
    types1 = defaultdict(list)
    types2 = defaultdict(list)
    for idx, node in enumerate(ind1[1:], 1):
        if arity_op1(node.arity):
            types1[node.ret].append(idx)
    for idx, node in enumerate(ind2[1:], 1):
        if arity_op2(node.arity):
            types2[node.ret].append(idx)
    common_types = sorted(set(types1.keys()).intersection(set(types2.keys())), key=str)
    if len(common_types) > 0:
        type_ = random.sample(common_types, 1)[0]
        index1 = random.choice(types1[type_])
        index2 = random.choice(types2[type_])
        slice1 = ind1.searchSubtree(index1)
        slice2 = ind2.searchSubtree(index2)
        ind1[slice1], ind2[slice2] = ind2[slice2], ind1[slice1]
    return ind1, ind2


def make_toolbox(pop_size):
    """The DEAP toolbox of the comparison (module docstring)."""
    pset = gp.PrimitiveSet("MAIN", 1)
    pset.addPrimitive(operator.add, 2)
    pset.addPrimitive(operator.sub, 2)
    pset.addPrimitive(operator.mul, 2)
    pset.addPrimitive(protected_div, 2)
    pset.renameArguments(ARG0="x")

    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
        creator.create("Individual", gp.PrimitiveTree, fitness=creator.FitnessMin)

    toolbox = base.Toolbox()
    toolbox.register("expr", gp.genHalfAndHalf, pset=pset, min_=2, max_=6)
    toolbox.register("individual", tools.initIterate, creator.Individual, toolbox.expr)
    toolbox.register("population", tools.initRepeat, list, toolbox.individual)
    toolbox.register("compile", gp.compile, pset=pset)

    state = {"solved": False}

    def evaluate(individual):
        """Sum of absolute errors; notes a run's success (20 hits within 0.01)."""
        f = toolbox.compile(expr=individual)
        errors = [abs(f(x) - t) for x, t in zip(POINTS, TARGETS)]
        if all(e <= 0.01 for e in errors):
            state["solved"] = True
        return (math.fsum(errors),)

    def mutate(individual):
        """Half subtree mutation (a grown subtree of height <= 2), half point mutation."""
        if random.random() < 0.5:
            return gp.mutUniform(individual, expr=toolbox.expr_mut, pset=pset)
        return gp.mutNodeReplacement(individual, pset=pset)

    toolbox.register("evaluate", evaluate)
    toolbox.register("select", tools.selTournament, tournsize=7)
    toolbox.register("mate", cx_one_point_leaf_biased, termpb=0.1)
    toolbox.register("expr_mut", gp.genGrow, min_=0, max_=2)
    toolbox.register("mutate", mutate)
    toolbox.decorate("mate", gp.staticLimit(key=operator.attrgetter("height"), max_value=17))
    toolbox.decorate("mutate", gp.staticLimit(key=operator.attrgetter("height"), max_value=17))
    return toolbox, state


def run(seed, pop_size, generations):
    """One run: (solved, best error, mean size of the last population)."""
    random.seed(seed)
    toolbox, state = make_toolbox(pop_size)
    pop = toolbox.population(n=pop_size)
    hof = tools.HallOfFame(1)
    pop, _ = algorithms.eaSimple(pop, toolbox, cxpb=0.9, mutpb=0.1, ngen=generations - 1, halloffame=hof,
                                 verbose=False)
    return state["solved"], hof[0].fitness.values[0], sum(len(i) for i in pop) / len(pop)


def main():
    """Runs the seeds and prints the figures."""
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=20)
    p.add_argument("--first", type=int, default=1)
    p.add_argument("--pop", type=int, default=500)
    p.add_argument("--generations", type=int, default=50)
    a = p.parse_args()
    t0 = time.perf_counter()
    solved = 0
    sizes = []
    for seed in range(a.first, a.first + a.runs):
        ok, err, size = run(seed, a.pop, a.generations)
        solved += ok
        sizes.append(size)
        print(f"deap seed {seed}: best error {err:.6f} solved {'yes' if ok else 'no'} mean size {size:.1f}",
              file=sys.stderr)
    wall = time.perf_counter() - t0
    print(f"deap_runs: {a.runs} runs")
    print(f"deap_solved: {solved} runs")
    print(f"deap_success_rate: {100.0 * solved / a.runs:.1f} %")
    print(f"deap_mean_final_size: {sum(sizes) / len(sizes):.1f} nodes")
    print(f"deap_in_process_seconds: {wall:.2f} s")


if __name__ == "__main__":
    main()
