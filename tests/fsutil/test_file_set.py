"""An output set is replaced as a whole, also when the writer is SIGKILLed at any moment."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from lrta_mav.fsutil import remove_stale_temps, write_file_set

NAMES = ("m.waypoints", "m.plan", "m.geojson", "m.kml", "m.summary.json", "m.png")


def _content(version: str, size: int) -> dict[str, bytes]:
    return {n: (f"{version}:{n}:".encode() * (size // len(n) + 1))[:size] for n in NAMES}


def _version_of(folder: Path, size: int) -> set[str]:
    """The version of every output file (the prefix before ':'); fails on a cut or mixed file."""
    out = set()
    for n in NAMES:
        data = (folder / n).read_bytes()
        v = data.split(b":", 1)[0].decode()
        assert data == _content(v, size)[n], f"{n} is not a whole version-{v} file of {size} bytes"
        out.add(v)
    return out


def test_new_folder_and_replacement(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert write_file_set(out, _content("A", 100)) == "rename"
    (out / "notes.txt").write_text("the user's own file")
    assert write_file_set(out, _content("B", 100)) in ("exchange", "rename")
    assert _version_of(out, 100) == {"B"} and (out / "notes.txt").read_text() == "the user's own file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporaries left


def test_folder_with_subfolder_falls_back_to_per_file(tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    assert write_file_set(out, _content("A", 10)) == "per-file"
    assert _version_of(out, 10) == {"A"} and (out / "sub").is_dir()


def test_stale_temporaries_of_dead_writers_are_removed(tmp_path: Path) -> None:
    # a pid that is surely not running: a child that has exited
    p = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    dead = int(p.stdout)
    (tmp_path / f".out.{dead}.abcd1234.tmp").mkdir()
    (tmp_path / f".out.{dead}.abcd1234.tmp" / "m.png").write_bytes(b"x" * 1000)
    (tmp_path / f".out.{os.getpid()}.live0000.tmp").mkdir()  # a live writer's: kept
    out = tmp_path / "out"
    out.mkdir()
    (out / f".m.png.{dead}.zzzz9999.tmp").write_bytes(b"partial")
    (out / ".m.png.k2j4h5g6.tmp").write_bytes(b"from an older version, no pid")
    write_file_set(out, _content("A", 10))
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == [f".out.{os.getpid()}.live0000.tmp", "out"]
    assert sorted(p.name for p in out.iterdir()) == sorted(NAMES)
    assert remove_stale_temps(tmp_path) == []


def test_old_set_left_aside_by_a_kill_between_renames_is_put_back(tmp_path: Path) -> None:
    p = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    aside = tmp_path / f".out.{int(p.stdout)}.abcd1234.old.tmp"
    aside.mkdir()
    for n, data in _content("A", 10).items():
        (aside / n).write_bytes(data)
    (aside / "notes.txt").write_text("kept")
    write_file_set(tmp_path / "out", _content("B", 10))
    assert _version_of(tmp_path / "out", 10) == {"B"} and (tmp_path / "out" / "notes.txt").read_text() == "kept"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


_CHILD = textwrap.dedent("""
    import sys
    from pathlib import Path
    sys.path.insert(0, {root!r})
    from tests.fsutil.test_file_set import _content
    from lrta_mav.fsutil import write_file_set
    print("ready", flush=True)
    sys.stdin.readline()
    write_file_set(Path({out!r}), _content("B", {size}))
    print("done", flush=True)
""")


def test_sigkill_at_random_moments_never_mixes(tmp_path: Path) -> None:
    """12 real SIGKILLs of a writer replacing a 6 x 2 MB set: after each, the folder holds the
    old set or the new set, whole; the next run leaves no temporary behind."""
    root = str(Path(__file__).resolve().parents[2])
    out = tmp_path / "out"
    size = 2 * 1024 * 1024
    code = _CHILD.format(root=root, out=str(out), size=size)
    rng = random.Random(20261217)

    def run_child(kill_after: float | None) -> float:
        proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                text=True)
        assert proc.stdout is not None and proc.stdin is not None
        assert proc.stdout.readline().strip() == "ready"
        t0 = time.monotonic()
        proc.stdin.write("\n")
        proc.stdin.flush()
        if kill_after is None:
            proc.wait(timeout=120)
            assert proc.returncode == 0
            return time.monotonic() - t0
        time.sleep(kill_after)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
        return time.monotonic() - t0

    write_file_set(out, _content("A", size))
    full = run_child(None)  # how long a whole replacement takes here
    seen = {"A": 0, "B": 0}
    for _ in range(12):
        write_file_set(out, _content("A", size))
        run_child(rng.uniform(0.0, full * 1.2))
        versions = _version_of(out, size)
        assert len(versions) == 1, f"mixed output set after a kill: {versions}"
        seen[versions.pop()] += 1
        # the next run cleans up whatever the killed one left
        write_file_set(out, _content("B", size))
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
        assert sorted(p.name for p in out.iterdir()) == sorted(NAMES)
    print(f"after 12 kills: old set {seen['A']} times, new set {seen['B']} times (full write {full:.3f} s)")


def test_version_helper_detects_cut_and_mixed_files(tmp_path: Path) -> None:
    # the check the kill test relies on can fail
    write_file_set(tmp_path / "o", _content("A", 100))
    (tmp_path / "o" / "m.png").write_bytes(_content("A", 100)["m.png"][:99])
    with pytest.raises(AssertionError):
        _version_of(tmp_path / "o", 100)
    (tmp_path / "o" / "m.png").write_bytes(_content("B", 100)["m.png"])
    assert _version_of(tmp_path / "o", 100) == {"A", "B"}
