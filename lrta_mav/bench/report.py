"""Summary table (Markdown) and the plots mirroring the paper's Figures 11, 12 and 13.

Everything here reads the rows of ``results.csv`` (see :mod:`lrta_mav.bench.log`) and writes
through :func:`lrta_mav.fsutil.write_atomic`. The paper's figures drawn beside ours are only the
numbers its text states (:mod:`lrta_mav.bench.paper`); its plots are not digitised.
"""

from __future__ import annotations

import io
import math
import os
import platform
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lrta_mav.bench import paper as P
from lrta_mav.fsutil import write_atomic

ALGORITHM_NAMES = {"lrta": "LRTA*", "nilrta": "NILRTA*", "astar": "A*"}


@dataclass(frozen=True)
class Group:
    """Aggregate of the runs of one (algorithm, n_targets, step).

    Attributes
    ----------
    algorithm, n_targets, step
        The setting.
    count : int
        Runs.
    mean_length, sem_length : float
        Mean path length and its standard error [R_t].
    mean_visits, mean_visits_to_best, median_visits : float
        Node visits (total, when the best path was found, median total).
    mean_search_s : float
        Mean time of a run's search [s] (the one-off preparation excluded).
    max_prepare_s : float
        Longest one-off preparation of a run (kernel loading, a table build for a new step size) [s].
    converged : float
        Fraction of runs with optimality proven.
    stopped : float
        Fraction stopped by a limit (``stopped:*``).
    """

    algorithm: str
    n_targets: int
    step: float
    count: int
    mean_length: float
    sem_length: float
    mean_visits: float
    mean_visits_to_best: float
    median_visits: float
    mean_search_s: float
    max_prepare_s: float
    converged: float
    stopped: float


def _mean(xs: Sequence[float]) -> float:
    return sum(xs) / len(xs) if xs else float("nan")


def _sem(xs: Sequence[float]) -> float:
    n = len(xs)
    if n < 2:
        return float("nan")
    m = _mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1) / n)


def _median(xs: Sequence[float]) -> float:
    s = sorted(xs)
    n = len(s)
    if not n:
        return float("nan")
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def _search_s(r: Mapping[str, Any]) -> float:
    v = r.get("search_time_s")
    return float(r["wall_time_s"]) if v is None or v == "" else float(v)


def aggregate(rows: Iterable[Mapping[str, Any]]) -> dict[tuple[str, int, float], Group]:
    """Group rows by ``(algorithm, n_targets, round(step, 4))``."""
    buckets: dict[tuple[str, int, float], list[Mapping[str, Any]]] = defaultdict(list)
    for r in rows:
        buckets[(str(r["algorithm"]), int(r["n_targets"]), round(float(r["step"]), 4))].append(r)
    out = {}
    for key, rs in sorted(buckets.items()):
        lengths = [float(r["length"]) for r in rs]
        visits = [float(r["node_visits"]) for r in rs]
        out[key] = Group(
            algorithm=key[0], n_targets=key[1], step=key[2], count=len(rs),
            mean_length=_mean(lengths), sem_length=_sem(lengths), mean_visits=_mean(visits),
            mean_visits_to_best=_mean([float(r["node_visits_to_best"]) for r in rs]),
            median_visits=_median(visits), mean_search_s=_mean([_search_s(r) for r in rs]),
            max_prepare_s=max(max(0.0, float(r["wall_time_s"]) - _search_s(r)) for r in rs),
            converged=_mean([1.0 if r["converged"] else 0.0 for r in rs]),
            stopped=_mean([1.0 if str(r["status"]).startswith("stopped") else 0.0 for r in rs]))
    return out


def complete_scenarios(rows: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """Only the rows of seeds that have a row for every (algorithm, targets, step) present.

    An interrupted sweep (scenario index outermost) leaves the last scenario done for some settings
    only; dropping it keeps every setting on the very same scenarios (paired comparisons).
    """
    combos = {(r["algorithm"], r["n_targets"], round(float(r["step"]), 4)) for r in rows}
    by_seed: dict[int, set[tuple[Any, Any, float]]] = defaultdict(set)
    for r in rows:
        by_seed[int(r["seed"])].add((r["algorithm"], r["n_targets"], round(float(r["step"]), 4)))
    keep = {seed for seed, have in by_seed.items() if have == combos}
    return [r for r in rows if int(r["seed"]) in keep]


def _fmt_int(x: float | None) -> str:
    if x is None or x != x:
        return "—"
    return f"{x:,.0f}"


def _fmt(x: float | None, digits: int = 3) -> str:
    if x is None or x != x:
        return "—"
    return f"{x:.{digits}f}"


def _pct(x: float | None, digits: int = 1) -> str:
    if x is None or x != x:
        return "—"
    return f"{100 * x:.{digits}f} %"


def _paper_visits(alg: str, n: int, step: float) -> P.PaperPoint | None:
    for p in P.PAPER_NODE_VISITS:
        if p.algorithm == alg and p.n_targets == n and abs(p.step - step) < 1e-9:
            return p
    return None


def headline(groups: Mapping[tuple[str, int, float], Group]) -> list[tuple[str, str, str]]:
    """Rows ``(figure, paper, ours)`` for the paper's headline figures (docs/BENCHMARKS.md) ("—": not measured)."""
    def g(alg: str, n: int, s: float) -> Group | None:
        return groups.get((alg, n, round(s, 4)))

    def visits(alg: str, n: int, s: float) -> str:
        x = g(alg, n, s)
        return "—" if x is None else f"{_fmt_int(x.mean_visits)} ({x.mean_search_s:.3g} s, n={x.count})"

    rows: list[tuple[str, str, str]] = []
    for p in P.PAPER_NODE_VISITS:
        if p.n_targets == 3 and p.step >= 0.4 and p.step != 0.4:
            continue  # the level-off is one statement; compare at 0.4 and report the range below
        paper_text = f"{_fmt_int(p.node_visits)}" + (f" ({p.time_s:g} s)" if p.time_s is not None else "")
        rows.append((f"{ALGORITHM_NAMES[p.algorithm]} mean node visits, {p.n_targets} targets, "
                     f"dpsi {p.step:.2f}", paper_text, visits(p.algorithm, p.n_targets, p.step)))
    for alg in ("lrta", "nilrta"):
        level = [x.mean_visits for k, x in groups.items() if k[0] == alg and k[1] == 3 and k[2] >= 0.4]
        if level:
            rows.append((f"{ALGORITHM_NAMES[alg]} mean node visits, 3 targets, dpsi 0.40-0.65 (range)",
                         "about 7,000", f"{_fmt_int(min(level))} to {_fmt_int(max(level))}"))

    def rise(alg: str, a: float, b: float) -> float | None:
        ga, gb = g(alg, 3, a), g(alg, 3, b)
        if ga is None or gb is None:
            return None
        return gb.mean_length / ga.mean_length - 1.0

    rows.append(("LRTA* mean length rise, dpsi 0.20 to 0.65", _pct(P.PAPER_LENGTH_RISE_020_065),
                 _pct(rise("lrta", 0.20, 0.65))))
    rows.append(("LRTA* mean length rise, dpsi 0.20 to 0.40", _pct(P.PAPER_LENGTH_RISE_020_040),
                 _pct(rise("lrta", 0.20, 0.40))))
    gl, gn = g("lrta", 3, 0.20), g("nilrta", 3, 0.20)
    excess = None if gl is None or gn is None else gn.mean_length / gl.mean_length - 1.0
    rows.append(("NILRTA* mean length over LRTA*'s, dpsi 0.20", _pct(P.PAPER_NILRTA_EXCESS_020),
                 _pct(excess)))
    for alg in ("lrta", "nilrta"):
        sel = [x for k, x in groups.items() if k[0] == alg and k[1] == 3]
        tot = sum(x.mean_visits * x.count for x in sel)
        best = sum(x.mean_visits_to_best * x.count for x in sel)
        share = None if not tot else 1.0 - best / tot
        rows.append((f"{ALGORITHM_NAMES[alg]} share of node visits after the best path "
                     "(3 targets, all steps)",
                     f"about {_pct(P.PAPER_SHARE_AFTER_BEST[alg], 0)}", _pct(share)))
    lr = g("lrta", 3, 0.20)
    rate = None if lr is None or not lr.mean_search_s else lr.mean_visits / lr.mean_search_s
    rows.append(("LRTA* node visits per second of search time, 3 targets, dpsi 0.20 (machine and code speed)",
                 "about 800,000 (8,000,000 in 10 s)", "—" if rate is None else f"{_fmt_int(rate)}"))
    return rows


def machine_description() -> str:
    """One line: CPU model, logical cores, OS, Python and the numeric libraries' versions."""
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    libs = []
    for name in ("numpy", "numba"):
        try:
            mod = __import__(name)
            libs.append(f"{name} {mod.__version__}")
        except ImportError:
            pass
    return (f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}, {', '.join(libs)}")


def summary_markdown(rows: Sequence[Mapping[str, Any]], *, command: str | None = None,
                     machine: str | None = None, notes: Sequence[str] = ()) -> str:
    """The summary: headline figures beside the paper's, then one table per series."""
    groups = aggregate(rows)
    out = ["# Benchmark summary (paper Section IV)", ""]
    if command:
        out += [f"Command: `{command}`", ""]
    if machine:
        out += [f"Machine: {machine}", ""]
    heur = sorted({str(r["heuristic"]) for r in rows})
    limits = sorted({str(r["time_limit_s"]) for r in rows})
    engines = sorted({str(r["engine"]) for r in rows})
    out += [f"Runs: {len(rows)}; heuristic(s): {', '.join(heur) or '—'}; time limit per run [s]: "
            f"{', '.join(limits) or '—'}; engine: {', '.join(engines) or '—'}.", ""]
    out += [*notes, ""] if notes else []
    from lrta_mav.planner.heuristics import ADMISSIBLE

    loose = [h for h in heur if h not in ADMISSIBLE]
    if loose:
        out += [f"Heuristic {', '.join(loose)} is not admissible (docs/PLANNER.md): for those runs 'converged' is the "
                "paper's stopping condition, not a proof of optimality, and lengths may exceed the tree optimum.",
                ""]
    out += ["## Headline figures: paper (Athlon XP 1.33 GHz, 2000 scenarios per setting) and ours", "",
            "| figure | paper | ours |", "|---|---|---|"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in headline(groups)]
    out += [""]
    for title, pick in (("Step-size series (3 targets): Figures 11 and 12", lambda k: k[1] == 3),
                        ("Target-count series (dpsi = 0.25): Figure 13", lambda k: abs(k[2] - 0.25) < 1e-9)):
        sel = {k: v for k, v in groups.items() if pick(k)}
        if not sel:
            continue
        out += [f"## {title}", "",
                "| algorithm | targets | dpsi | runs | mean length [R_t] | converged | stopped by limit "
                "| mean node visits | paper | mean visits to best | median visits | mean search [s] "
                "| max preparation [s] |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for (alg, n, s), x in sorted(sel.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2])):
            pp = _paper_visits(alg, n, s)
            out.append(f"| {ALGORITHM_NAMES.get(alg, alg)} | {n} | {s:.2f} | {x.count} | "
                       f"{_fmt(x.mean_length)} ± {_fmt(x.sem_length)} | {_pct(x.converged, 0)} | "
                       f"{_pct(x.stopped, 0)} | {_fmt_int(x.mean_visits)} | "
                       f"{_fmt_int(pp.node_visits) if pp else '—'} | {_fmt_int(x.mean_visits_to_best)} | "
                       f"{_fmt_int(x.median_visits)} | {x.mean_search_s:.4f} | {x.max_prepare_s:.3g} |")
        out += [""]
    out += ["`±` is the standard error of the mean. The paper's node visits are the figures its text "
            "states (Figure 12(a), 13(a)); it gives no absolute path lengths. Search times exclude the one-off "
            "preparation (loading the kernels, building the first-sensing table of a new step size), done "
            "before each run's search clock starts; \"max preparation\" is the longest of it (wall time less "
            "search time).", ""]
    return "\n".join(out)


def _save(fig: Any, path: Path) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    write_atomic(path, buf.getvalue())


#: Each algorithm's marker in the figures (distinct, so equal values stay distinguishable).
MARKERS = {"lrta": "o", "nilrta": "^", "astar": "s"}


def write_plots(rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str]) -> list[Path]:
    """Figures 11, 12 and 13 as PNG files in ``out_dir``; returns the paths written.

    A figure whose series has fewer than two points (step sizes, target counts) is not written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = aggregate(rows)
    out = Path(out_dir)
    written: list[Path] = []
    algs = [a for a in ("lrta", "nilrta", "astar") if any(k[0] == a for k in groups)]
    colors = {"lrta": "tab:blue", "nilrta": "tab:orange", "astar": "tab:green"}

    def series(alg: str, pick: Any, xkey: int) -> tuple[list[float], list[Group]]:
        sel = sorted(((k[xkey], v) for k, v in groups.items() if k[0] == alg and pick(k)))
        return [float(x) for x, _ in sel], [v for _, v in sel]

    def step_pick(k: tuple[str, int, float]) -> bool:
        return k[1] == 3
    if len({k[2] for k in groups if step_pick(k)}) >= 2:  # a curve needs two step sizes
        # Figure 11: mean path length vs step size.
        fig, ax = plt.subplots(figsize=(6, 4))
        # where two algorithms give the same mean they would hide each other: shift each series a
        # little along the x axis and give each its own marker
        width = 0.004 * (len(algs) - 1)
        for i, alg in enumerate(algs):
            xs, gs = series(alg, step_pick, 2)
            if xs:
                dx = -width / 2 + i * 0.004 if len(algs) > 1 else 0.0
                ax.errorbar([x + dx for x in xs], [g.mean_length for g in gs], yerr=[g.sem_length for g in gs],
                            marker=MARKERS[alg], mfc="white" if alg == "lrta" else None, color=colors[alg],
                            capsize=3, label=f"{ALGORITHM_NAMES[alg]} (ours)")
        base = groups.get(("lrta", 3, 0.2))
        if base is not None:
            m = base.mean_length
            ax.plot([0.2, 0.4, 0.65],
                    [m, m * (1 + P.PAPER_LENGTH_RISE_020_040), m * (1 + P.PAPER_LENGTH_RISE_020_065)],
                    "s", mfc="none", color="k", ms=9, label="paper LRTA* (stated rise, anchored at our 0.20)")
            ax.plot([0.2], [m * (1 + P.PAPER_NILRTA_EXCESS_020)], "D", mfc="none", color="tab:red", ms=9,
                    label="paper NILRTA* at 0.20 (+3.8 %)")
        ax.set_xlabel("step size dpsi [rad] (series shifted by 0.004 rad apart to stay visible)"
                      if len(algs) > 1 else "step size dpsi [rad]")
        ax.set_ylabel("mean path length [R_t]")
        ax.set_title("Fig. 11: mean path length vs step size (3 targets)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        p = out / "fig11_path_length.png"
        _save(fig, p)
        plt.close(fig)
        written.append(p)

        # Figure 12: node visits, (a) total and (b) to best, log scale.
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for panel, (ax, attr, title) in enumerate(zip(
                axes, ("mean_visits", "mean_visits_to_best"),
                ("(a) total node visits", "(b) node visits until the best path"), strict=True)):
            for alg in algs:
                xs, gs = series(alg, step_pick, 2)
                if xs:
                    ax.plot(xs, [max(getattr(g, attr), 1.0) for g in gs], "-", marker=MARKERS[alg],
                            color=colors[alg], label=f"{ALGORITHM_NAMES[alg]} (ours)")
                pts = [pp for pp in P.PAPER_NODE_VISITS if pp.algorithm == alg and pp.n_targets == 3]
                if pts:
                    scale = 1.0 if panel == 0 else 1.0 - P.PAPER_SHARE_AFTER_BEST[alg]
                    label = "paper (text)" if panel == 0 else "paper (text: total x share before best)"
                    ax.plot([pp.step for pp in pts], [pp.node_visits * scale for pp in pts], "s", mfc="none",
                            ms=9, color=colors[alg], label=f"{ALGORITHM_NAMES[alg]} {label}")
            ax.set_yscale("log")
            ax.set_xlabel("step size dpsi [rad]")
            ax.set_title(title)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        axes[0].set_ylabel("mean node visits")
        fig.suptitle("Fig. 12: running time in node visits (3 targets)")
        p = out / "fig12_node_visits.png"
        _save(fig, p)
        plt.close(fig)
        written.append(p)

    def tgt_pick(k: tuple[str, int, float]) -> bool:
        return abs(k[2] - P.PAPER_TARGET_SERIES_STEP) < 1e-9
    if len({k[1] for k in groups if tgt_pick(k)}) >= 2:  # a curve needs two target counts
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for alg in algs:
            xs, gs = series(alg, tgt_pick, 1)
            if xs:
                axes[0].plot(xs, [max(g.mean_visits, 1.0) for g in gs], "-", marker=MARKERS[alg], color=colors[alg],
                             label=f"{ALGORITHM_NAMES[alg]} total (ours)")
                axes[0].plot(xs, [max(g.mean_visits_to_best, 1.0) for g in gs], "--", marker=MARKERS[alg],
                             color=colors[alg], alpha=0.6, label=f"{ALGORITHM_NAMES[alg]} to best (ours)")
                dx = (algs.index(alg) - (len(algs) - 1) / 2) * 0.06
                axes[1].errorbar([x + dx for x in xs], [g.mean_length for g in gs], yerr=[g.sem_length for g in gs],
                                 marker=MARKERS[alg], mfc="white" if alg == "lrta" else None, color=colors[alg],
                                 capsize=3, label=f"{ALGORITHM_NAMES[alg]} (ours)")
            pts = [pp for pp in P.PAPER_NODE_VISITS if pp.algorithm == alg and pp.n_targets != 3]
            if pts:
                axes[0].plot([pp.n_targets for pp in pts], [pp.node_visits for pp in pts], "s", mfc="none",
                             ms=9, color=colors[alg], label=f"{ALGORITHM_NAMES[alg]} paper (text)")
        axes[0].set_yscale("log")
        axes[0].set_title("(a) node visits")
        axes[0].set_ylabel("mean node visits")
        axes[1].set_title("(b) mean path length (the paper states no values; series shifted 0.06 apart)")
        axes[1].set_ylabel("mean path length [R_t]")
        for ax in axes:
            ax.set_xlabel("number of targets")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        fig.suptitle("Fig. 13: effect of the number of targets (dpsi = 0.25)")
        p = out / "fig13_targets.png"
        _save(fig, p)
        plt.close(fig)
        written.append(p)
    return written


def write_report(rows: Sequence[Mapping[str, Any]], out_dir: str | os.PathLike[str], *,
                 command: str | None = None, notes: Sequence[str] = ()) -> list[Path]:
    """``summary.md`` plus the plots; returns the files written."""
    out = Path(out_dir)
    summary = out / "summary.md"
    write_atomic(summary, summary_markdown(rows, command=command, machine=machine_description(), notes=notes))
    return [summary, *write_plots(rows, out)]
