"""The one strict reader of YAML and JSON documents (mission, scenario, summary, ``.plan`` files).

Every file a user gives that holds YAML or JSON goes through :func:`parse_yaml` /
:func:`parse_json` (or :func:`read_yaml` / :func:`read_json`, which also check the file with
:func:`lrta_mav.fsutil.read_text`). What it guarantees, beyond the plain parsers:

- **duplicate keys are an error** naming both lines (PyYAML and :mod:`json` keep the last one
  silently: ``altitude_m: 100`` then ``altitude_m: 120`` would fly at 120);
- **YAML scalars follow the YAML 1.2 core schema**: ``true``/``false``, ``null``/``~``, decimal,
  ``0o`` octal and ``0x`` hex integers, decimal floats (``1e5`` included), ``.inf``, ``.nan``;
  nothing else is a number or a boolean, so ``1:40`` (YAML 1.1 sexagesimal, 100), ``1_00`` (100),
  ``yes``/``on`` (true) and ``2001-01-01`` (a date) stay strings, and the schema check then says
  "must be a number (got '1:40')";
- only the core tags (``!!str``, ``!!int``, ``!!float``, ``!!bool``, ``!!null``, ``!!map``,
  ``!!seq``); no merge keys (``<<``), no recursive aliases;
- **bounded**: nesting at most :data:`MAX_DEPTH` levels, at most :data:`MAX_NODES` values once
  aliases are expanded (an "alias bomb" of a few hundred bytes is refused in microseconds instead of
  costing gigabytes), integers of at most :data:`MAX_INT_DIGITS` digits (so a 400-digit integer
  never reaches ``float()``), no lone UTF-16 surrogates (they could not be written back as UTF-8);
- a UTF-8 byte-order mark is accepted; JSON's non-standard ``NaN``/``Infinity`` are refused.

Every problem is one :class:`~lrta_mav.errors.InputError` naming the file and the line:
``missions/three_targets.yaml: line 12: duplicate key 'altitude_m' (first at line 9)``.
"""

from __future__ import annotations

import json
import os
import re
from json.decoder import JSONDecodeError
from typing import Any, NoReturn

import yaml
from yaml.composer import Composer
from yaml.constructor import BaseConstructor
from yaml.events import AliasEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import BaseResolver
from yaml.scanner import Scanner

from lrta_mav.errors import InputError
from lrta_mav.fsutil import read_text

#: Deepest nesting of lists / mappings accepted (the files this project reads need fewer than 8).
MAX_DEPTH = 64
#: Most values (scalars, lists, mappings) in one document once aliases are expanded.
MAX_NODES = 200_000
#: Most digits in an integer (int64 has 19); more is refused before any arithmetic sees it.
MAX_INT_DIGITS = 18
#: Largest YAML file read [bytes]. Mission and scenario files are a few KiB; PyYAML's checking
#: (pure-Python) parser takes about 10 s a MiB, so this bounds a parse to about 3 s.
MAX_YAML_BYTES = 256 * 1024
#: Largest JSON file read [bytes] (a QGroundControl plan of 65,535 items is about 25 MB).
MAX_JSON_BYTES = 64 * 1024 * 1024

_BOM = "\ufeff"
_scanstring = json.decoder.scanstring  # type: ignore[attr-defined]


class _DocError(Exception):
    """A problem at a (0-based) line of the document."""

    def __init__(self, message: str, line: int | None = None, column: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.line = line
        self.column = column


def _input_error(exc: _DocError, source: str) -> InputError:
    where = ""
    if exc.line is not None:
        where = f"line {exc.line + 1}"
        if exc.column is not None:
            where += f", column {exc.column + 1}"
        where += ": "
    return InputError(where + exc.message, source=source)


def _strip_bom(text: str) -> str:
    return text[1:] if text.startswith(_BOM) else text


def _has_surrogate(s: str) -> bool:
    try:
        s.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


# ---------------------------------------------------------------------------------------------
# YAML (PyYAML's pure-Python pipeline with a core-schema resolver and a checking composer)

_INT_DEC = re.compile(r"[-+]?[0-9]+\Z")
_INT_OCT = re.compile(r"0o[0-7]+\Z")
_INT_HEX = re.compile(r"0x[0-9a-fA-F]+\Z")
_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?\Z")
_INF = re.compile(r"[-+]?\.(inf|Inf|INF)\Z")
_NAN = re.compile(r"\.(nan|NaN|NAN)\Z")

_TAG = "tag:yaml.org,2002:"


class _CoreResolver(BaseResolver):
    """Implicit tags of the YAML 1.2 core schema (plain scalars only)."""


_CoreResolver.add_implicit_resolver(_TAG + "bool", re.compile(r"(true|True|TRUE|false|False|FALSE)\Z"),
                                    list("tTfF"))
_CoreResolver.add_implicit_resolver(_TAG + "null", re.compile(r"(~|null|Null|NULL|)\Z"), ["~", "n", "N", ""])
_CoreResolver.add_implicit_resolver(_TAG + "int", re.compile(r"([-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)\Z"),
                                    list("-+0123456789"))
_CoreResolver.add_implicit_resolver(
    _TAG + "float",
    re.compile(r"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))\Z"),
    list("-+.0123456789"))


def _int_value(text: str) -> int:
    """A core-schema integer; raises ValueError (not an integer) or _DocError (too many digits)."""
    if _INT_DEC.match(text):
        digits = text.lstrip("+-").lstrip("0") or "0"
        if len(digits) > MAX_INT_DIGITS:
            raise _DocError(f"integer with {len(digits)} digits (at most {MAX_INT_DIGITS} are accepted)")
        return int(text, 10)
    if _INT_OCT.match(text) or _INT_HEX.match(text):
        value = int(text[2:], 8 if text[1] == "o" else 16)
        if len(str(value)) > MAX_INT_DIGITS:
            raise _DocError(f"integer {text[:24]}... is too large (at most {MAX_INT_DIGITS} digits)")
        return value
    raise ValueError(text)


def _float_value(text: str) -> float:
    if _FLOAT.match(text):
        return float(text)
    if _INF.match(text):
        return float("-inf") if text.startswith("-") else float("inf")
    if _NAN.match(text):
        return float("nan")
    raise ValueError(text)


class _StrictLoader(Reader, Scanner, Parser, Composer, BaseConstructor, _CoreResolver):
    """PyYAML's safe pipeline, with bounds, duplicate-key checks and core-schema scalars."""

    def __init__(self, stream: str) -> None:
        Reader.__init__(self, stream)
        Scanner.__init__(self)
        Parser.__init__(self)
        Composer.__init__(self)
        BaseConstructor.__init__(self)
        _CoreResolver.__init__(self)
        self._depth = 0
        self._sizes: dict[int, int] = {}

    # -- composing: depth and expanded size
    def compose_node(self, parent: Node | None, index: Any) -> Node:  # type: ignore[override]
        if self.check_event(AliasEvent):
            event = self.peek_event()
            target = self.anchors.get(event.anchor)
            if target is not None and id(target) not in self._sizes:
                raise _DocError(f"recursive alias *{event.anchor}", event.start_mark.line,
                                event.start_mark.column)
            alias = super().compose_node(parent, index)
            assert alias is not None
            return alias
        self._depth += 1
        if self._depth > MAX_DEPTH:
            mark = self.peek_event().start_mark
            raise _DocError(f"nested more than {MAX_DEPTH} levels deep", mark.line, mark.column)
        try:
            composed = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        assert composed is not None
        node: Node = composed
        if isinstance(node, ScalarNode):
            size = 1
        elif isinstance(node, SequenceNode):
            size = 1 + sum(self._sizes[id(c)] for c in node.value)
        else:
            size = 1 + sum(self._sizes[id(k)] + self._sizes[id(v)] for k, v in node.value)
        if size > MAX_NODES:
            raise _DocError(f"more than {MAX_NODES} values once aliases are expanded "
                            f"(an alias bomb?)", node.start_mark.line, node.start_mark.column)
        self._sizes[id(node)] = size
        return node

    # -- constructing
    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:  # type: ignore[override]
        if not isinstance(node, MappingNode):
            raise _DocError("expected a mapping", node.start_mark.line, node.start_mark.column)
        out: dict[Any, Any] = {}
        lines: dict[Any, int] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _TAG + "merge" or (isinstance(key_node, ScalarNode) and key_node.value == "<<"
                                                  and key_node.style is None):
                raise _DocError("merge keys (<<) are not supported: write the fields out",
                                key_node.start_mark.line, key_node.start_mark.column)
            if not isinstance(key_node, ScalarNode):
                raise _DocError("a mapping key must be a plain value, not a list or mapping",
                                key_node.start_mark.line, key_node.start_mark.column)
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line
            if key in lines:
                raise _DocError(f"duplicate key {str(key)[:60]!r} (first at line {lines[key] + 1})",
                                line, key_node.start_mark.column)
            lines[key] = line
            out[key] = self.construct_object(value_node, deep=deep)
        return out

    def _construct_str(self, node: ScalarNode) -> str:
        value = str(self.construct_scalar(node))
        if _has_surrogate(value):
            raise _DocError("text holds an unpaired UTF-16 surrogate escape", node.start_mark.line,
                            node.start_mark.column)
        return value

    def _construct_int(self, node: ScalarNode) -> int:
        text = str(self.construct_scalar(node))
        try:
            return _int_value(text)
        except _DocError as exc:
            raise _DocError(exc.message, node.start_mark.line, node.start_mark.column) from None
        except ValueError:
            raise _DocError(f"not an integer: {text[:40]!r}", node.start_mark.line, node.start_mark.column) from None

    def _construct_float(self, node: ScalarNode) -> float:
        text = str(self.construct_scalar(node))
        try:
            return _float_value(text)
        except ValueError:
            try:
                return float(self._construct_int(node))
            except (_DocError, OverflowError):
                raise _DocError(f"not a number: {text[:40]!r}", node.start_mark.line,
                                node.start_mark.column) from None

    def _construct_bool(self, node: ScalarNode) -> bool:
        text = str(self.construct_scalar(node))
        if text.lower() not in ("true", "false"):
            raise _DocError(f"not true or false: {text[:40]!r}", node.start_mark.line, node.start_mark.column)
        return text.lower() == "true"

    def _construct_null(self, node: ScalarNode) -> None:
        text = str(self.construct_scalar(node))
        if text not in ("", "~", "null", "Null", "NULL"):
            raise _DocError(f"not null: {text[:40]!r}", node.start_mark.line, node.start_mark.column)
        return None

    def _construct_seq(self, node: SequenceNode) -> Any:
        if not isinstance(node, SequenceNode):
            raise _DocError("expected a list", node.start_mark.line, node.start_mark.column)
        out: list[Any] = []
        yield out
        out.extend(self.construct_sequence(node))

    def _construct_map(self, node: MappingNode) -> Any:
        out: dict[Any, Any] = {}
        yield out
        out.update(self.construct_mapping(node))

    def _construct_undefined(self, node: Node) -> NoReturn:
        raise _DocError(f"unsupported tag {node.tag!r} (only plain YAML values: text, numbers, true/false, "
                        f"null, lists, mappings)", node.start_mark.line, node.start_mark.column)


for _tag, _fn in (("str", _StrictLoader._construct_str), ("int", _StrictLoader._construct_int),
                  ("float", _StrictLoader._construct_float), ("bool", _StrictLoader._construct_bool),
                  ("null", _StrictLoader._construct_null), ("seq", _StrictLoader._construct_seq),
                  ("map", _StrictLoader._construct_map)):
    _StrictLoader.add_constructor(_TAG + _tag, _fn)  # type: ignore[type-var]
_StrictLoader.add_constructor(None, _StrictLoader._construct_undefined)  # type: ignore[type-var]


def parse_yaml(text: str, source: str = "<yaml>") -> Any:
    """Parse one YAML document strictly (module docstring).

    Parameters
    ----------
    text : str
        The document (a leading byte-order mark is ignored).
    source : str
        The file name for error messages.

    Returns
    -------
    Any
        ``None`` for an empty document, else plain Python values (dict, list, str, int, float,
        bool, None).

    Raises
    ------
    InputError
        Naming ``source`` and the line: a syntax error, a duplicate key, an unsupported tag or
        merge key, a bound exceeded, or more than one document.
    """
    text = _strip_bom(text)
    try:
        loader = _StrictLoader(text)
    except yaml.reader.ReaderError as exc:
        pos = int(exc.position)
        line = text.count("\n", 0, pos)
        col = pos - (text.rfind("\n", 0, pos) + 1)
        char = exc.character if isinstance(exc.character, int) else ord(str(exc.character)[:1] or "?")
        raise _input_error(_DocError(f"cannot parse YAML: character U+{char:04X} is not allowed in YAML "
                                     f"(write it as an escape in double quotes)", line, col), source) from None
    try:
        return loader.get_single_data()
    except _DocError as exc:
        raise _input_error(exc, source) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or type(exc).__name__
        if "expected a single document" in str(exc.context or ""):
            problem = "holds more than one document (---); give one"
        raise _input_error(_DocError(f"cannot parse YAML: {problem}", mark.line if mark else None,
                                     mark.column if mark else None), source) from None
    except yaml.YAMLError as exc:
        raise InputError(f"cannot parse YAML: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}",
                         source=source) from None
    except RecursionError:  # pragma: no cover - the depth bound comes first
        raise InputError(f"nested more than {MAX_DEPTH} levels deep", source=source) from None
    finally:
        loader.dispose()


# ---------------------------------------------------------------------------------------------
# JSON (the C parser first; on any doubt a small position-tracking parser says where)

class _Retry(Exception):
    """The fast parser met something the checking parser must locate."""


def _fast_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):
        raise _Retry
    return out


def _fast_int(text: str) -> int:
    if len(text.lstrip("-").lstrip("0")) > MAX_INT_DIGITS:
        raise _Retry
    return int(text)


def _fast_constant(text: str) -> Any:
    raise _Retry


def _walk_ok(value: Any) -> bool:
    """Depth and surrogates of a parsed JSON value, without recursion."""
    stack: list[tuple[Any, int]] = [(value, 1)]
    while stack:
        v, depth = stack.pop()
        if depth > MAX_DEPTH:
            return False
        if isinstance(v, str):
            if _has_surrogate(v):
                return False
        elif isinstance(v, dict):
            for k, x in v.items():
                if _has_surrogate(k):
                    return False
                if isinstance(x, (dict, list, str)):
                    stack.append((x, depth + 1))
        elif isinstance(v, list):
            stack.extend((x, depth + 1) for x in v if isinstance(x, (dict, list, str)))
    return True


_WS = re.compile(r"[ \t\n\r]*")
_NUMBER = re.compile(r"(-?(?:0|[1-9][0-9]*))(\.[0-9]+)?([eE][-+]?[0-9]+)?")


class _JsonChecker:
    """A recursive-descent JSON parser that knows where it is (used to explain errors)."""

    def __init__(self, text: str) -> None:
        self.s = text

    def fail(self, message: str, pos: int) -> NoReturn:
        line = self.s.count("\n", 0, pos)
        col = pos - (self.s.rfind("\n", 0, pos) + 1)
        raise _DocError(message, line, col)

    def ws(self, pos: int) -> int:
        m = _WS.match(self.s, pos)
        assert m is not None
        return m.end()

    def string(self, pos: int) -> tuple[str, int]:
        try:
            value, end = _scanstring(self.s, pos + 1, True)
        except JSONDecodeError as exc:
            self.fail(exc.msg, exc.pos)
        if _has_surrogate(value):
            self.fail("text holds an unpaired UTF-16 surrogate escape", pos)
        return value, end

    def value(self, pos: int, depth: int) -> tuple[Any, int]:
        s = self.s
        if pos >= len(s):
            self.fail("expecting a value, found the end of the file", pos)
        c = s[pos]
        if c in "{[":
            if depth >= MAX_DEPTH:
                self.fail(f"nested more than {MAX_DEPTH} levels deep", pos)
            return (self.obj if c == "{" else self.arr)(pos, depth + 1)
        if c == '"':
            return self.string(pos)
        for word, val in (("true", True), ("false", False), ("null", None)):
            if s.startswith(word, pos):
                return val, pos + len(word)
        for word in ("NaN", "Infinity", "-Infinity"):
            if s.startswith(word, pos):
                self.fail(f"{word} is not JSON (write a number or null)", pos)
        m = _NUMBER.match(s, pos)
        if m is None:
            self.fail("expecting a value", pos)
        integer, frac, exp = m.groups()
        if frac is None and exp is None:
            digits = integer.lstrip("-").lstrip("0")
            if len(digits) > MAX_INT_DIGITS:
                self.fail(f"integer with {len(digits)} digits (at most {MAX_INT_DIGITS} are accepted)", pos)
            return int(integer), m.end()
        return float(m.group(0)), m.end()

    def obj(self, pos: int, depth: int) -> tuple[dict[str, Any], int]:
        s = self.s
        out: dict[str, Any] = {}
        where: dict[str, int] = {}
        pos = self.ws(pos + 1)
        if s.startswith("}", pos):
            return out, pos + 1
        while True:
            if not s.startswith('"', pos):
                self.fail("expecting a key in double quotes", pos)
            key_pos = pos
            key, pos = self.string(pos)
            if key in where:
                first = s.count("\n", 0, where[key]) + 1
                self.fail(f"duplicate key {key[:60]!r} (first at line {first})", key_pos)
            where[key] = key_pos
            pos = self.ws(pos)
            if not s.startswith(":", pos):
                self.fail("expecting ':' after the key", pos)
            out[key], pos = self.value(self.ws(pos + 1), depth)
            pos = self.ws(pos)
            if s.startswith("}", pos):
                return out, pos + 1
            if not s.startswith(",", pos):
                self.fail("expecting ',' or '}'", pos)
            pos = self.ws(pos + 1)

    def arr(self, pos: int, depth: int) -> tuple[list[Any], int]:
        s = self.s
        out: list[Any] = []
        pos = self.ws(pos + 1)
        if s.startswith("]", pos):
            return out, pos + 1
        while True:
            v, pos = self.value(pos, depth)
            out.append(v)
            pos = self.ws(pos)
            if s.startswith("]", pos):
                return out, pos + 1
            if not s.startswith(",", pos):
                self.fail("expecting ',' or ']'", pos)
            pos = self.ws(pos + 1)

    def document(self) -> Any:
        pos = self.ws(0)
        value, pos = self.value(pos, 0)
        pos = self.ws(pos)
        if pos != len(self.s):
            self.fail("extra data after the JSON value", pos)
        return value


def parse_json(text: str, source: str = "<json>") -> Any:
    """Parse a JSON document strictly (module docstring).

    Raises
    ------
    InputError
        Naming ``source``, the line and column: a syntax error, a duplicate key, ``NaN`` /
        ``Infinity``, an integer of more than :data:`MAX_INT_DIGITS` digits, nesting deeper than
        :data:`MAX_DEPTH`, an unpaired surrogate escape.
    """
    text = _strip_bom(text)
    try:
        value = json.loads(text, object_pairs_hook=_fast_pairs, parse_int=_fast_int,
                           parse_constant=_fast_constant)
        if _walk_ok(value):
            return value
    except JSONDecodeError as exc:
        raise _input_error(_DocError(f"not JSON: {exc.msg}", exc.lineno - 1, exc.colno - 1), source) from None
    except (_Retry, RecursionError):
        pass
    try:
        return _JsonChecker(text).document()
    except _DocError as exc:
        raise _input_error(exc, source) from None
    except RecursionError:  # pragma: no cover - MAX_DEPTH is far below the interpreter's limit
        raise InputError(f"nested more than {MAX_DEPTH} levels deep", source=source) from None


# ---------------------------------------------------------------------------------------------
# files

def read_yaml(path: str | os.PathLike[str], *, max_bytes: int = MAX_YAML_BYTES) -> Any:
    """Read and parse a YAML file (checked by :func:`lrta_mav.fsutil.read_text` first)."""
    return parse_yaml(read_text(path, max_bytes=max_bytes), source=str(path))


def read_json(path: str | os.PathLike[str], *, max_bytes: int = MAX_JSON_BYTES) -> Any:
    """Read and parse a JSON file (checked by :func:`lrta_mav.fsutil.read_text` first)."""
    return parse_json(read_text(path, max_bytes=max_bytes), source=str(path))


__all__ = ["MAX_DEPTH", "MAX_INT_DIGITS", "MAX_JSON_BYTES", "MAX_NODES", "MAX_YAML_BYTES", "parse_json",
           "parse_yaml", "read_json", "read_yaml"]
