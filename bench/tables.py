#!/usr/bin/env python3
"""bench/tables.py: bench/README.md's tables, generated from the benchmarks' saved output.

    python3 bench/tables.py [--results DIR] [--readme FILE] [--check]

Reads every DIR/*.txt (default bench/results/), each the output of one benchmark as
bench/publish saved it: header lines (commit, date, machine, command, load averages) and the
program's `name: value unit` lines. Rewrites the part of FILE (default bench/README.md) between
the lines `<!-- tables:begin -->` and `<!-- tables:end -->` with:
  - the summary: each figure's median, minimum-maximum and repetitions, the instruction count
    beside it where bench/counts measures the same path, the target and whether the median and
    the worst repetition meet it;
  - one table per results file with every figure it printed, under its commit, date, machine,
    command and load averages.
Nothing is typed by hand: a figure missing from the results is shown as "-". --check exits 1
if FILE is not what this would write (for review). The file is replaced atomically.
"""
import argparse
import os
import re
import sys
import tempfile

BEGIN = "<!-- tables:begin -->"
END = "<!-- tables:end -->"
LINE = re.compile(r"^([A-Za-z0-9_]+): (\S+)(?: (.*))?$")
HEADER_KEYS = ("commit", "date", "machine", "command", "duration")

# The results files in the order they are shown, with a title each.
FILES = [
    ("bench-interp", "bench-interp: genome evaluation and breeding"),
    ("bench-sim", "bench-sim: the step loop, five-box creature"),
    ("bench-sim-creature", "bench-sim --creature: the BVH humanoid beside the five-box creature"),
    ("counts", "bench/counts: instruction counts (callgrind)"),
    ("thesis-run", "bench/thesis-run: the thesis's final experiment (5.3.1)"),
    ("vs-deap", "bench/vs-deap: Koza's quartic against DEAP"),
]

# The summary: (label, file, figure, counts figure or None, target text, test or None).
# A test is (op, bound) on the figure's value in its unit; "max" figures are judged at their
# worst repetition too (the maximum for <=, the minimum for >=).
SUMMARY = [
    ("Program::eval, 50-node genomes (ns/node)", "bench-interp", "compiled_ns_per_node_50",
     "program_eval_instructions_per_node_50", "<= 2.5 ns", ("<=", 2.5)),
    ("Program::eval, 200-node genomes (ns/node)", "bench-interp", "compiled_ns_per_node_200",
     "program_eval_instructions_per_node_200", "-", None),
    ("Program::eval, 50-node genomes, thread CPU time (ns/node)", "bench-interp", "compiled_cpu_ns_per_node_50",
     "program_eval_instructions_per_node_50", "<= 2.5 ns", ("<=", 2.5)),
    ("compiled over tree walk, 50 nodes", "bench-interp", "speedup_50", None, ">= 1x", (">=", 1.0)),
    ("compiled over tree walk, 200 nodes", "bench-interp", "speedup_200", None, ">= 1.5x", (">=", 1.5)),
    ("breeding, per child (thesis settings, pop 500)", "bench-interp", "breed_us_per_child",
     "breed_instructions_per_child", "-", None),
    ("breeding, per child, thread CPU time", "bench-interp", "breed_cpu_us_per_child",
     "breed_instructions_per_child", "-", None),
    ("step, 50-node genomes, whole episodes (us/step)", "bench-sim", "us_per_step_50", None, "<= 12 us",
     ("<=", 12.0)),
    ("step, 50-node genomes, thread CPU time (us/step)", "bench-sim", "cpu_us_per_step_50", None, "<= 12 us",
     ("<=", 12.0)),
    ("step loop outside dWorldStep, 50-node genomes (share)", "bench-sim", "outside_worldstep_share_50",
     "outside_worldstep_instruction_share_50", "<= 10%", ("<=", 10.0)),
    ("step loop outside dWorldStep, 200-node genomes (share)", "bench-sim", "outside_worldstep_share_200",
     "outside_worldstep_instruction_share_200", "-", None),
    ("step loop outside dWorldStep, 50-node genomes (per step)", "bench-sim", None,
     "step_loop_outside_worldstep_instructions_per_step_50", "-", None),
    ("dWorldStep, 50-node genomes (us/step, timed runs)", "bench-sim", "worldstep_us_per_step_50",
     "worldstep_instructions_per_step_50", "-", None),
    ("2-thread efficiency, 50-node genomes", "bench-sim", "efficiency_2threads_50", None, "-", None),
    ("2-thread efficiency over the calibration, 50 nodes", "bench-sim", "efficiency_vs_calibration_50", None,
     ">= 90%", (">=", 90.0)),
    ("humanoid step, 50-node genomes (us/step)", "bench-sim-creature", "creature_us_per_step_50", None, "-",
     None),
    ("humanoid step, 50-node genomes, thread CPU time (us/step)", "bench-sim-creature",
     "creature_cpu_us_per_step_50", None, "-", None),
    ("humanoid over five-box, per step (wall)", "bench-sim-creature", "creature_over_box_us_per_step_50", None,
     "-", None),
    ("humanoid over five-box, per step (thread CPU)", "bench-sim-creature", "creature_over_box_cpu_us_per_step_50",
     None, "-", None),
    ("humanoid step loop outside dWorldStep (share)", "bench-sim-creature", "creature_outside_worldstep_share_50",
     "creature_outside_worldstep_instruction_share_50", "-", None),
    ("thesis-run wall time (min)", "thesis-run", "wall_time_minutes", None, "<= 5 min (pop 500 x 50 only)",
     ("<=", 5.0)),
    ("thesis-run wall over its physics floor", "thesis-run", "wall_over_physics_floor", None, "-", None),
    ("thesis-run breeding + Scheme, share of the wall time", "thesis-run", "breeding_and_scheme_share_of_wall",
     None, "<= 2%", ("<=", 2.0)),
    ("vs-deap, CPU time ratio DEAP / evomotion, all seeds", "vs-deap", "cpu_time_ratio_deap_over_evomotion",
     None, ">= 35x (issue 39)", (">=", 35.0)),
    ("vs-deap, CPU time ratio DEAP / evomotion, per round", "vs-deap",
     "cpu_time_ratio_deap_over_evomotion_per_round", None, ">= 35x (issue 39)", (">=", 35.0)),
    ("vs-deap, wall time ratio DEAP / evomotion, per round", "vs-deap",
     "wall_time_ratio_deap_over_evomotion_per_round", None, ">= 20x", (">=", 20.0)),
    ("vs-deap, evomotion's success rate (DEAP's in its table)", "vs-deap", "evomotion_success_rate", None,
     ">= DEAP's", None),
]


def parse(path):
    """The header dict and the ordered figures [(name, value, unit)] of one results file."""
    header, figures = {}, []
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            key, sep, rest = line.partition(": ")
            if key in HEADER_KEYS and sep:
                header[key] = rest
                continue
            m = LINE.match(line)
            if not m:
                sys.exit(f"bench/tables.py: {path}:{n}:1: expected a `name: value unit` line, got {line!r}")
            figures.append((m.group(1), m.group(2), m.group(3) or ""))
    return header, figures


class Figures:
    """Look-ups into one file's figures, spread groups included."""

    def __init__(self, figures):
        self.values = {name: (value, unit) for name, value, unit in figures}

    def has(self, name):
        return name in self.values or name + "_median" in self.values

    def spread(self, name):
        """(median, min, max, reps, unit) of a figure, or of a single value (min = max = it)."""
        v = self.values
        if name + "_median" in v:
            med, unit = v[name + "_median"]
            return med, v.get(name + "_min", ("-",))[0], v.get(name + "_max", ("-",))[0], \
                v.get(name + "_reps", ("-",))[0], unit
        if name in v:
            value, unit = v[name]
            return value, value, value, "1", unit
        return None

    def text(self, name):
        """The median with its unit, then (min-max, reps) when there were repetitions."""
        s = self.spread(name)
        if s is None:
            return "-"
        med, lo, hi, reps, unit = s
        with_unit = f"{med}%" if unit == "%" else (f"{med} {unit}" if unit else med)
        if reps == "1" and lo == hi:
            return with_unit
        return f"{with_unit} ({lo}-{hi}, {reps} reps)"


def judge(figs, name, test):
    """"median: yes/no; worst: yes/no" for a test, or "-"."""
    if test is None or figs is None or figs.spread(name) is None:
        return "-"
    med, lo, hi, _, _ = figs.spread(name)
    op, bound = test
    try:
        med, lo, hi = float(med), float(lo), float(hi)
    except ValueError:
        return "-"
    ok = (lambda x: x <= bound) if op == "<=" else (lambda x: x >= bound)
    worst = hi if op == "<=" else lo
    if figs.spread(name)[3] == "1":  # a single value, not repeated
        return "yes" if ok(med) else "**no**"
    return f"median {'yes' if ok(med) else '**no**'}, worst rep {'yes' if ok(worst) else '**no**'}"


def table(rows, head):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def render(results):
    """The generated Markdown between the markers."""
    files = {}
    for key, _ in FILES:
        path = os.path.join(results, key + ".txt")
        if os.path.exists(path):
            files[key] = parse(path)
    counts = Figures(files["counts"][1]) if "counts" in files else None
    out = [BEGIN, "", "<!-- Generated by `python3 bench/tables.py` from bench/results/*.txt: do not edit. -->", ""]
    out.append("### Summary")
    out.append("")
    rows = []
    for label, key, fig, cfig, target, test in SUMMARY:
        figs = Figures(files[key][1]) if key in files else None
        wall = figs.text(fig) if (figs and fig) else "-"
        instr = counts.text(cfig) if (counts and cfig) else "-"
        date = files[key][0].get("date", "-") if key in files else "-"
        command = files[key][0].get("command", "") if key in files else ""
        if "only" in target and ("--pop" in command or "--generations" in command):
            verdict = "- (a smaller run)"
        else:
            verdict = judge(figs, fig, test) if fig else "-"
        load = "-"
        if figs:
            before = figs.values.get("load_average_before", ("-",))[0].split("/")[0]
            after = figs.values.get("load_average_after", ("-",))[0].split("/")[0]
            load = f"{before} / {after}"
        rows.append([label, wall, instr, target, verdict, load, f"{key} ({date})"])
    out += table(rows, ["figure", "wall or CPU: median (min-max, reps)", "instructions (callgrind)", "target",
                        "met?", "load (1-min) before / after", "from"])
    for key, title in FILES:
        if key not in files:
            continue
        header, figures = files[key]
        out += ["", f"### {title}", ""]
        out.append(f"Commit {header.get('commit', '-')}, {header.get('date', '-')}, "
                   f"{header.get('duration', '-')}; machine: {header.get('machine', '-')}.  ")
        out.append(f"Command: `{header.get('command', '-')}`")
        out.append("")
        figs = Figures(figures)
        rows, seen = [], set()
        for name, value, unit in figures:
            base = re.sub(r"_(median|min|max|reps)$", "", name)
            if base != name and base + "_median" in figs.values:
                if base in seen:
                    continue
                seen.add(base)
                med, lo, hi, reps, unit = figs.spread(base)
                rows.append([base, med, lo, hi, reps, unit])
            else:
                rows.append([name, value, "", "", "", unit])
        out += table(rows, ["figure", "median (or value)", "min", "max", "reps", "unit"])
    out += ["", END]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--results", default=os.path.join(here, "results"))
    ap.add_argument("--readme", default=os.path.join(here, "README.md"))
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    with open(a.readme, encoding="utf-8") as f:
        text = f.read()
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        sys.exit(f"bench/tables.py: {a.readme}: expected one '{BEGIN}' line before one '{END}' line")
    new = text[: text.index(BEGIN)] + render(a.results) + text[text.index(END) + len(END):]
    if a.check:
        sys.exit(0 if new == text else f"bench/tables.py: {a.readme} is not what the results give; run it")
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(a.readme)), prefix=".README.")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(new)
    os.chmod(tmp, 0o644)
    os.replace(tmp, a.readme)


if __name__ == "__main__":
    main()
