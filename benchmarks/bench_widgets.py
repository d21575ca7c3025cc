"""Benchmark: how long one change of an explorer's control takes, until plan and figure are new.

For each explorer of :mod:`walklib.widgets` and each of its controls, the script sets the
control's ``.value`` from Python (what a browser's change does in the kernel, minus the network)
to a cycle of values, R times, and times each assignment: it returns only when the plan is made,
the figure redrawn and the PNG in the widget replaced. It reports min, median and max (ms) and
how many changes needed a full redraw of the figure (the others redraw only the changed lines
over a saved background).

Side by side, in the same process, a **baseline** does what a straightforward explorer would:
for every change, plan, draw a new figure with the same ``walklib.plotting`` functions and
``savefig`` it to PNG (constrained layout, no blitting).

The explorers' requirement (issue 9): every change <= 100 ms.

Run from the project root::

    .venv/bin/python benchmarks/bench_widgets.py            # R = 15 changes per control
    .venv/bin/python benchmarks/bench_widgets.py --quick    # R = 5
    .venv/bin/python benchmarks/bench_widgets.py --json out.json
"""
from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the other benchmarks

import argparse
import gc
import io
import itertools
import json
import math
import platform
import statistics
import sys
import time

import matplotlib

matplotlib.use("Agg")

import casadi  # noqa: E402
import ipywidgets  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import walklib  # noqa: E402
from walklib import plan  # noqa: E402
from walklib.io.datasets import human_matrix  # noqa: E402
from walklib.plotting.comparison import plot_model_vs_human  # noqa: E402
from walklib.plotting.explorers import plot_horizon_explorer, plot_plan_panels  # noqa: E402
from walklib.widgets import DataExplorer, HorizonExplorer, TerrainExplorer  # noqa: E402
from walklib.widgets._base import DPI  # noqa: E402

LIMIT_MS = 100.0


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return 1e3 * (time.perf_counter() - start)


def timed_both(fn) -> tuple[float, float]:
    """Wall and CPU time (ms) of ``fn()``. CPU time counts only this process's work, so it is
    what the wall time would be on an idle machine (the explorers never wait on I/O)."""
    wall, cpu = time.perf_counter(), time.process_time()
    fn()
    return 1e3 * (time.perf_counter() - wall), 1e3 * (time.process_time() - cpu)


def stats(times) -> dict:
    return {"min": min(times), "median": statistics.median(times), "max": max(times),
            "n": len(times)}


# --- baselines: re-plan, draw a new figure, savefig -----------------------------------------------
def _png(fig) -> bytes:
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=DPI)
    plt.close(fig)
    return out.getvalue()


def baseline_terrain(explorer: TerrainExplorer) -> bytes:
    last = explorer.plan  # the explorer's last good setting
    p = plan(last.terrain, last.walker, strategy=last.strategy, horizon=last.horizon)
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7.2, 6.6), constrained_layout=True)
    plot_plan_panels(p, axes)
    return _png(fig)


def baseline_horizon(explorer: HorizonExplorer) -> bytes:
    fig, axes = plt.subplots(2, 2, figsize=(8.4, 6.2), constrained_layout=True)
    plot_horizon_explorer(explorer.table, explorer.plans, explorer.controls["horizon"].value, axes)
    return _png(fig)


def baseline_data(explorer: DataExplorer) -> bytes:
    terrain = explorer.controls["terrain"].value
    model = plan(terrain).steps.stride_speed.to_numpy()
    walklib.human.model_vs_human.model_human_correlation(terrain, model)
    speeds, i = human_matrix(terrain)
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 5.2), constrained_layout=True)
    plot_model_vs_human(model, speeds, i, axes=axes)
    return _png(fig)


# --- the cases ------------------------------------------------------------------------------------
def cases():
    """(explorer name, control, explorer factory, values to cycle through, baseline)."""
    te = lambda: TerrainExplorer("P")  # noqa: E731
    te_h = lambda: TerrainExplorer("P", strategy="horizon")  # noqa: E731
    heights = [f"0.05, {h:.3f}, 0.05, 0" for h in np.linspace(0.06, 0.14, 5)]
    return [
        ("TerrainExplorer", "strategy", te, ["reactive", "tight", "horizon", "min-work"],
         baseline_terrain),
        ("TerrainExplorer", "horizon", te_h, [4, 6, 8, 10, 12, 16], baseline_terrain),
        ("TerrainExplorer", "speed", te, [1.3, 1.4, 1.5, 1.6, 1.7], baseline_terrain),
        ("TerrainExplorer", "step_length", te, [0.7, 0.75, 0.8, 0.85], baseline_terrain),
        ("TerrainExplorer", "height_4 (+/- 5 mm)", te, [0.23, 0.235, 0.23, 0.225],
         baseline_terrain),
        ("TerrainExplorer", "terrain (preset)", te, ["U", "C1", "D&UD", "P"], baseline_terrain),
        ("TerrainExplorer", "heights (text)", te, heights, baseline_terrain),
        ("TerrainExplorer", "strategy none (error shown)", te, ["none", "min-work"],
         baseline_terrain),
        ("HorizonExplorer", "horizon", lambda: HorizonExplorer("P"), list(range(2, 22)),
         baseline_horizon),
        ("DataExplorer", "terrain", lambda: DataExplorer(), ["D", "P", "C1", "U"], baseline_data),
        ("DataExplorer", "subject", lambda: DataExplorer("C2"), [1, 5, "all", 9], baseline_data),
    ]


def _full_collections() -> int:
    return gc.get_stats()[2]["collections"]


def run(repeats: int) -> list[dict]:
    rows = []
    for name, control, make, values, baseline in cases():
        ipywidgets.Widget.close_all()   # each case starts as a fresh session would
        gc.collect()
        start = time.perf_counter()
        explorer = make()
        build = 1e3 * (time.perf_counter() - start)
        key = control.split(" ")[0]
        widget = explorer.controls[key]
        draws_before = explorer.image.full_draws
        times, cpu, errors, pauses = [], [], 0, []
        for value in itertools.islice(itertools.cycle(values), repeats):
            collections = _full_collections()
            wall, used = timed_both(lambda: setattr(widget, "value", value))
            times.append(wall)
            cpu.append(used)
            errors += bool(explorer.message.value)
            if _full_collections() > collections:   # Python's full garbage collection ran
                pauses.append(round(wall, 1))
        full_draws = explorer.image.full_draws - draws_before
        base = [timed_both(lambda: baseline(explorer)) for _ in range(max(3, repeats // 3))]
        rows.append({"explorer": name, "control": control, "construct_ms": build, **stats(times),
                     "cpu_median": statistics.median(cpu), "cpu_max": max(cpu),
                     "full_draws": full_draws, "errors_shown": errors, "times": times, "cpu": cpu,
                     "gc_pauses": pauses,
                     "baseline_median": statistics.median(b[0] for b in base),
                     "baseline_min": min(b[0] for b in base),
                     "baseline_cpu_median": statistics.median(b[1] for b in base)})
    return rows


def machine() -> str:
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                if line.startswith("model name")), platform.processor()) if os.path.exists(
        "/proc/cpuinfo") else platform.processor()
    return (f"Machine: {os.cpu_count()} CPUs ({cpu}), Python {platform.python_version()}, "
            f"matplotlib {matplotlib.__version__}, ipywidgets {ipywidgets.__version__}, "
            f"CasADi {casadi.__version__}, walklib {walklib.__version__}; 1-min load average at "
            f"start {load:.2f} (other processes share the CPUs)")


def markdown(rows, repeats) -> str:
    lines = [machine(), "",
             f"Each control set R = {repeats} times (cycling through its values); times in ms from "
             "the assignment to its return (plan made, figure redrawn, PNG in the widget); CPU = "
             "this process's CPU time for the same change (its wall time on an idle machine). "
             f"Limit: {LIMIT_MS:.0f} ms; 'CPU' in the limit column: the wall max exceeded it, the "
             "CPU max did not (other processes held the CPUs). Baseline: re-plan and savefig a "
             "new figure per change.", "",
             "| explorer | control | wall min | wall median | wall max | CPU median | CPU max "
             "| max <= 100 ms | full redraws | errors shown | baseline wall median | baseline CPU "
             "median | explorer made in | changes with a full GC (ms) |",
             "|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        ok = "yes" if r["max"] <= LIMIT_MS else ("CPU" if r["cpu_max"] <= LIMIT_MS else "no")
        lines.append(f"| {r['explorer']} | {r['control']} | {r['min']:.1f} | {r['median']:.1f} | "
                     f"{r['max']:.1f} | {r['cpu_median']:.1f} | {r['cpu_max']:.1f} | {ok} | "
                     f"{r['full_draws']}/{r['n']} | {r['errors_shown']} | "
                     f"{r['baseline_median']:.1f} | {r['baseline_cpu_median']:.1f} | "
                     f"{r['construct_ms']:.0f} | {', '.join(map(str, r['gc_pauses'])) or '-'} |")
    return "\n".join(lines)


# --- construction: the explorer of a long terrain ---------------------------------------------------
CONSTRUCTION_LIMIT_S = 2.0


def baseline_warm_up(terrain) -> None:
    """Issue 9's warm-up, which the explorer did when made: every strategy, every horizon 1..N
    and every preset planned once (what made n = 400 take more than 390 s)."""
    from walklib import STRATEGIES, Terrain
    from walklib.widgets.terrain_explorer import PRESETS
    settings = [(terrain, s, None) for s in STRATEGIES if s != "horizon"]
    settings += [(terrain, "horizon", m) for m in range(1, len(terrain) + 1)]
    settings += [(Terrain.named(name), "min-work", None) for name in PRESETS]
    for where, strategy, horizon in settings:
        try:
            plan(where, strategy=strategy, horizon=horizon)
        except (walklib.PlanError, ValueError):
            pass


def construction(sizes=(25, 100, 400), baseline_up_to: int = 25) -> list[dict]:
    """Seconds to make ``TerrainExplorer([0.05] * n)`` (solver caches emptied first), and the
    baseline's warm-up on the same terrain for n <= ``baseline_up_to``."""
    from walklib import Terrain
    from walklib.planning import nlp
    rows = []
    for n in sizes:
        nlp.CACHE.clear()       # the solvers of this window shape are built inside the timing
        gc.collect()
        start = time.perf_counter()
        TerrainExplorer([0.05] * n)
        new = time.perf_counter() - start
        old = float("nan")
        if n <= baseline_up_to:
            start = time.perf_counter()
            baseline_warm_up(Terrain.from_heights([0.05] * n))
            old = new + time.perf_counter() - start
        rows.append({"n": n, "new_s": new, "baseline_s": old})
    return rows


def horizon_construction(sizes=(25, 100, 400)) -> list[dict]:
    """Seconds to make ``HorizonExplorer(Terrain.from_heights([0.05] * n))`` now (the first
    view: every horizon if the sweep is short, else ``FIRST_VIEW_HORIZONS``) and as before
    (the baseline: every horizon 2 .. 30 planned when made, ``EAGER_SWEEP_STEPS`` set to
    infinity), solver caches emptied before each."""
    from walklib import Terrain
    from walklib.planning import nlp
    from walklib.widgets import horizon_explorer
    rows = []
    eager = horizon_explorer.EAGER_SWEEP_STEPS
    for n in sizes:
        terrain = Terrain.from_heights([0.05] * n)
        row = {"n": n}
        for key, limit in (("baseline_s", math.inf), ("new_s", eager)):
            horizon_explorer.EAGER_SWEEP_STEPS = limit
            try:
                nlp.CACHE.clear()
                ipywidgets.Widget.close_all()
                gc.collect()
                start = time.perf_counter()
                explorer = HorizonExplorer(terrain)
                row[key] = time.perf_counter() - start
                row[key.replace("_s", "_horizons")] = len(explorer.plans) - 1
                start = time.perf_counter()      # a horizon the first view has not planned
                explorer.controls["horizon"].value = 12
                row[key.replace("_s", "_m12_s")] = time.perf_counter() - start
            finally:
                horizon_explorer.EAGER_SWEEP_STEPS = eager
        rows.append(row)
    return rows


def construction_markdown(rows, horizon_rows=()) -> str:
    lines = ["| uneven footfalls n | TerrainExplorer made (s) | baseline warm-up added (s) |",
             "|---|---|---|"]
    for r in rows:
        old = "not run (issue 15: 16.8 s at n = 100, > 390 s at n = 400)" if (
            r["baseline_s"] != r["baseline_s"]) else f"{r['baseline_s']:.2f}"
        lines.append(f"| {r['n']} | {r['new_s']:.2f} | {old} |")
    if horizon_rows:
        lines += ["", "| uneven footfalls n | HorizonExplorer made (s) | horizons planned | "
                  "then m = 12 (s) | baseline: every horizon when made (s) | horizons planned | "
                  "then m = 12 (s) |", "|---|---|---|---|---|---|---|"]
        for r in horizon_rows:
            lines.append(f"| {r['n']} | {r['new_s']:.2f} | {r['new_horizons']} | "
                         f"{r['new_m12_s']:.2f} | {r['baseline_s']:.2f} | "
                         f"{r['baseline_horizons']} | {r['baseline_m12_s']:.2f} |")
    lines.append(f"\nLimit: n = 400 made within {CONSTRUCTION_LIMIT_S:.0f} s.")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="R = 5 changes per control")
    parser.add_argument("--repeats", type=int, default=None,
                        help="changes per control (default 15)")
    parser.add_argument("--json", metavar="PATH", help="also write all numbers as JSON")
    parser.add_argument("--construction", action="store_true",
                        help="only time making TerrainExplorer and HorizonExplorer for "
                        "n = 25, 100, 400 footfalls")
    args = parser.parse_args(argv)
    if args.construction:
        print(construction_markdown(construction(), horizon_construction()))
        return 0
    repeats = args.repeats or (5 if args.quick else 15)
    if not os.environ.get("WALKLIB_DATA_DIR"):
        print("WALKLIB_DATA_DIR is not set: DataExplorer needs the data (make bench sets it).",
              file=sys.stderr)
    rows = run(repeats)
    text = markdown(rows, repeats)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "markdown": text}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
