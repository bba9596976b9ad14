"""Summary aggregation and the headline comparison, on rows made from a known distribution."""

from __future__ import annotations

import numpy as np
import pytest

from lrta_mav.bench.report import aggregate, complete_scenarios, headline, summary_markdown


def _rows(seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    rows = []
    for alg in ("lrta", "nilrta"):
        for step in (0.2, 0.4, 0.65):
            for i in range(20):
                nv = int(rng.integers(100, 10_000))
                rows.append({"algorithm": alg, "n_targets": 3, "step": step,
                             "length": float(rng.uniform(3, 8)),
                             "node_visits": nv, "node_visits_to_best": nv // 4, "wall_time_s": 0.01,
                             "converged": bool(i % 3), "status": "converged" if i % 3 else "stopped:time",
                             "heuristic": "mhp-reach", "time_limit_s": 60.0, "engine": "compiled", "seed": i})
    return rows


def test_aggregate_means_and_fractions() -> None:
    rows = _rows(1)
    g = aggregate(rows)[("nilrta", 3, 0.4)]
    sel = [r for r in rows if r["algorithm"] == "nilrta" and r["step"] == 0.4]
    assert g.count == 20
    assert g.mean_length == pytest.approx(np.mean([r["length"] for r in sel]))
    assert g.sem_length == pytest.approx(np.std([r["length"] for r in sel], ddof=1) / np.sqrt(20))
    assert g.median_visits == pytest.approx(np.median([r["node_visits"] for r in sel]))
    assert g.converged == pytest.approx(np.mean([r["converged"] for r in sel]))
    assert g.stopped == pytest.approx(1 - g.converged)


def test_headline_rise_and_share_are_computed_from_the_rows() -> None:
    rows = _rows(2)
    groups = aggregate(rows)
    table = {a: c for a, _, c in headline(groups)}
    rise = groups[("lrta", 3, 0.65)].mean_length / groups[("lrta", 3, 0.2)].mean_length - 1
    assert table["LRTA* mean length rise, dpsi 0.20 to 0.65"] == f"{100 * rise:.1f} %"
    lr = [r for r in rows if r["algorithm"] == "lrta"]
    share = 1 - sum(r["node_visits_to_best"] for r in lr) / sum(r["node_visits"] for r in lr)
    key = "LRTA* share of node visits after the best path (3 targets, all steps)"
    assert table[key] == f"{100 * share:.1f} %"
    assert table["LRTA* mean node visits, 8 targets, dpsi 0.25"] == "—"  # not measured: no invented number


def test_summary_lists_paper_figures_beside_ours() -> None:
    md = summary_markdown(_rows(3), command="lrta-mav bench --scenarios 20", machine="test machine")
    assert "`lrta-mav bench --scenarios 20`" in md and "test machine" in md
    assert "| LRTA* mean node visits, 3 targets, dpsi 0.20 | 8,000,000 (10 s) |" in md
    assert "| NILRTA* | 3 | 0.65 | 20 |" in md
    assert "not admissible" not in md
    paper_rows = [{**r, "heuristic": "paper"} for r in _rows(3)]
    assert "Heuristic paper is not admissible" in summary_markdown(paper_rows)


def test_complete_scenarios_drops_seeds_missing_a_setting() -> None:
    rows = _rows(4)
    cut = [r for r in rows if not (r["seed"] == 7 and r["algorithm"] == "nilrta" and r["step"] == 0.65)]
    kept = complete_scenarios(cut)
    assert {r["seed"] for r in kept} == set(range(20)) - {7}
    assert len(kept) == len(rows) - 6  # seed 7's six runs (2 algorithms x 3 steps) go


def test_fig11_keeps_equal_series_visible(tmp_path, monkeypatch) -> None:
    """Issue 11: LRTA* was drawn exactly under NILRTA* where their means are equal."""
    import lrta_mav.bench.report as report

    figures = {}
    monkeypatch.setattr(report, "_save", lambda fig, path: figures.setdefault(path.name, fig))
    rows = _rows(5)
    for r in rows:  # make both algorithms' means equal at every step
        r["length"] = 5.0 + r["step"]
    report.write_plots(rows, tmp_path)
    ax = figures["fig11_path_length.png"].axes[0]
    ours = [c.lines[0] for c in ax.containers if c.get_label() in ("LRTA* (ours)", "NILRTA* (ours)")]
    assert len(ours) == 2
    a, b = ours
    assert a.get_marker() != b.get_marker()
    assert all(xa != xb for xa, xb in zip(a.get_xdata(), b.get_xdata(), strict=True))
    assert list(a.get_ydata()) == list(b.get_ydata())
