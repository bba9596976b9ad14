"""Real parsers for every format the project writes: the tests check outputs with these, never
with the project's own readers alone.

- KML: the OGC KML 2.2 schema (``ogckml22.xsd``, shipped by fastkml) through lxml, after a plain
  XML 1.0 parse (expat) for well-formedness;
- GeoJSON: geojson-pydantic's RFC 7946 models (types, positions, closed linear rings of at least
  four positions), plus strict JSON (no NaN / Infinity);
- JSON: the standard library with NaN / Infinity refused and duplicate keys refused.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any


def strict_json(text: str) -> Any:
    """Parse RFC 8259 JSON: NaN / Infinity and duplicate keys raise ValueError."""
    def no_constant(name: str) -> Any:
        raise ValueError(f"{name} is not JSON")

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        d = dict(items)
        if len(d) != len(items):
            raise ValueError("duplicate key")
        return d

    return json.loads(text, parse_constant=no_constant, object_pairs_hook=pairs)


def validate_kml(path: str | Path) -> ET.Element:
    """Parse ``path`` as XML and validate it against the OGC KML 2.2 schema; returns the root."""
    from fastkml import validator

    root = ET.parse(path).getroot()
    ok = validator.validate(file_to_validate=Path(path))
    assert ok, f"{path}: not valid against the OGC KML 2.2 schema"
    return root


def validate_geojson(path: str | Path) -> dict[str, Any]:
    """Parse ``path`` as strict JSON and validate it as an RFC 7946 FeatureCollection."""
    from geojson_pydantic import FeatureCollection

    data = strict_json(Path(path).read_text(encoding="utf-8"))
    FeatureCollection.model_validate(data)
    for f in data["features"]:
        if f["geometry"]["type"] == "MultiPolygon":
            for poly in f["geometry"]["coordinates"]:
                for ring in poly:
                    assert ring[0] == ring[-1] and len(ring) >= 4
    assert isinstance(data, dict)
    return data
