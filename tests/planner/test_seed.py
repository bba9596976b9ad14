"""NILRTA*'s loop seeds: feasible branches of the same tree, counted work, both engines alike."""

from __future__ import annotations

import time

import pytest

from lrta_mav.bench.scenarios import paper_scenario
from lrta_mav.planner import Limits, prepare, solve
from lrta_mav.planner.check import check_result
from lrta_mav.planner.clock import SearchClock
from lrta_mav.planner.initial import initial_path
from lrta_mav.planner.seed import SEED_NI_TRIALS, SEED_PREFIXES, loop_seed, prefix_node, seed_prefixes
from lrta_mav.planner.tree import MoveError, replay_moves


def test_prefix_node_is_the_replayed_node():
    scn = paper_scenario(20015, 8, 0.25)
    p = prepare(scn, "nilrta")
    for prefix in ("", "L" * 8, "R" * 12, "SSLL" + "S" * p.tree.lookback + "R"):
        node = prefix_node(p.tree, scn, prefix)
        rp = replay_moves(scn, prefix)
        assert node is not None
        assert (node.x, node.y, node.psi) == pytest.approx(tuple(rp.poses[-1]), abs=1e-12)
        assert node.sensed == sum(1 << i for i, d in enumerate(rp.first_sensed_depth) if d is not None)
    # replayed on from a shorter prefix's node: the same node
    known: dict = {}
    for prefix in ("L" * 8, "L" * 12, "L" * 8 + "SSR", "R" * 12):
        assert prefix_node(p.tree, scn, prefix, known) == prefix_node(p.tree, scn, prefix)
    assert set(known) == {"L" * 8, "L" * 12, "L" * 8 + "SSR", "R" * 12}
    # 0.45 rad has look-back 2: a right turn right after a left breaks it
    small = paper_scenario(501, 3, 0.45)
    ps = prepare(small, "nilrta")
    assert ps.tree.lookback == 2
    assert prefix_node(ps.tree, small, "LR") is None
    left2 = prefix_node(ps.tree, small, "LL")
    assert left2 is not None and (left2.since_left, left2.since_right) == (0, 2)


@pytest.mark.parametrize("seed", [20015, 20034, 20003])
def test_seeds_are_feasible_and_no_longer(seed):
    scn = paper_scenario(seed, 8, 0.25)
    p = prepare(scn, "nilrta")
    init = initial_path(scn, kernels=p.kernels)
    lim = Limits(clock=time.process_time)
    clock = SearchClock(lim, lim.clock())
    s = loop_seed(scn, p.tree, p.heur, init, clock, p.kernels)
    assert replay_moves(scn, s.moves).all_sensed
    assert len(s.moves) <= len(init)
    assert s.node_visits > 0 and s.trials >= SEED_NI_TRIALS  # one seed at least ran to its stop
    if s.moves != init:
        assert any(s.moves.startswith(pre) for pre in SEED_PREFIXES)
        assert 0 < s.node_visits_to_best <= s.node_visits


def test_seeds_shorten_the_trapped_cases():
    # 20015 (k* = 34): NILRTA* from the root alone holds 42 moves through its 10,000 trials; the
    # optimal branch starts with twelve right turns, which a seed tries
    scn = paper_scenario(20015, 8, 0.25)
    plain = prepare(scn, "nilrta", seeds=()).run()
    seeded = prepare(scn, "nilrta").run()
    check_result(plain)
    check_result(seeded)
    assert plain.steps >= 40
    assert seeded.steps <= 36
    assert seeded.lower_bound_steps <= 34
    # the seeds' work is part of the search's
    assert seeded.stats.trials > 10_000
    assert seeded.stats.node_visits > plain.stats.node_visits // 4


def test_seeds_obey_the_visit_limit():
    scn = paper_scenario(20034, 8, 0.25)
    for cap in (50, 3_000, 20_000):
        r = solve(scn, "nilrta", limits=Limits(node_visits=cap))
        check_result(r)
        assert r.status == "stopped:node_visits"
        # a trial that has started is finished: one trial's moves past the cap at most, per run
        assert cap <= r.stats.node_visits <= cap + 5 * (r.stats.initial_steps + 2)


def test_seeds_obey_the_trial_limit():
    scn = paper_scenario(20034, 8, 0.25)
    r = solve(scn, "nilrta", limits=Limits(trials=700))
    assert r.status == "stopped:trials"
    assert r.stats.trials == 700


@pytest.mark.parametrize("seed", [500, 501, 502])
def test_engines_agree_with_seeds(seed):
    scn = paper_scenario(seed, 3, 0.45)
    kw = dict(seeds=("LLLL", "RRRR", "SSLL"), seed_trials=50, ni_trials=100)
    a = prepare(scn, "nilrta", **kw).run(Limits(node_visits=100_000))
    b = prepare(scn, "nilrta", engine="python", **kw).run(Limits(node_visits=100_000))
    assert (a.moves, a.status, a.lower_bound_steps) == (b.moves, b.status, b.lower_bound_steps)
    assert (a.stats.node_visits, a.stats.trials, a.stats.node_visits_to_best) == (
        b.stats.node_visits, b.stats.trials, b.stats.node_visits_to_best)


def test_who_gets_seeds():
    scn = paper_scenario(20015, 8, 0.25)
    assert prepare(scn, "nilrta").seeds == SEED_PREFIXES
    assert prepare(scn, "nilrta", seeds=()).seeds == ()
    assert prepare(scn, "lrta", seeds=("LLLL",)).seeds == ()
    assert prepare(scn, "astar").seeds == ()
    # a given initial path is used as given unless seeds are asked for
    init = initial_path(scn)
    assert prepare(scn, "nilrta", initial_moves=init).seeds == ()
    with pytest.raises(MoveError):
        prepare(scn, "nilrta", seeds=("LLX",))


def test_seed_prefixes_turn_through_the_same_angles_at_any_step():
    assert SEED_PREFIXES == seed_prefixes(0.25) == ("L" * 8, "L" * 12, "R" * 8, "R" * 12)
    assert seed_prefixes(0.2) == ("L" * 10, "L" * 15, "R" * 10, "R" * 15)
    assert seed_prefixes(1.5) == ("L", "LL", "R", "RR")
    assert prepare(paper_scenario(5, 3, 0.2), "nilrta").seeds == seed_prefixes(0.2)
