"""The example missions of ``missions/``, by path and file name."""

from __future__ import annotations

from pathlib import Path

#: The repository's ``missions/`` folder.
MISSIONS = Path(__file__).resolve().parents[2] / "missions"
#: File names of the example mission YAMLs, sorted.
EXAMPLES = sorted(p.name for p in MISSIONS.glob("*.yaml"))
