#!/usr/bin/env python3
"""evomotion's CMA-ES (opt/, through test-cmaes-driver) against Debian's python3-cmaes (the
`cmaes` package, CMA, the same tutorial's algorithm) on the sphere and Rosenbrock functions.

1. The strategy parameters (Table 1 of arXiv:1604.00772) are the package's, dimension 2 to 10,
   to a relative 1e-12.
2. For each function and dimension 2..10, both run SEEDS seeds from the same start, step size,
   target and budget; the median evaluations-to-target (a seed that misses the target counts as
   infinitely many) must agree within the function's tolerance: their ratio in
   [1 / (1 + tol), 1 + tol]. docs/tuning-constants.md, "Checked against python3-cmaes", gives
   the tolerances' reasons; with --report the script prints the table that section quotes.

usage: compare-cmaes.py DRIVER [--report]
"""
import math
import statistics
import subprocess
import sys

import numpy as np
from cmaes import CMA

SEEDS = 25
DIMENSIONS = range(2, 11)
# function: (x0 in every coordinate, sigma0, target, budget, tolerance on the median ratio)
SETUPS = {
    "sphere": (3.0, 2.0, 1e-10, 20000, 0.15),
    "rosenbrock": (0.0, 0.5, 1e-8, 40000, 0.25),
}


def sphere(x):
    return float(np.dot(x, x))


def rosenbrock(x):
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


FUNCTIONS = {"sphere": sphere, "rosenbrock": rosenbrock}


def python_run(name, n, seed, x0, sigma, target, budget):
    """Evaluations until a value <= target (-1 if none), as the driver counts them."""
    f = FUNCTIONS[name]
    es = CMA(mean=np.full(n, x0), sigma=sigma, seed=seed)
    evaluations, reached = 0, -1
    while reached < 0 and evaluations < budget and not es.should_stop():
        told = []
        for _ in range(es.population_size):
            x = es.ask()
            v = f(x)
            evaluations += 1
            if reached < 0 and v <= target:
                reached = evaluations
            told.append((x, v))
        es.tell(told)
    return reached


def driver_runs(driver, name, n, x0, sigma, target, budget):
    out = subprocess.run([driver, name, str(n), "1", str(SEEDS), repr(x0), repr(sigma), repr(target), str(budget)],
                         check=True, capture_output=True, text=True).stdout
    return [int(line.split()[1]) for line in out.splitlines()]


def median_evaluations(runs):
    """The median of evaluations-to-target, a miss counting as infinity."""
    return statistics.median([r if r >= 0 else math.inf for r in runs])


def check_parameters(driver):
    failures = []
    for n in DIMENSIONS:
        out = subprocess.run([driver, "--parameters", str(n)], check=True, capture_output=True, text=True).stdout
        ours = {}
        for line in out.splitlines():
            key, *values = line.split()
            ours[key] = [float(v) for v in values]
        es = CMA(mean=np.zeros(n), sigma=1.0, seed=1)
        theirs = {"lambda": [es._popsize], "mu": [es._mu], "mu_eff": [es._mu_eff], "c_sigma": [es._c_sigma],
                  "d_sigma": [es._d_sigma], "c_c": [es._cc], "c_1": [es._c1], "c_mu": [es._cmu],
                  "chi_n": [es._chi_n], "weights": list(es._weights)}
        for key, want in theirs.items():
            have = ours[key]
            if len(have) != len(want) or any(not math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-15)
                                             for a, b in zip(have, want)):
                failures.append(f"n = {n}: {key} is {have}, the cmaes package's {want}")
    return failures


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    driver, report = sys.argv[1], sys.argv[2:] == ["--report"]
    failures = check_parameters(driver)
    print("strategy parameters, n = 2..10:", "the cmaes package's" if not failures else "DIFFER")
    print(f"{'function':<11} {'n':>2} {'ours':>8} {'cmaes':>8} {'ratio':>6}  misses (ours, cmaes) of {SEEDS}")
    for name, (x0, sigma, target, budget, tol) in SETUPS.items():
        for n in DIMENSIONS:
            ours = driver_runs(driver, name, n, x0, sigma, target, budget)
            theirs = [python_run(name, n, seed, x0, sigma, target, budget) for seed in range(1, SEEDS + 1)]
            a, b = median_evaluations(ours), median_evaluations(theirs)
            ratio = a / b if math.isfinite(a) and math.isfinite(b) else math.nan
            ok = math.isfinite(ratio) and 1 / (1 + tol) <= ratio <= 1 + tol
            print(f"{name:<11} {n:>2} {a:>8} {b:>8} {ratio:>6.3f}  {ours.count(-1)}, {theirs.count(-1)}"
                  + ("" if ok else f"   FAILS: outside [{1 / (1 + tol):.3f}, {1 + tol:.3f}]"))
            if report:
                print("   ours: ", " ".join(map(str, ours)))
                print("   cmaes:", " ".join(map(str, theirs)))
            if not ok:
                failures.append(f"{name} n = {n}: median evaluations {a} against the cmaes package's {b}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
