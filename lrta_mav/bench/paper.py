"""The paper's published figures (Howlett, McLain & Goodrich, Section IV; docs/BENCHMARKS.md).

Only what the text states is here; the paper's plots themselves are not digitised. Node visits
are means over 2000 scenarios on an Athlon XP 1.33 GHz, seconds in parentheses in the text.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Step sizes of the first series [rad]: 0.20 to 0.65 by 0.05.
PAPER_STEPS = tuple(round(0.20 + 0.05 * i, 2) for i in range(10))
#: Target counts of the second series (at ``dpsi = 0.25``).
PAPER_TARGETS = tuple(range(1, 9))
PAPER_STEP_SERIES_TARGETS = 3
PAPER_TARGET_SERIES_STEP = 0.25
PAPER_SCENARIOS = 2000
PAPER_TIME_LIMIT_S = 60.0


@dataclass(frozen=True)
class PaperPoint:
    """One figure the paper's text gives.

    Attributes
    ----------
    algorithm : str
        ``lrta`` or ``nilrta``.
    n_targets : int
        Targets per scenario.
    step : float
        ``dpsi`` [rad].
    node_visits : float
        Mean node visits (total).
    time_s : float or None
        Mean run time on the paper's machine [s], when stated.
    """

    algorithm: str
    n_targets: int
    step: float
    node_visits: float
    time_s: float | None = None


#: Mean total node visits stated in the text (Figure 12(a) and 13(a)). "Levelling off at about
#: 7,000 for both algorithms" from 0.4 rad up is drawn at every step >= 0.4.
PAPER_NODE_VISITS = (
    PaperPoint("lrta", 3, 0.20, 8_000_000, 10.0),
    PaperPoint("nilrta", 3, 0.20, 150_000, 0.3),
    PaperPoint("lrta", 3, 0.30, 200_000, 0.5),
    PaperPoint("nilrta", 3, 0.30, 80_000, 0.15),
    *(PaperPoint(a, 3, s, 7_000, 0.015) for s in PAPER_STEPS if s >= 0.4 for a in ("lrta", "nilrta")),
    PaperPoint("lrta", 8, 0.25, 5_500_000, 70.0),
    PaperPoint("nilrta", 8, 0.25, 200_000, 0.5),
)

#: Share of the running time spent after the best path was found (Figure 12(b) text).
PAPER_SHARE_AFTER_BEST = {"lrta": 0.85, "nilrta": 0.93}
#: Mean path length rise of LRTA* from 0.2 rad to 0.65 rad and to 0.4 rad (Figure 11 text).
PAPER_LENGTH_RISE_020_065 = 0.19
PAPER_LENGTH_RISE_020_040 = 0.068
#: NILRTA* mean length over LRTA*'s at 0.2 rad, minus one.
PAPER_NILRTA_EXCESS_020 = 0.038
#: Validation (Figure 10): tree path over brute-force Dubins with pin-point sensing, minus one,
#: and the paper footprint's saving over the fly-over path on the paper's one example.
PAPER_PINPOINT_EXCESS = 0.005
PAPER_FOOTPRINT_SAVING = 0.33
