"""NILRTA*'s coarse seed: the coarse tree is a subtree of the scenario's, its work is counted and limited,
both engines alike, and only NILRTA* with its default seeds gets it."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, prepare, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.initial import initial_path
from lrta_mav.planner.seed import (
    COARSE_FACTOR,
    COARSE_NI_TRIALS,
    COARSE_PREFIX_MOVES,
    SEED_NI_TRIALS,
    coarse_scenario,
    coarse_seed,
    fine_branch,
    loop_seed,
)
from lrta_mav.planner.tree import next_since, replay_moves, tree_params, turn_allowed


def _random_branch(rng: np.random.Generator, lookback: int, depth: int) -> str:
    """A random move string that keeps look-back ``lookback`` (a branch of a tree with that look-back)."""
    sl = sr = lookback
    out = []
    for _ in range(depth):
        m = int(rng.choice([m for m in range(3) if turn_allowed(m, sl, sr, lookback)]))
        sl, sr = next_since(m, sl, sr, lookback)
        out.append("LSR"[m])
    return "".join(out)


def test_coarse_scenario():
    scn = paper_scenario(20015, 8, 0.25)
    cs = coarse_scenario(scn)
    assert cs is not None
    assert cs.step == 2 * scn.step and cs.effective_lookback == 1 and cs.max_depth is None
    assert (cs.targets, cs.start, cs.footprint, cs.wind) == (scn.targets, scn.start, scn.footprint, scn.wind)
    assert coarse_scenario(dataclasses.replace(scn, lookback=3)).effective_lookback == 2  # type: ignore[union-attr]
    assert coarse_scenario(dataclasses.replace(scn, lookback=0)).effective_lookback == 0  # type: ignore[union-attr]
    # twice the step must stay within the step's range (pi/2)
    assert coarse_scenario(dataclasses.replace(scn, step=0.8)) is None
    assert coarse_scenario(dataclasses.replace(scn, step=math.pi / 4)) is not None


@pytest.mark.parametrize(("step", "lookback", "wind"), [(0.25, 2, (0.0, 0.0)), (0.3, 3, (0.0, 0.0)),
                                                        (0.2, 2, (0.15, -0.1)), (0.6, 0, (0.0, 0.0))])
def test_coarse_branches_are_branches_of_the_tree(step, lookback, wind):
    # every coarse branch, as moves of the scenario's tree, keeps its look-back and passes the coarse
    # poses (every second node) within float rounding, so it senses at least what the coarse one does
    rng = np.random.default_rng(7)
    scn = dataclasses.replace(paper_scenario(20003, 8, step), lookback=lookback, wind=wind, max_depth=None)
    cs = coarse_scenario(scn)
    assert cs is not None
    for _ in range(40):
        coarse = _random_branch(rng, cs.effective_lookback, 30)
        cr = replay_moves(cs, coarse)  # a branch of the coarse tree
        fine = "".join(m * COARSE_FACTOR for m in coarse)
        fr = replay_moves(scn, fine)  # raises MoveError if a turn broke the look-back rule
        assert np.allclose(fr.poses[::COARSE_FACTOR], cr.poses, atol=1e-9)
        for i, d in enumerate(cr.first_sensed_depth):
            if d is not None and d > 0:
                # sensed at the same node, unless rounding moved it across the footprint's edge
                assert fr.first_sensed_depth[i] is not None


def test_fine_branch_cuts_where_every_target_is_sensed():
    scn = paper_scenario(20015, 8, 0.25)
    tree = tree_params(scn)
    cs = coarse_scenario(scn)
    assert cs is not None
    r = prepare(cs, "nilrta", seeds=()).run(Limits(time_s=30.0))
    fine = fine_branch(tree, scn, r.moves, COARSE_FACTOR)
    assert fine is not None
    rp = replay_moves(scn, fine)
    assert rp.all_sensed and max(d for d in rp.first_sensed_depth if d is not None) == len(fine)
    assert len(fine) <= COARSE_FACTOR * r.steps
    assert fine == "".join(m * COARSE_FACTOR for m in r.moves)[:len(fine)]
    # a coarse branch that senses nothing new: no fine branch
    assert fine_branch(tree, scn, "S", COARSE_FACTOR) is None


def test_the_coarse_seed_shortens_a_mixed_start():
    # held-out 60016 (k* = 37, IDA*): the optimal branch starts LLLLLLSLLLLLSSS..., which no loop
    # prefix reaches; NILRTA* from the root or after the loop seeds holds 51 moves
    scn = paper_scenario(60016, 8, 0.25)
    loops = prepare(scn, "nilrta", coarse_trials=0).run(Limits(time_s=30.0))
    seeded = prepare(scn, "nilrta").run(Limits(time_s=30.0))
    check_result(loops)
    check_result(seeded)
    assert loops.steps == 51
    assert seeded.steps <= 42
    assert seeded.lower_bound_steps <= 37


def test_coarse_seed_work_is_counted():
    scn = paper_scenario(60016, 8, 0.25)
    p = prepare(scn, "nilrta")
    assert p.coarse is not None
    init = initial_path(scn, kernels=p.kernels)
    lim = Limits(clock=time.process_time)
    fine, out = coarse_seed(scn, p.tree, p.coarse, init, SearchClock(lim, lim.clock()), p.kernels)
    assert fine is not None and replay_moves(scn, fine).all_sensed
    assert out.trials >= COARSE_NI_TRIALS and out.node_visits > 0
    s = loop_seed(scn, p.tree, p.heur, init, SearchClock(lim, lim.clock()), p.kernels, (), coarse=p.coarse)
    # no other prefixes: the coarse run, then its branch's prefixes, each a seed of its own, all counted
    runs = sum(d < len(fine) for d in COARSE_PREFIX_MOVES)
    assert runs == len(COARSE_PREFIX_MOVES)
    # (a seed's run may stop before SEED_NI_TRIALS trials: its subtree proven, or nothing to beat)
    assert out.trials < s.trials <= out.trials + runs * SEED_NI_TRIALS * 10 and s.node_visits > out.node_visits
    assert len(s.moves) <= len(fine) and replay_moves(scn, s.moves).all_sensed
    assert s.moves == fine or any(s.moves.startswith(fine[:d]) for d in COARSE_PREFIX_MOVES)
    s2 = loop_seed(scn, p.tree, p.heur, init, SearchClock(lim, lim.clock()), p.kernels, ("R" * 8,),
                   coarse=p.coarse)
    # the given prefixes come after the coarse branch's: more work, never a longer branch
    assert s2.node_visits > s.node_visits and len(s2.moves) <= len(s.moves)


def test_coarse_seed_obeys_the_limits():
    scn = paper_scenario(60016, 8, 0.25)
    for cap in (50, 2_000):  # the coarse run alone makes more visits than these
        r = solve(scn, "nilrta", limits=Limits(node_visits=cap))
        check_result(r)
        assert r.status == "stopped:node_visits"
        assert cap <= r.stats.node_visits <= cap + 5 * (r.stats.initial_steps + 2)
    r = solve(scn, "nilrta", limits=Limits(trials=300))
    assert r.status == "stopped:trials" and r.stats.trials == 300


@pytest.mark.parametrize("seed", [500, 501, 502])
def test_engines_agree_with_the_coarse_seed(seed):
    scn = paper_scenario(seed, 3, 0.45)
    kw = dict(seeds=("LLLL", "RRRR"), seed_trials=50, ni_trials=100, coarse_trials=60)
    a = prepare(scn, "nilrta", **kw)
    b = prepare(scn, "nilrta", engine="python", **kw)
    assert a.coarse is not None and b.coarse is not None
    ra, rb = a.run(Limits(node_visits=100_000)), b.run(Limits(node_visits=100_000))
    assert (ra.moves, ra.status, ra.lower_bound_steps) == (rb.moves, rb.status, rb.lower_bound_steps)
    assert (ra.stats.node_visits, ra.stats.trials, ra.stats.node_visits_to_best) == (
        rb.stats.node_visits, rb.stats.trials, rb.stats.node_visits_to_best)
    # the coarse run itself, in both engines
    init = initial_path(scn, kernels=a.kernels)
    lim = Limits(node_visits=100_000)
    fa, oa = coarse_seed(scn, a.tree, a.coarse, init, SearchClock(lim, lim.clock()), a.kernels, 60)
    fb, ob = coarse_seed(scn, b.tree, b.coarse, init, SearchClock(lim, lim.clock()), None, 60)
    assert (fa, oa.moves, oa.node_visits, oa.trials, oa.root_h) == (fb, ob.moves, ob.node_visits, ob.trials, ob.root_h)
    assert oa.trials > 0


def test_who_gets_the_coarse_seed():
    scn = paper_scenario(20015, 8, 0.25)
    assert prepare(scn, "nilrta").coarse is not None
    assert prepare(scn, "nilrta").coarse_trials == COARSE_NI_TRIALS
    # explicit seeds (the mission pipeline's seeds=()), a given initial path, other algorithms: none
    assert prepare(scn, "nilrta", seeds=()).coarse is None
    assert prepare(scn, "nilrta", seeds=("LLLL",)).coarse is None
    assert prepare(scn, "nilrta", initial_moves=initial_path(scn)).coarse is None
    assert prepare(scn, "nilrta", coarse_trials=0).coarse is None
    assert prepare(scn, "lrta").coarse is None and prepare(scn, "astar").coarse is None
    assert prepare(scn, "nilrta", seeds=(), coarse_trials=100).coarse is not None
    # twice the step above pi/2: no coarse tree
    assert prepare(paper_scenario(5, 3, 0.8), "nilrta").coarse is None
