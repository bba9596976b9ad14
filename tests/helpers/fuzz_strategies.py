"""Hypothesis strategies for the fuzz suite: damaged versions of the project's own example files.

Every strategy starts from a real file (a mission in ``missions/``, a recorded ``.waypoints`` and
``.tlog`` in ``sitl_fixtures/``, a ``.plan`` and a summary written by ``plan``) and damages it the
ways files get damaged or written by hand: a field set to a nasty value (huge, tiny, non-finite,
the wrong type, text with control characters, a deep or aliased structure), a field removed or
added, lines duplicated, swapped or cut, characters inserted, bytes flipped, a file truncated.
"""

from __future__ import annotations

import copy
import json
from typing import Any

import yaml
from hypothesis import strategies as st

#: Scalars (as YAML/JSON text) that have broken readers before.
NASTY_TEXT = [
    "1e400", "-1e400", "9" * 400, "-" + "9" * 30, "0x" + "f" * 40, "1:40", "1_00", ".nan", ".inf", "-.inf", "-0",
    "1e-300", "4e-324", "1e308", "18446744073709551616", "", "~", "[]", "{}", "'x'", "!!binary aGk=", "yes", "no",
    "2001-01-01", "NaN", "Infinity", "null", "true", "0", "-1", "1e5", "0.0", "\"\\x00\"", "\"\\e[31m\"",
    "\"\\ud800\"", "*undefined", "&a [*a]", "!!python/object:os.system x", "<<: {a: 1}", "[[[[[[[[[[]]]]]]]]]]",
]

#: Python values a structured mutation may put into a field.
nasty_values: st.SearchStrategy[Any] = st.one_of(
    st.integers(min_value=-(10 ** 30), max_value=10 ** 30),
    st.sampled_from([0, -1, 1, 2 ** 31, 2 ** 63, 10 ** 18, 10 ** 19]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e-9, 1e-300, 1e12, 1e300, -0.0, 5e-324, 1.4e6]),
    st.booleans(), st.none(),
    st.text(max_size=30),
    st.sampled_from(["\x00", "\x1b[31mred", "a" * 5000, "\u202e", "T1", "T2", "nilrta", "px4", "loiter"]),
    st.lists(st.integers(-5, 5), max_size=4),
    st.dictionaries(st.sampled_from(["lat", "lon", "x", "y", "name", "bogus"]), st.floats(-200, 200), max_size=3),
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def mutated_structure(draw: st.DrawFn, base: Any, max_ops: int = 3) -> Any:
    """``base`` (a parsed document) with 0-``max_ops`` field-level mutations."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(0, max_ops))):
        paths = _paths(data)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent: Any = data
        for k in path[:-1]:
            parent = parent[k]
        key = path[-1]
        op = draw(st.sampled_from(["set", "set", "set", "delete", "rename", "wrap"]))
        if op == "set":
            parent[key] = draw(nasty_values)
        elif op == "delete":
            del parent[key]
        elif op == "rename" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["bogus", "name", "lat", "step", "vehicle", "targets", "Name"]))] = \
                parent.pop(key)
        elif op == "wrap":
            parent[key] = [parent[key]] if draw(st.booleans()) else {"value": parent[key]}
    return data


@st.composite
def mutated_text(draw: st.DrawFn, text: str, max_ops: int = 3) -> str:
    """``text`` with 0-``max_ops`` text-level edits (lines and characters)."""
    for _ in range(draw(st.integers(0, max_ops))):
        lines = text.split("\n")
        op = draw(st.sampled_from(["dup_line", "swap_lines", "drop_line", "insert", "replace_value", "truncate",
                                   "bom", "delete_span", "alias_bomb", "deep"]))
        i = draw(st.integers(0, max(0, len(lines) - 1)))
        if op == "dup_line":
            lines.insert(i, lines[i])
        elif op == "swap_lines":
            j = draw(st.integers(0, max(0, len(lines) - 1)))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "drop_line":
            del lines[i]
        elif op == "insert":
            pos = draw(st.integers(0, len(text)))
            text = text[:pos] + draw(st.one_of(st.sampled_from(NASTY_TEXT), st.text(max_size=8))) + text[pos:]
            continue
        elif op == "replace_value" and ":" in lines[i]:
            head = lines[i].split(":", 1)[0]
            lines[i] = f"{head}: {draw(st.sampled_from(NASTY_TEXT))}"
        elif op == "truncate":
            text = text[: draw(st.integers(0, len(text)))]
            continue
        elif op == "bom":
            text = "\ufeff" + text
            continue
        elif op == "delete_span":
            a = draw(st.integers(0, len(text)))
            text = text[:a] + text[a + draw(st.integers(0, 40)):]
            continue
        elif op == "alias_bomb":
            bomb = ["x0: &x0 [a, a, a, a, a, a, a, a, a]"]
            bomb += [f"x{k}: &x{k} [" + ", ".join([f"*x{k - 1}"] * 9) + "]" for k in range(1, 9)]
            text = "\n".join(bomb) + "\n" + text
            continue
        elif op == "deep":
            pos = draw(st.integers(0, len(text)))
            n = draw(st.integers(1, 5000))
            text = text[:pos] + "[" * n + "]" * n + text[pos:]
            continue
        text = "\n".join(lines)
    return text


@st.composite
def yaml_document(draw: st.DrawFn, base_text: str) -> str:
    """A mission or scenario YAML: structured mutations of the parsed file, then text edits."""
    base = yaml.safe_load(base_text)
    if draw(st.booleans()):
        text = yaml.safe_dump(draw(mutated_structure(base)), sort_keys=False, allow_unicode=draw(st.booleans()))
    else:
        text = base_text
    return draw(mutated_text(text))


@st.composite
def json_document(draw: st.DrawFn, base_text: str) -> str:
    """A JSON file (.plan, summary): structured mutations, then text edits."""
    base = json.loads(base_text)
    data = draw(mutated_structure(base, max_ops=4))
    try:
        text = json.dumps(data, indent=draw(st.sampled_from([None, 1, 2])))
    except (TypeError, ValueError):
        text = base_text
    return draw(mutated_text(text, max_ops=2))


@st.composite
def waypoints_text(draw: st.DrawFn, base_text: str) -> str:
    """A QGC WPL 110 file with fields replaced by nasty numbers, lines duplicated, cut or swapped."""
    lines = base_text.rstrip("\n").split("\n")
    for _ in range(draw(st.integers(0, 3))):
        i = draw(st.integers(1, len(lines) - 1)) if len(lines) > 1 else 0
        fields = lines[i].split("\t")
        j = draw(st.integers(0, max(0, len(fields) - 1)))
        fields[j] = draw(st.sampled_from(["nan", "inf", "-inf", "1e400", "9" * 400, "", "x", "-1", "65536",
                                          "2147483648", "1e308", "0x10", "1_0", "-0"]))
        if draw(st.booleans()):
            fields = fields[: draw(st.integers(0, len(fields)))]
        lines[i] = "\t".join(fields)
    return draw(mutated_text("\n".join(lines) + "\n", max_ops=2))


@st.composite
def damaged_bytes(draw: st.DrawFn, data: bytes) -> bytes:
    """A binary log damaged: truncated, bytes flipped, ranges zeroed or set to 0xFF (timestamps
    included), chunks duplicated or dropped."""
    buf = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        if not buf:
            break
        op = draw(st.sampled_from(["truncate", "flip", "zero", "ff", "dup", "drop", "garbage"]))
        a = draw(st.integers(0, len(buf) - 1))
        n = draw(st.integers(1, 4096))
        if op == "truncate":
            del buf[a:]
        elif op == "flip":
            for k in range(a, min(len(buf), a + n), max(1, n // 16)):
                buf[k] ^= draw(st.integers(1, 255))
        elif op == "zero":
            buf[a:a + n] = bytes(len(buf[a:a + n]))
        elif op == "ff":
            buf[a:a + n] = b"\xff" * len(buf[a:a + n])
        elif op == "dup":
            buf[a:a] = buf[a:a + n]
        elif op == "drop":
            del buf[a:a + n]
        else:
            buf[a:a] = draw(st.binary(max_size=64))
    return bytes(buf)
