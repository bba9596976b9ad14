"""The strict YAML/JSON loader: duplicate keys, core-schema scalars, bounds, BOM, clear errors."""

from __future__ import annotations

import json
import time
import tracemalloc
from pathlib import Path

import pytest

from lrta_mav.docload import MAX_DEPTH, MAX_NODES, parse_json, parse_yaml, read_json, read_yaml
from lrta_mav.errors import InputError


def _err(fn: object, text: str) -> str:
    with pytest.raises(InputError) as exc:
        fn(text, "f.doc")  # type: ignore[operator]
    msg = str(exc.value)
    assert msg.startswith("f.doc: ") and "\n" not in msg
    return msg


# -- duplicate keys -------------------------------------------------------------------------------

def test_yaml_duplicate_key_names_both_lines() -> None:
    msg = _err(parse_yaml, "schema_version: 1\naltitude_m: 100\nname: x\naltitude_m: 120\n")
    assert "line 4" in msg and "duplicate key 'altitude_m'" in msg and "first at line 2" in msg


def test_yaml_duplicate_section_names_both_lines() -> None:
    msg = _err(parse_yaml, "vehicle:\n  airspeed_m_s: 22\nsensor: {length_m: 1}\nvehicle:\n  airspeed_m_s: 30\n")
    assert "line 4" in msg and "'vehicle'" in msg and "first at line 1" in msg


def test_yaml_duplicate_key_in_flow_mapping() -> None:
    assert "duplicate key 'lat'" in _err(parse_yaml, "targets:\n  - {lat: 1, lon: 2, lat: 3}\n")


def test_json_duplicate_key_names_both_lines() -> None:
    msg = _err(parse_json, '{\n "a": 1,\n "b": {\n  "c": 2,\n  "c": 3\n }\n}\n')
    assert "line 5" in msg and "duplicate key 'c'" in msg and "first at line 4" in msg


# -- scalars: YAML 1.2 core schema ----------------------------------------------------------------

@pytest.mark.parametrize("text, value", [
    ("1:40", "1:40"),            # YAML 1.1 sexagesimal (100)
    ("1_00", "1_00"),            # YAML 1.1 underscore (100)
    ("yes", "yes"), ("on", "on"), ("off", "off"), ("no", "no"),  # YAML 1.1 booleans
    ("2001-01-01", "2001-01-01"),  # YAML 1.1 timestamp
    ("0b101", "0b101"), ("017_0", "017_0"),
    ("1e5", 100000.0), ("-.5", -0.5), ("1.", 1.0), (".inf", float("inf")), ("-.Inf", float("-inf")),
    ("012", 12), ("0o17", 15), ("0x1F", 31), ("+7", 7),
    ("true", True), ("False", False), ("~", None), ("null", None), ("", None),
])
def test_yaml_core_schema_scalars(text: str, value: object) -> None:
    got = parse_yaml(f"a: {text}\n")["a"]
    assert got == value and type(got) is type(value)


def test_yaml_nan() -> None:
    v = parse_yaml("a: .nan\n")["a"]
    assert v != v


def test_yaml_quoted_numbers_stay_text() -> None:
    assert parse_yaml("a: '12'\nb: \"1e5\"\n") == {"a": "12", "b": "1e5"}


@pytest.mark.parametrize("text", ["!!float 1_00", "!!int 1_000", "!!int 1:40", "!!float 1:40", "!!bool yes"])
def test_yaml_explicit_tags_checked_too(text: str) -> None:
    assert "line 1" in _err(parse_yaml, f"a: {text}\n")


@pytest.mark.parametrize("text", ["!!binary aGVsbG8=", "!!timestamp 2001-01-01", "!!set {a, b}",
                                  "!!python/object:os.system x", "!!omap [a: 1]", "!custom x"])
def test_yaml_only_core_tags(text: str) -> None:
    assert "unsupported tag" in _err(parse_yaml, f"a: {text}\n")


def test_yaml_merge_keys_refused() -> None:
    assert "merge keys" in _err(parse_yaml, "b: &x {p: 1}\nc:\n  <<: *x\n  q: 2\n")


def test_yaml_plain_aliases_work() -> None:
    assert parse_yaml("a: &x [1, 2]\nb: *x\n") == {"a": [1, 2], "b": [1, 2]}


def test_yaml_non_scalar_key_refused() -> None:
    assert "mapping key" in _err(parse_yaml, "? [1, 2]\n: 3\n")


def test_yaml_more_than_one_document() -> None:
    assert "more than one document" in _err(parse_yaml, "a: 1\n---\nb: 2\n")


def test_yaml_control_characters_named() -> None:
    msg = _err(parse_yaml, "a: 1\nb: x\x1by\n")
    assert "line 2" in msg and "U+001B" in msg and "\x1b" not in msg


# -- numbers too large for float() -----------------------------------------------------------------

def test_yaml_400_digit_integer_refused() -> None:
    msg = _err(parse_yaml, "a: 1\nb: " + "9" * 400 + "\n")
    assert "line 2" in msg and "400 digits" in msg


def test_yaml_big_hex_refused() -> None:
    assert "too large" in _err(parse_yaml, "a: 0x" + "f" * 100 + "\n")


def test_json_400_digit_integer_refused() -> None:
    msg = _err(parse_json, '{"a": 1,\n "b": -' + "9" * 400 + "}")
    assert "line 2" in msg and "400 digits" in msg


def test_json_nan_infinity_refused() -> None:
    assert "NaN is not JSON" in _err(parse_json, '{"a": NaN}')
    assert "Infinity is not JSON" in _err(parse_json, '[1, Infinity]')


def test_18_digit_integers_accepted() -> None:
    assert parse_yaml("a: 999999999999999999\n")["a"] == 10 ** 18 - 1
    assert parse_json('{"a": -999999999999999999}')["a"] == -(10 ** 18 - 1)


# -- BOM, surrogates ------------------------------------------------------------------------------

def test_bom_accepted(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_bytes(b"\xef\xbb\xbfschema_version: 1\n")
    (tmp_path / "a.json").write_bytes(b'\xef\xbb\xbf{"schema_version": 1}')
    assert read_yaml(tmp_path / "a.yaml") == {"schema_version": 1}
    assert read_json(tmp_path / "a.json") == {"schema_version": 1}


def test_unpaired_surrogates_refused() -> None:
    assert "surrogate" in _err(parse_yaml, 'a: "x\\ud800y"\n')
    assert "surrogate" in _err(parse_json, '{"a": "x\\ud800y"}')
    assert "surrogate" in _err(parse_json, '{"\\udc00": 1}')
    assert parse_json('["\\ud83d\\ude00"]') == ["\U0001f600"]


# -- bounds: aliases, depth -----------------------------------------------------------------------

def _alias_bomb(levels: int = 9) -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    lines.append(f"description: *a{levels - 1}")
    return "\n".join(lines) + "\n"


def test_alias_bomb_refused_in_bounded_time_and_memory() -> None:
    # 9 levels of 9 aliases expand to 9**9 = 387 M strings (PyYAML alone: gigabytes once printed)
    tracemalloc.start()
    t0 = time.process_time()
    msg = _err(parse_yaml, _alias_bomb())
    dt = time.process_time() - t0
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert f"more than {MAX_NODES} values" in msg
    assert dt < 2.0 and peak < 50e6


def test_recursive_alias_refused() -> None:
    assert "recursive alias" in _err(parse_yaml, "a: &x [1, *x]\n")


@pytest.mark.parametrize("fn, open_, close", [(parse_yaml, "[", "]"), (parse_json, "[", "]"),
                                              (parse_yaml, "{a: ", "}"), (parse_json, '{"a": ', "}")])
def test_deep_nesting_refused(fn: object, open_: str, close: str) -> None:
    deep = open_ * 50_000 + "1" + close * 50_000
    assert f"nested more than {MAX_DEPTH} levels" in _err(fn, deep)
    ok = open_ * (MAX_DEPTH - 1) + "1" + close * (MAX_DEPTH - 1)
    fn(ok, "f.doc")  # type: ignore[operator]


def test_json_fast_path_equals_stdlib() -> None:
    doc = {"fileType": "Plan", "mission": {"items": [{"params": [0.5, None, 3, -4e-7, 5, 6, 7],
                                                      "autoContinue": True, "t": "é\u2603"}] * 50}}
    text = json.dumps(doc, indent=2)
    assert parse_json(text) == json.loads(text)


def test_syntax_errors_name_line_and_column() -> None:
    assert "line 2, column 1" in _err(parse_yaml, "a: [1, 2\n")
    assert "line 1, column 9: not JSON" in _err(parse_json, '{"a": 1,}')
    assert "not JSON" in _err(parse_json, "")
