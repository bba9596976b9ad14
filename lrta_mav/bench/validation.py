"""The paper's validation (its Figure 10): the tree against a brute-force Dubins search, and the footprint's benefit.

Pin-point sensing shrinks the footprint to a small square (side ``pin_size``), so a node of the
path must come within ``pin_size / 2`` (along and across) of every target. Its tree optimum is
compared with the shortest continuous path through the targets: every visiting order, sampled
pass-through headings at each target, the six Dubins words between consecutive poses. Two such
references are computed: exactly through the targets, and through any of a grid of points from
which the same pin-point footprint senses the target. The second is the like-for-like one: with
closely spaced targets, passing 0.05 R_t beside a target instead of over it can save a whole
turn, so the exact reference is not a lower bound of the tree. For a fixed order the minimum over
all pose combinations is found exactly by dynamic programming over the targets (the same minimum
as enumerating the ``m ** n`` combinations of ``m`` candidate poses, in ``n m^2``).

The footprint benefit is the saving of the paper footprint's tree optimum over the fly-over path
(the pin-point tree optimum, and the Dubins fly-over length), reported as a distribution.
"""

from __future__ import annotations

import dataclasses
import io
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lrta_mav.bench.scenarios import paper_scenario, scenario_seed
from lrta_mav.dubins import shortest_lengths
from lrta_mav.planner.scenario import Footprint, Scenario


@dataclass(frozen=True)
class FlyOver:
    """The brute-force continuous fly-over path.

    Attributes
    ----------
    length : float
        Shortest length found [scenario length unit].
    order : tuple of int
        Target visiting order of that path.
    poses : tuple of (x, y, psi)
        Pass-through pose at each target of ``order`` [length units, rad clockwise from North].
    """

    length: float
    order: tuple[int, ...]
    poses: tuple[tuple[float, float, float], ...]


def _pass_poses(tx: float, ty: float, h: np.ndarray, tolerance: float, offsets: int) -> np.ndarray:
    """Candidate pass-through poses at one target, shape (offsets**2 * len(h), 3).

    Offsets are taken in the vehicle frame (along, cross) so that every candidate senses the target
    with a square footprint of half side ``tolerance``.
    """
    g = np.linspace(-tolerance, tolerance, offsets) if offsets > 1 else np.zeros(1)
    along, cross, psi = (a.ravel() for a in np.meshgrid(g, g, h, indexing="ij"))
    # target = vehicle + along * (sin psi, cos psi) + cross * (cos psi, -sin psi)
    x = tx - along * np.sin(psi) - cross * np.cos(psi)
    y = ty - along * np.cos(psi) + cross * np.sin(psi)
    return np.stack([x, y, psi], axis=1)


def flyover_dubins(scenario: Scenario, headings: int = 72, *, tolerance: float = 0.0, offsets: int = 3
                   ) -> FlyOver:
    """Shortest Dubins path from the start pose through every target (brute force, DP over targets).

    Parameters
    ----------
    scenario : Scenario
        Start pose, targets and turn radius (the footprint is ignored).
    headings : int
        Pass-through headings sampled uniformly in ``[0, 2 pi)`` at each target.
    tolerance : float
        0: pass exactly through each target. Otherwise the path need only pass through a point a
        square footprint of half side ``tolerance`` would sense the target from, sampled on an
        ``offsets x offsets`` grid of (along, cross) offsets [length units].
    offsets : int
        Grid points per axis of the tolerance square (ignored when ``tolerance`` is 0).

    Returns
    -------
    FlyOver
        The best over every order and candidate pose combination.

    Raises
    ------
    ValueError
        ``headings < 1`` or more than 8 targets (``n!`` orders).
    """
    n = scenario.n_targets
    if headings < 1:
        raise ValueError(f"headings must be >= 1 (got {headings!r})")
    if n > 8:
        raise ValueError(f"brute force over every order is limited to 8 targets (got {n})")
    r = scenario.turn_radius
    h = np.arange(headings) * (2.0 * math.pi / headings)
    k = offsets if tolerance > 0 else 1
    cand = [_pass_poses(tx, ty, h, tolerance, k) for tx, ty in scenario.targets]
    m = cand[0].shape[0]
    s = scenario.start
    first = [shortest_lengths(s.x, s.y, s.heading, c[:, 0], c[:, 1], c[:, 2], r) for c in cand]
    legs = {(i, j): shortest_lengths(cand[i][:, 0, None], cand[i][:, 1, None], cand[i][:, 2, None],
                                     cand[j][None, :, 0], cand[j][None, :, 1], cand[j][None, :, 2], r)
            for i in range(n) for j in range(n) if i != j}
    best = FlyOver(math.inf, (), ())
    cols = np.arange(m)
    for order in itertools.permutations(range(n)):
        cost = first[order[0]]
        back = []
        for a, b in itertools.pairwise(order):
            total = cost[:, None] + legs[(a, b)]
            back.append(np.argmin(total, axis=0))
            cost = total[back[-1], cols]
        kbest = int(np.argmin(cost))
        if cost[kbest] < best.length:
            idx = [kbest]
            for bp in reversed(back):
                idx.append(int(bp[idx[-1]]))
            idx.reverse()
            poses = tuple((float(cand[o][i, 0]), float(cand[o][i, 1]), float(cand[o][i, 2]))
                          for o, i in zip(order, idx, strict=True))
            best = FlyOver(float(cost[kbest]), tuple(order), poses)
    return best


def pinpoint(scenario: Scenario, pin_size: float) -> Scenario:
    """``scenario`` with a square pin-point footprint of side ``pin_size`` [length units]."""
    return dataclasses.replace(scenario, footprint=Footprint(pin_size, pin_size))


@dataclass(frozen=True)
class ValidationRow:
    """One scenario and step of the validation.

    Lengths in the scenario's unit (R_t); a tree length is None where the search did not prove its
    optimum within the time limit.

    Attributes
    ----------
    dubins_exact : float
        Brute-force Dubins through the targets exactly.
    dubins_pin : float
        Brute-force Dubins through points the pin-point footprint senses each target from.
    pin_tree : float or None
        Tree optimum with the pin-point footprint.
    paper_tree : float or None
        Tree optimum with the scenario's (paper) footprint.
    """

    seed: int
    n_targets: int
    step: float
    dubins_exact: float
    dubins_pin: float
    pin_tree: float | None
    paper_tree: float | None

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def validate_scenario(seed: int, n_targets: int, step: float, *, pin_size: float = 0.1, headings: int = 72,
                      offsets: int = 3, algorithm: str = "astar", time_limit_s: float | None = 10.0,
                      solve: Callable[..., Any] | None = None) -> ValidationRow:
    """Pin-point and paper-footprint tree optima and the two Dubins fly-overs of one scenario."""
    from lrta_mav.planner.result import Limits

    if solve is None:
        from lrta_mav.planner import solve as solve_
        solve = solve_
    sc = paper_scenario(seed, n_targets, step)
    exact = flyover_dubins(sc, headings)
    tolerant = flyover_dubins(sc, headings, tolerance=pin_size / 2, offsets=offsets)
    limits = Limits(time_s=time_limit_s)
    pin = solve(pinpoint(sc, pin_size), algorithm=algorithm, limits=limits)
    paper = solve(sc, algorithm=algorithm, limits=limits)
    return ValidationRow(seed=seed, n_targets=n_targets, step=step, dubins_exact=exact.length,
                         dubins_pin=tolerant.length, pin_tree=pin.length if pin.converged else None,
                         paper_tree=paper.length if paper.converged else None)


def run_validation(scenarios: int, steps: Sequence[float], n_targets: int = 3, seed: int = 1, **kwargs: Any
                   ) -> list[ValidationRow]:
    """:func:`validate_scenario` for scenarios ``seed .. seed + scenarios - 1`` at every step."""
    return [validate_scenario(scenario_seed(seed, i), n_targets, s, **kwargs)
            for s in steps for i in range(scenarios)]


@dataclass(frozen=True)
class Distribution:
    """Summary of a sample: count, mean, worst (max), quantiles."""

    n: int
    mean: float
    median: float
    p10: float
    p90: float
    min: float
    max: float

    @staticmethod
    def of(xs: Sequence[float]) -> Distribution:
        a = np.asarray(xs, dtype=float)
        if a.size == 0:
            nan = float("nan")
            return Distribution(0, nan, nan, nan, nan, nan, nan)
        return Distribution(int(a.size), float(a.mean()), float(np.median(a)), float(np.quantile(a, 0.1)),
                            float(np.quantile(a, 0.9)), float(a.min()), float(a.max()))


def summarise(rows: Sequence[ValidationRow]) -> dict[str, dict[float | str, Distribution]]:
    """Distributions per step and overall.

    Keys: ``ratio_pin`` (pin tree / Dubins through the pin footprint: the like-for-like test),
    ``ratio_exact`` (pin tree / Dubins exactly through the targets), ``saving_vs_pin`` (``1 -
    paper tree / pin tree``), ``saving_vs_dubins`` (``1 - paper tree / exact Dubins``) and
    ``unproven`` (one value: the count of rows with a tree optimum not proven).
    """
    keys = ("ratio_pin", "ratio_exact", "saving_vs_pin", "saving_vs_dubins", "unproven")
    out: dict[str, dict[float | str, Distribution]] = {k: {} for k in keys}
    steps: list[float | str] = sorted({r.step for r in rows})
    for key in [*steps, "all"]:
        sel = [r for r in rows if key == "all" or r.step == key]
        out["ratio_pin"][key] = Distribution.of([r.pin_tree / r.dubins_pin for r in sel
                                                 if r.pin_tree is not None and r.dubins_pin > 0])
        out["ratio_exact"][key] = Distribution.of([r.pin_tree / r.dubins_exact for r in sel
                                                   if r.pin_tree is not None and r.dubins_exact > 0])
        out["saving_vs_pin"][key] = Distribution.of([1 - r.paper_tree / r.pin_tree for r in sel
                                                     if r.paper_tree is not None and r.pin_tree])
        out["saving_vs_dubins"][key] = Distribution.of([1 - r.paper_tree / r.dubins_exact for r in sel
                                                        if r.paper_tree is not None and r.dubins_exact > 0])
        unproven = sum(1 for r in sel if r.pin_tree is None or r.paper_tree is None)
        out["unproven"][key] = Distribution.of([float(unproven)])
    return out


def _label(k: float | str) -> str:
    return f"{k:.2f}" if isinstance(k, float) else str(k)


def markdown(rows: Sequence[ValidationRow], *, pin_size: float, headings: int, offsets: int = 3,
             command: str | None = None) -> str:
    """The validation report as Markdown."""
    s = summarise(rows)
    lines = ["# Validation (paper Figure 10)", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    lines += [
        f"Pin-point footprint: a `{pin_size:g} x {pin_size:g}` R_t square. Dubins brute force: every order x "
        f"{headings} pass-through headings per target x the six words, dynamic programming over the targets; "
        f"'through the pin footprint' also tries a {offsets} x {offsets} grid of positions from which the "
        "pin-point footprint senses the target. Ratios use only scenarios whose tree optima were proven "
        "(exact search within the time limit).", "",
        "## Pin-point tree optimum over brute-force Dubins (paper: 1.005 on its example)", "",
        "| dpsi | runs | vs Dubins through pin footprint: mean | median | worst (max) | min "
        "| vs Dubins exactly through targets: mean | worst | unproven |",
        "|---|---|---|---|---|---|---|---|---|"]
    keys: list[float | str] = [k for k in s["ratio_pin"] if k != "all"] + ["all"]
    for k in keys:
        d, e = s["ratio_pin"][k], s["ratio_exact"][k]
        lines.append(f"| {_label(k)} | {d.n} | {d.mean:.4f} | {d.median:.4f} | {d.max:.4f} | {d.min:.4f} | "
                     f"{e.mean:.4f} | {e.max:.4f} | {int(s['unproven'][k].mean)} |")
    lines += ["", "## Footprint benefit: saving of the paper footprint (1.2 x 0.5) over the fly-over path "
              "(paper: 33 % on its example)", "",
              "| dpsi | fly-over path | runs | mean | median | p10 | p90 | min | max |",
              "|---|---|---|---|---|---|---|---|---|"]
    for k in keys:
        for name, key in (("pin-point tree", "saving_vs_pin"), ("Dubins exactly through", "saving_vs_dubins")):
            d = s[key][k]
            lines.append(f"| {_label(k)} | {name} | {d.n} | {100 * d.mean:.1f} % | {100 * d.median:.1f} % | "
                         f"{100 * d.p10:.1f} % | {100 * d.p90:.1f} % | {100 * d.min:.1f} % | {100 * d.max:.1f} % |")
    lines += [""]
    return "\n".join(lines)


def _footprint_corners(x: float, y: float, psi: float, length: float, width: float) -> np.ndarray:
    hl, hw = length / 2, width / 2
    pts = []
    for a, c in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw), (hl, hw)):
        pts.append((x + a * math.sin(psi) + c * math.cos(psi), y + a * math.cos(psi) - c * math.sin(psi)))
    return np.array(pts)


def write_plots(rows: Sequence[ValidationRow], out_dir: str | Path, *, example_seed: int = 1,
                example_step: float = 0.2, n_targets: int = 3, pin_size: float = 0.1, headings: int = 36,
                time_limit_s: float | None = 10.0) -> list[Path]:
    """``fig10_example.png`` (one scenario, like the paper's Figure 10) and ``fig10_distributions.png``.

    Returns the files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from lrta_mav.dubins import shortest_path
    from lrta_mav.fsutil import write_atomic
    from lrta_mav.planner import solve
    from lrta_mav.planner.result import Limits
    from lrta_mav.planner.tree import replay_moves

    out = Path(out_dir)
    written = []

    def save(fig: Any, name: str) -> None:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
        plt.close(fig)
        write_atomic(out / name, buf.getvalue())
        written.append(out / name)

    sc = paper_scenario(example_seed, n_targets, example_step)
    pin_sc = pinpoint(sc, pin_size)
    fly = flyover_dubins(sc, headings)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
    chain = [(sc.start.x, sc.start.y, sc.start.heading), *fly.poses]
    dub = np.vstack([shortest_path(a, b, sc.turn_radius).sample(0.02) for a, b in itertools.pairwise(chain)])
    for ax, scen, title in ((axes[0], pin_sc, f"(a) pin-point footprint {pin_size:g} x {pin_size:g}"),
                            (axes[1], sc, "(b) paper footprint 1.2 x 0.5")):
        res = solve(scen, algorithm="astar", limits=Limits(time_s=time_limit_s))
        rep = replay_moves(scen, res.moves)
        ax.plot(dub[:, 0], dub[:, 1], "--", color="grey", lw=1.2,
                label=f"Dubins exactly through the targets ({fly.length:.2f} R_t)")
        ax.plot(rep.poses[:, 0], rep.poses[:, 1], ".-", color="tab:blue", ms=3, lw=1.2,
                label=f"tree optimum ({res.length:.2f} R_t{'' if res.converged else ', unproven'})")
        for d in sorted({d for d in rep.first_sensed_depth if d is not None}):
            x, y, psi = (float(v) for v in rep.poses[d])
            c = _footprint_corners(x, y, psi, scen.footprint.length, scen.footprint.width)
            ax.fill(c[:, 0], c[:, 1], color="tab:green", alpha=0.25)
        tx = [t[0] for t in sc.targets]
        ty = [t[1] for t in sc.targets]
        ax.plot(tx, ty, "x", color="tab:red", ms=9, mew=2, label="targets")
        ax.plot([sc.start.x], [sc.start.y], "o", color="k", label="start")
        ax.set_aspect("equal")
        ax.set_title(title)
        ax.set_xlabel("East [R_t]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[0].set_ylabel("North [R_t]")
    fig.suptitle(f"Fig. 10 analogue: scenario seed {example_seed}, dpsi = {example_step:g} rad "
                 "(green: footprint where targets are first sensed)")
    save(fig, "fig10_example.png")

    s = summarise(rows)
    steps = sorted({r.step for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    data = [[r.pin_tree / r.dubins_pin for r in rows if r.step == st and r.pin_tree is not None] for st in steps]
    axes[0].boxplot(data, positions=steps, widths=0.03, manage_ticks=False)
    axes[0].plot(steps, [s["ratio_pin"][st].mean for st in steps], "o-", color="tab:blue", label="mean")
    axes[0].axhline(1.005, color="k", ls=":", label="paper (one example): 1.005")
    axes[0].set_xlabel("step size dpsi [rad]")
    axes[0].set_ylabel("pin-point tree / Dubins through the pin footprint")
    axes[0].set_title("(a) tree optimum over brute-force Dubins")
    axes[0].legend(fontsize=8)
    axes[0].grid(alpha=0.3)
    save_pin = [100 * (1 - r.paper_tree / r.pin_tree) for r in rows if r.paper_tree is not None and r.pin_tree]
    save_dub = [100 * (1 - r.paper_tree / r.dubins_exact) for r in rows if r.paper_tree is not None]
    bins = np.linspace(-10, 100, 23)
    axes[1].hist([save_pin, save_dub], bins=bins, label=["vs pin-point tree", "vs Dubins exactly through"])
    axes[1].axvline(33, color="k", ls=":", label="paper (one example): 33 %")
    axes[1].set_xlabel("saving of the paper footprint over the fly-over path [%]")
    axes[1].set_ylabel("scenarios x steps")
    axes[1].yaxis.set_major_locator(MaxNLocator(integer=True))  # counts: whole-number ticks
    axes[1].set_title("(b) footprint benefit")
    axes[1].legend(fontsize=8)
    axes[1].grid(alpha=0.3)
    save(fig, "fig10_distributions.png")
    return written
