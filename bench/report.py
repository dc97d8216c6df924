#!/usr/bin/env python3
"""Writes bench/README.md from the JSON of acausim_engine_bench (scripts/bench.sh runs it).

usage: report.py build/bench/engine.json bench/README.md

Sections from files beside engine.json are appended when they exist: compile.json (compile
time by size, acausim_compile_bench --json), scale_chain.json and scale_mass_chain.json (the
scale runs), chain_cvode.json (acausim against the hand-written chain, acausim_chain_cvode_bench
--out).
"""

import json
import os
import re
import sys
from datetime import datetime

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def parse_name(run_name):
    """'simulate/klu/symbolic/1000/iterations:1/real_time' -> ('simulate/klu/symbolic', 1000)."""
    parts = [p for p in run_name.split("/") if ":" not in p and p != "real_time"]
    return "/".join(parts[:-1]), int(parts[-1])


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        run_type = b.get("run_type", "iteration")
        if run_type == "aggregate" and b.get("aggregate_name") != "median":
            continue
        family, n = parse_name(b.get("run_name", b["name"]))
        key = (family, n)
        # With --benchmark_repetitions, keep the median; otherwise the single run.
        if key in runs and run_type != "aggregate":
            continue
        runs[key] = b
    return data.get("context", {}), runs


def ms(b, field="real_time"):
    return b[field] * TO_MS[b.get("time_unit", "ns")]


def fmt_time_ms(value):
    if value >= 1000:
        return f"{value / 1000:.2f} s"
    if value >= 1:
        return f"{value:.1f} ms"
    if value >= 1e-3:
        return f"{value * 1000:.2f} µs"
    return f"{value * 1e6:.0f} ns"


def fmt_int(value):
    return f"{int(round(value)):,}".replace(",", " ")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" if i else "---" for i in range(len(header))) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def fmt_sci(value):
    return "–" if value is None else f"{value:.0e}"


def fmt_err(value):
    return "–" if value is None else f"{value:.1e}"


def fmt_ratio(value):
    return "–" if value is None else f"{value:.1f}"


def fmt_s(value):
    return "–" if value is None else fmt_time_ms(value * 1e3)


def cvode_section(path):
    """Markdown for the acausim-vs-hand-written chain benchmark, or "" when its JSON is absent."""
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        data = json.load(f)
    rows = []
    for size in data["sizes"]:
        n = size["n"]
        for m in size["matched"]:
            a, b, d = m["acausim"], m["bdf"], m["adams"]
            rows.append([
                n, fmt_sci(m["target"]),
                fmt_sci(a["tol"]), fmt_s(a["process_s"]), fmt_s(a["solve_s"]), fmt_s(a["warm_s"]),
                fmt_sci(b["tol"]), fmt_s(b["process_s"]), fmt_s(b["solve_s"]), fmt_s(b["warm_s"]),
                fmt_sci(d["tol"]), fmt_s(d["process_s"]), fmt_s(d["solve_s"]), fmt_s(d["warm_s"]),
                fmt_ratio(m["process_ratio"]), fmt_ratio(m["solve_ratio"]), fmt_ratio(m["warm_ratio"]),
            ])
    return f"""
## acausim vs the hand-written chain (issue 13)

From `build/bench/chain_cvode.json`, written by `build/bench/acausim_chain_cvode_bench --out
build/bench/chain_cvode.json` (run by `ACAUSIM_BENCH_CVODE=1 scripts/bench.sh`; several
minutes). The program is `bench/chain_cvode_bench.cpp`. The hand-written program is
`acausim_chain_reference` (`bench/chain_reference.cpp`): the O(n) articulated-body recursion
in joint angles (`bench/ChainReference.h`, Featherstone's algorithm; tested against a
Lagrangian dense formulation in `tests/bench/test_chain_reference.cpp`) under CVODE *BDF*
(Newton, dense LU, difference-quotient Jacobian) and CVODE *Adams* (functional iteration), a
program linking nothing of acausim, linked as the acausim program is (SUNDIALS from its static
archives, the static C++ runtime), so that the process times compare programs, not links. The error is that of the end state, max_i |q_i(1) -
q_ref_i(1)| against CVODE BDF at rtol = atol = 1e-13; each program's *tol* (rtol = atol) is
the loosest of 1e-3 ... 1e-12 that meets the target. *Process*: the wall time of a fresh
process, start to exit (acausim: `acausim run chain --param n=N --t-end 1 --rtol T --atol T`,
with its process start, compile and output table); *solve*: the program's own figure in that
process (acausim: the "simulated in" it prints, `Simulation::run`); *warm*: a later run in
one process (acausim: a fresh `Simulation` on the compiled model, as a sweep's later runs).
Best of {data.get("repeat", 1)}. The ratios divide acausim's figure by the faster of BDF and Adams.

{table(["n", "target", "acausim tol", "process", "solve", "warm", "BDF tol", "process", "solve", "warm",
        "Adams tol", "process", "solve", "warm", "process ratio", "solve ratio", "warm ratio"], rows)}
"""


def compile_section(path):
    """Markdown for the compile-time-by-size benchmark, or "" when its JSON is absent."""
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        data = json.load(f)
    by_model = {}
    for r in data["rows"]:
        by_model.setdefault(r["model"], []).append(r)
    parts = []
    for model, rows in by_model.items():
        out, previous = [], None
        for r in rows:
            total, eq = r["compile_s"], r["flat_equations"]
            share = lambda x: f"{100 * x / total:.0f} %" if total else "–"
            other = total - sum(r[k] for k in ("flatten_s", "alias_s", "index_s", "events_s", "jacobian_s", "tapes_s"))
            exponent = "–"
            if previous:
                import math
                exponent = f"{math.log(total / previous['compile_s']) / math.log(eq / previous['flat_equations']):.2f}"
            out.append([r["n"], fmt_int(eq), fmt_time_ms(r["build_s"] * 1e3), fmt_time_ms(total * 1e3), f"{1e6 * total / eq:.1f}",
                        f"{1e6 * r.get('compile_cpu_s', total) / eq:.1f}", share(r["flatten_s"]), share(r["alias_s"]), share(r["index_s"]),
                        share(r["events_s"]), share(r["jacobian_s"]), share(r["tapes_s"]), share(other),
                        f"{r['peak_bytes'] / 1048576:.0f}", fmt_int((r["peak_bytes"] - r["start_bytes"]) / eq), exponent])
            previous = r
        parts.append(f"`{model}`:\n\n" + table(["n", "flat equations", "build tree", "compile", "µs/eq", "cpu µs/eq", "flatten", "alias",
                                                  "index", "events", "Jacobian", "tapes", "other", "peak MB", "bytes/eq", "exponent"], out))
    body = "\n\n".join(parts)
    return f"""
## Compile time and memory by size (issue 13)

From `build/bench/compile.json`, written by `build/bench/acausim_compile_bench --json
build/bench/compile.json` (`bench/compile_bench.cpp`; each size in a child process of its
own). *Build tree*: the model's C++ constructors (outside `compileModel`); *compile*:
`compileModel` (wall), per flattened equation, also in processor time (*cpu*, less inflated
by other jobs on a shared machine); the stage shares from `CompileStatistics` (*other*: the
`CompiledModel` construction and the output columns); *peak MB*: the child's peak resident
set, *bytes/eq* its growth over the child's start per flattened equation; *exponent*:
log(t2/t1)/log(N2/N1) against the previous size (1 = linear). Target: at most 30 µs per
flattened equation from 1k to 100k equations, exponent between 10k and 100k at most 1.15.

{body}
"""


def scale_section(paths):
    """Markdown for the scale runs (compile + run of the largest models), or ""."""
    rows = []
    for path in paths:
        if not os.path.exists(path):
            continue
        with open(path) as f:
            data = json.load(f)
        for r in data["rows"]:
            rows.append([r["model"], r["n"], fmt_int(r["flat_equations"]), fmt_time_ms(r["compile_s"] * 1e3),
                         f"{r['peak_bytes'] / 1048576:.0f}", f"{r['run_end']:g} s", fmt_time_ms(r["run_s"] * 1e3),
                         fmt_int(r["run_steps"]), f"{r['run_peak_bytes'] / 1048576:.0f}"])
    if not rows:
        return ""
    return f"""
## Scale (issue 13)

From `build/bench/scale_*.json`, written by `acausim_compile_bench --model M --sizes N --run T
--json ...` (run by `ACAUSIM_BENCH_SCALE=1 scripts/bench.sh`; many minutes): compile, then a
run over [0, T] at the model's default tolerances (outputs every 0.01 s, discarded), in a
child process; *peak MB* after the compile and after the run.

{table(["model", "n", "flat equations", "compile", "peak MB (compile)", "simulated", "run wall", "steps", "peak MB (run)"], rows)}
"""


def main():
    src, dst = sys.argv[1], sys.argv[2]
    context, runs = load(src)
    sizes = sorted({n for (_, n) in runs})
    skipped = []

    def get(family, n):
        b = runs.get((family, n))
        if b is not None and b.get("error_occurred"):
            skipped.append((family, n, b.get("error_message", "")))
            return None
        return b

    # ---- compile ----
    compile_rows = []
    for n in sizes:
        b = get("compile", n)
        if b is None:
            continue
        compile_rows.append([
            n, fmt_int(b["variables"]), fmt_int(b["equations"]), fmt_int(b["jacobian_entries"]),
            fmt_time_ms(ms(b)), fmt_time_ms(b["compiler_reported_s"] * 1e3), fmt_int(b["iterations"]),
        ])

    # ---- tapes ----
    tape_rows = []
    for n in sizes:
        r, j = get("residual_tape", n), get("jacobian_tape", n)
        if r is None or j is None:
            continue
        r_ms, j_ms = ms(r, "cpu_time"), ms(j, "cpu_time")
        tape_rows.append([
            n,
            fmt_int(r["instructions"]), fmt_int(r["outputs"]), fmt_time_ms(r_ms), f"{r_ms * 1e6 / r['instructions']:.2f}",
            fmt_int(j["instructions"]), fmt_int(j["outputs"]), fmt_time_ms(j_ms),
            f"{j_ms * 1e6 / j['instructions']:.2f}" if j["instructions"] else "–",
        ])

    # ---- simulations ----
    sim_rows = []
    variants = [("klu", "symbolic"), ("klu", "finite_difference"), ("dense", "symbolic"), ("dense", "finite_difference")]
    for n in sizes:
        for solver, jac in variants:
            family = f"simulate/{solver}/{jac}"
            if (family, n) not in runs:
                continue
            b = get(family, n)
            label = [n, solver.upper() if solver == "klu" else "Dense", jac.replace("_", " ")]
            if b is None:
                sim_rows.append(label + ["skipped (see note)"] + ["–"] * 7)
                continue
            sim_rows.append(label + [
                fmt_time_ms(ms(b)), fmt_int(b["iterations"]), fmt_int(b["steps"]), fmt_int(b["residual_evals"]),
                fmt_int(b["jacobian_evals"]), fmt_int(b["nonlinear_iters"]), fmt_int(b["integrator_unknowns"]),
                fmt_int(b["jacobian_nonzeros"]),
            ])

    # Share of the KLU + symbolic runs spent in the tapes (evaluation counts x one-call times).
    share_rows = []
    for n in sizes:
        b, r, j = runs.get(("simulate/klu/symbolic", n)), runs.get(("residual_tape", n)), runs.get(("jacobian_tape", n))
        if not b or not r or not j or b.get("error_occurred") or r.get("error_occurred") or j.get("error_occurred"):
            continue
        tape_ms = b["residual_evals"] * ms(r, "cpu_time") + b["jacobian_evals"] * ms(j, "cpu_time")
        share_rows.append([n, fmt_time_ms(ms(b)), fmt_time_ms(ms(b) / b["steps"]), fmt_time_ms(tape_ms),
                           f"{100 * tape_ms / ms(b):.1f} %"])

    date = context.get("date", datetime.now().isoformat(timespec="seconds"))
    machine = (f"{os.cpu_count()} logical CPUs (nproc), {cpu_model()}, "
               f"{context.get('mhz_per_cpu', '?')} MHz; run {date}; load average at start "
               f"{', '.join(f'{x:.2f}' for x in context.get('load_avg', []))}; "
               f"Google Benchmark library build: {context.get('library_build_type', '?')}")

    notes = ""
    if skipped:
        notes = "\n".join(f"- `{family}/{n}`: {msg}" for family, n, msg in skipped)
        notes = "\nSkipped runs:\n\n" + notes + "\n"

    text = f"""# Engine benchmarks

Generated by `scripts/bench.sh` from `build/bench/engine.json`; do not edit by hand.
Rerun with

```sh
scripts/bench.sh                                  # build (Release) + all benchmarks + this file
scripts/bench.sh --benchmark_filter=compile       # a subset (the other tables disappear)
ACAUSIM_BENCH_DENSE_LARGE=1 scripts/bench.sh      # also dense LU at n = 1000 (very slow)
```

The model is `mass_chain` (`models/MassSpringDamper.cpp`): a wall, then n springs and n
masses in series, each mass displaced from rest. It is a sparse, banded, index-1 problem
with no constraints, so it measures the engine's overhead per equation rather than any
clever structural handling. The program is `bench/engine_bench.cpp`.

Machine: {machine}.

## Compile time

Building the component tree and running `compileModel` (flatten, balance check, alias
elimination, index reduction, symbolic Jacobian, tapes). *Variables* and *equations* are
those of the augmented (index-reduced) system, derivatives counted as variables; *Jacobian
entries* are the symbolic nonzeros of dF/dv. *Wall* is the benchmark's time per
compilation including building the tree; *pipeline* is the compiler's own
`CompileStatistics::totalSeconds()` of the last run (tree building and bookkeeping excluded).

{table(["n", "variables", "equations", "Jacobian entries", "wall", "pipeline", "runs"], compile_rows)}

## Tape evaluation

One `Tape::evaluate()` on a work array holding the start values, the parameter values
and t = 0 (CPU time, averaged over many calls). The residual tape computes all residuals;
the Jacobian tape all symbolic Jacobian entries (entries that are constants or plain
parameters cost no instruction, hence far fewer instructions than entries). *ns/instr* is the time divided by the number of instructions.

{table(["n", "residual instr.", "residuals", "residual eval", "ns/instr", "Jacobian instr.", "entries", "Jacobian eval", "ns/instr"], tape_rows)}

## Simulation

A whole `Simulation::run`: consistent initialization, state selection, then IDA from 0 to
10 s with output every 0.01 s (1001 rows into a sink that discards them), rtol 1e-6,
default atol (1e-8 scaled by nominal values). Wall-clock time per run; n = 1000 runs once,
smaller sizes as often as Google Benchmark needs for about half a second. *Linear solver*
is the SUNDIALS linear solver of the Newton iteration (KLU sparse or dense LU); *Jacobian*
is the symbolic Jacobian tape or the engine's coloured finite differences of the residual
tape (columns sharing no row perturbed together). *Steps*, *residual
evals* (all of them, finite-difference ones included), *Jacobian evals* (iteration-matrix
setups) and *Newton iters* are IDA's counters for the last run; *unknowns* and *nonzeros*
are the size and nonzero count of the integrator's iteration matrix.

{table(["n", "linear solver", "Jacobian", "wall", "runs", "steps", "residual evals", "Jacobian evals", "Newton iters", "unknowns", "nonzeros"], sim_rows)}
{notes}
*Nonzeros* is the structural nonzero count of the iteration matrix for both solvers; the
dense solver nevertheless stores and factors all unknowns² entries, which is why it falls
behind so fast (LU is cubic in the unknowns).

### Where the time of a KLU + symbolic run goes

The tapes' share of a run, estimated as residual evaluations x one residual-tape call plus
Jacobian evaluations x one Jacobian-tape call (from the tables above). The rest is IDA,
KLU, the output tape for the 1001 rows and the engine's per-step bookkeeping (such as the
state-selection check); this benchmark does not break it down further.

{table(["n", "wall", "wall per step", "in tapes (est.)", "tape share"], share_rows)}

## How far to trust these numbers

- The machine is a shared 2-core virtual machine: other jobs (builds, tests of other
  engineers) may run at the same time. Runs minutes apart differed by up to 2x, on the
  tape timings as on the simulations (e.g. 0.71 s and 1.19 s for KLU + symbolic at
  n = 1000, at load averages 1.6 and 2.6). The load average at the start of the run is in
  the machine line above; a value near or above 2 means the numbers are inflated.
  Compare orders of magnitude and ratios within one
  run, not small differences between runs; rerun before concluding that a change helped.
- The step and evaluation counts depend only on the build and the model (they were
  identical across our reruns); the times do not.
- The Debian Google Benchmark library reports itself as a debug build; that concerns only
  the timing harness, the code measured is acausim's Release build.
- Finite-difference and symbolic Jacobians give slightly different Newton convergence, so
  their step counts can differ; the times then compare whole runs, not Jacobians alone.
"""
    here = os.path.dirname(os.path.abspath(src))
    text += compile_section(os.path.join(here, "compile.json"))
    text += scale_section([os.path.join(here, "scale_chain.json"), os.path.join(here, "scale_mass_chain.json")])
    text += cvode_section(os.path.join(here, "chain_cvode.json"))
    with open(dst, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
