"""Reading the files a user gives: text refused when missing, huge or undecodable, and YAML read
strictly (libyaml's safe loader, duplicate keys refused, 1e3 a number). One reader for mission
files (``formats``) and parameter files (the vehicle's, the autopilot's, the sensors'); each layer
passes its own error type, so that a refusal names the file, the item and the rule in that
layer's terms.
"""

from __future__ import annotations

import re
import reprlib
from importlib import resources
from pathlib import Path

import yaml

from smoothflight.errors import RuleError

_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's parser when PyYAML has it: several times faster, and it refuses nesting deeper than
1000 levels at once instead of after a recursion through the whole document."""


class StrictLoader(_SAFE_LOADER):  # type: ignore[valid-type,misc]  # the base is chosen at run time
    """Safe loader that refuses a key repeated in one mapping (PyYAML keeps the last silently)."""


def _construct_mapping(loader: StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    mapping: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, "a mapping key must be a plain value", key_node.start_mark
            ) from None
        if key in mapping:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        mapping[key] = loader.construct_object(value_node, deep=deep)
    return mapping


StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
# YAML 1.1 (PyYAML) reads 1e3 as a string; YAML 1.2 and JSON read it as a number, and so do we.
StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def read_user_text(path: str | Path, error: type[RuleError], what: str, limit_bytes: int) -> str:
    """The file's text as UTF-8 (a BOM is allowed), refusing a missing, huge or undecodable file
    with ``error`` (``what`` names the kind of file in the message)."""
    source = str(path)
    file = Path(path)
    try:
        size = file.stat().st_size
    except FileNotFoundError:
        raise error(source, "no such file") from None
    except OSError as problem:
        raise error(source, f"cannot read: {problem.strerror}") from None
    if file.is_dir():
        raise error(source, f"is a directory, not a {what}")
    if size > limit_bytes:
        raise error(source, f"file is {size} bytes; {what}s are limited to {limit_bytes} bytes")
    try:
        with file.open("rb") as handle:
            data = handle.read(limit_bytes + 1)
    except OSError as problem:
        raise error(source, f"cannot read: {problem.strerror}") from None
    if len(data) > limit_bytes:
        # A pipe, a device or a file still growing: its size was not known before reading.
        raise error(source, f"more than {limit_bytes} bytes; {what}s are limited to that")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as problem:
        raise error(source, f"not UTF-8 text (byte {problem.start}: {data[problem.start]:#04x})") from None
    if "\x00" in text:
        raise error(source, f"contains NUL bytes: not a text {what}")
    return text


def parse_strict_yaml(text: str, source: str, error: type[RuleError]) -> object:
    """The YAML document of ``text`` (:class:`StrictLoader`); any problem is one ``error`` naming
    the line (or the character) and what is wrong."""
    try:
        return yaml.load(text, Loader=StrictLoader)
    except yaml.MarkedYAMLError as problem:
        mark = problem.problem_mark or problem.context_mark
        where = f"line {mark.line + 1}" if mark else "document"
        rule = problem.problem or problem.context or "invalid YAML"
        if mark and _character_at(text, mark.line, mark.column) == "\t":
            # The parser's own words ("found character that cannot start any token") do not name the tab.
            rule = "tabs are not allowed in YAML; use spaces"
        raise error(source, f"not valid YAML: {rule}", where) from None
    except yaml.reader.ReaderError as problem:
        # Its str() is two lines; a control character is named by its code and position.
        rule = f"not valid YAML: {problem.reason} (character #x{problem.character:04x})"
        raise error(source, rule, f"character {problem.position + 1}") from None
    except yaml.YAMLError as problem:
        raise error(source, "not valid YAML: " + " ".join(str(problem).split())) from None
    except RecursionError:
        raise error(source, "not valid YAML: nested too deeply") from None
    except ValueError as problem:
        # PyYAML's int() of a literal longer than Python's digit limit.
        raise error(source, f"not valid YAML: {problem}") from None


def _character_at(text: str, line: int, column: int) -> str:
    """The character at a parser mark's 0-based line and column ("" past the text)."""
    lines = text.splitlines()
    return lines[line][column] if line < len(lines) and column < len(lines[line]) else ""


MAX_PARAMETER_FILE_BYTES = 1 << 20
"""Parameter files hold tens of numbers; one of more than 1 MiB is refused before it is parsed."""


def read_parameter_file(path: str | Path | None, packaged: str, error: type[RuleError]) -> tuple[object, str]:
    """The YAML document of the parameter file at ``path`` (None: the packaged ``data/<packaged>``)
    and the name its errors give it."""
    if path is None:
        source = f"smoothflight/data/{packaged}"
        text = resources.files("smoothflight").joinpath("data", packaged).read_text(encoding="utf-8")
    else:
        source = str(path)
        text = read_user_text(path, error, "parameter file", MAX_PARAMETER_FILE_BYTES)
    return parse_strict_yaml(text, source, error), source


def parameter_float(value: object, source: str, item: str, error: type[RuleError]) -> float:
    """A parameter file's number as a float, or ``error`` naming ``source`` and ``item``: a bool or
    a non-number is refused, and so is an integer beyond the float range (YAML reads 1e400 as inf,
    but an integer written out in 400 digits stays an int that ``float`` cannot take)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise error(source, f"must be a number, got {reprlib.repr(value)}", item)
    try:
        return float(value)
    except OverflowError:
        raise error(source, "must be a number, got an integer too large for a float", item) from None
