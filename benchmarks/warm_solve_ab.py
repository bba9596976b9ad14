"""Warm `lrta-mav solve scenarios/three_targets.yaml --json` of two installations, alternating, in
one run (issue 13's warm-CLI row; CPU of the child process, all its threads, as
benchmarks/planner_bench.py's series D measures it).

    python benchmarks/warm_solve_ab.py BEFORE_LRTA_MAV AFTER_LRTA_MAV [ROUNDS]

Each installation gets its own fresh cache folder, is run once cold (kernels and table built),
then ROUNDS times (default 10) warm, in turn with the other.
"""
import os
import statistics as st
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from planner_bench import _child_cpu as cpu  # noqa: E402  (series D's measure)

SCENARIO = str(Path(__file__).resolve().parents[1] / "scenarios" / "three_targets.yaml")


def main() -> int:
    exes = {"before": sys.argv[1], "after": sys.argv[2]}
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    res: dict[str, list[float]] = {k: [] for k in exes}
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        envs = {}
        for name, exe in exes.items():
            env = dict(os.environ, XDG_CACHE_HOME=f"{tmp}/{name}")
            env.pop("NUMBA_CACHE_DIR", None)
            env.pop("LRTA_MAV_KERNELS", None)
            cpu([exe, "solve", SCENARIO, "--json"], env)
            envs[name] = env
        for _ in range(rounds):
            for name, exe in exes.items():
                res[name].append(cpu([exe, "solve", SCENARIO, "--json"], envs[name]))
    for k, v in res.items():
        print(f"{k}: median {st.median(v):.3f} min {min(v):.3f} max {max(v):.3f} CPU s over {len(v)} warm runs")
    print(f"load average {load0[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
