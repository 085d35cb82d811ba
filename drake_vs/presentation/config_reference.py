"""The YAML field reference: every field of the configuration dataclasses, with its type,
default and comment, read from the classes themselves so that it cannot go stale
(docs/configuration.md).

A field's comment is the block of ``#`` (or ``#:``) lines directly above it in its class.
Nested dataclasses (and Drake's ``SimulatorConfig``) get sections of their own, linked from
the fields that hold them.
"""

import ast
import dataclasses as dc
import inspect
import math
import re
import textwrap
import types
import typing

from pydrake.common.schema import Transform
from pydrake.systems.analysis import SimulatorConfig

# Drake's SimulatorConfig documents its fields in C++ only; in this project's words.
SIMULATOR_CONFIG_FIELDS = {
    "integration_scheme": "The integrator, by name: runge_kutta5 (Dormand–Prince 5(4), as "
    "Simulink's ode45) by default; any of Drake's but cenic.",
    "max_step_size": "The largest step, s.",
    "accuracy": "The error-controlled integrator's target accuracy (relative).",
    "use_error_control": "Whether steps are error-controlled (variable); false: fixed "
    "steps of max_step_size.",
    "start_time": "The initial time, s; must be 0.",
    "target_realtime_rate": "0 runs as fast as possible; r > 0 paces the run to r × real "
    "time.",
    "publish_every_time_step": "Drake's per-step publishing (the loggers log every step "
    "anyway).",
}


@dc.dataclass(frozen=True)
class FieldDoc:
    """One row of the reference."""

    name: str
    type: str  # Markdown, nested sections linked
    default: str  # Markdown
    comment: str


def anchor(cls: type) -> str:
    """The label of a class's section."""
    return f"yaml-{cls.__name__.lower()}"


def field_comments(cls: type) -> dict[str, str]:
    """The comment block directly above each annotated field in the source of the class,
    or of the dataclass it inherits the field from."""
    comments = {}
    for klass in reversed(cls.__mro__):
        if dc.is_dataclass(klass):
            comments |= _own_field_comments(klass)
    return comments


def _own_field_comments(cls: type) -> dict[str, str]:
    source = textwrap.dedent(inspect.getsource(cls))
    lines = source.splitlines()
    (classdef,) = ast.parse(source).body
    comments = {}
    for node in classdef.body:
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            block, row = [], node.lineno - 2
            while row >= 0 and lines[row].strip().startswith("#"):
                block.insert(0, lines[row].strip().lstrip("#:").strip())
                row -= 1
            comments[node.target.id] = _yaml_words(" ".join(block))
    return comments


def _yaml_words(text: str) -> str:
    """Python's None, True and False as YAML says them."""
    return re.sub(r"\b(None|True|False)\b",
                  lambda m: {"None": "null", "True": "true", "False": "false"}[m[1]], text)


def _is_struct(kind) -> bool:
    return kind is SimulatorConfig or (isinstance(kind, type) and dc.is_dataclass(kind))


def _nested(kind) -> list[type]:
    """The dataclasses (and SimulatorConfig) inside a field's type."""
    if _is_struct(kind):
        return [kind]
    return [c for arg in typing.get_args(kind) for c in _nested(arg)]


def _type_text(kind) -> str:
    if kind is type(None):
        return "null"
    if _is_struct(kind):
        return f"[{kind.__name__}](#{anchor(kind)})"
    if kind is Transform:
        return "pose"
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_text(arg) for arg in args)
    if origin is list:
        return f"list of {_type_text(args[0])}"
    return {float: "number", int: "whole number", bool: "true or false",
            str: "text"}.get(kind, getattr(kind, "__name__", str(kind)))


def _value_text(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    if isinstance(value, Transform):
        pose = value.GetDeterministicValue()
        rotation = pose.rotation()
        angles = "none" if rotation.IsExactlyIdentity() else (
            f"rpy {[round(math.degrees(a), 6) for a in rotation.ToRollPitchYaw().vector()]}°")
        return f"translation {[float(p) for p in pose.translation()]} m, rotation {angles}"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list):
        return "[" + ", ".join(_item_text(item) for item in value) + "]"
    if _is_struct(type(value)):
        return f"see [{type(value).__name__}](#{anchor(type(value))})"
    return repr(value)


def _item_text(value) -> str:
    """A list item: a dataclass as YAML flow text of its fields."""
    if isinstance(value, type) or not dc.is_dataclass(value):
        return _value_text(value)
    return "{" + ", ".join(f"{f.name}: {_item_text(getattr(value, f.name))}"
                           for f in dc.fields(value)) + "}"


def _default(field: dc.Field):
    if field.default is not dc.MISSING:
        return field.default
    if field.default_factory is not dc.MISSING:
        return field.default_factory()
    return dc.MISSING


def struct_fields(cls: type, default=None) -> list[FieldDoc]:
    """The reference rows of a dataclass (or of Drake's SimulatorConfig, whose defaults are
    ``default``'s: the project's, not Drake's)."""
    if cls is SimulatorConfig:
        default = default if default is not None else SimulatorConfig()
        return [FieldDoc(f.name, _type_text(f.type), _value_text(getattr(default, f.name)),
                         SIMULATOR_CONFIG_FIELDS.get(f.name, "See Drake's SimulatorConfig."))
                for f in SimulatorConfig.__fields__]
    hints, comments = typing.get_type_hints(cls), field_comments(cls)
    rows = []
    for field in dc.fields(cls):
        default = _default(field)
        nested_docs = [(inspect.getdoc(c) or "").split("\n\n")[0] for c in _nested(
            hints[field.name]) if c is not SimulatorConfig]
        comment = comments.get(field.name) or " ".join(nested_docs).replace("\n", " ")
        rows.append(FieldDoc(field.name, _type_text(hints[field.name]),
                             "required" if default is dc.MISSING else _value_text(default),
                             comment))
    return rows


def structs_under(roots: list[type]) -> dict[type, object]:
    """Every dataclass reachable from the roots through their fields, each once, in order,
    with the default value of the first field that holds it (None if there is none)."""
    found: dict[type, object] = {}

    def visit(cls: type, default) -> None:
        if cls in found:
            return
        found[cls] = default
        if cls is not SimulatorConfig:
            hints = typing.get_type_hints(cls)
            for field in dc.fields(cls):
                value = _default(field)
                for nested in _nested(hints[field.name]):
                    visit(nested, value if isinstance(value, nested) else None)

    for root in roots:
        visit(root, None)
    return found


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def reference_markdown(roots: list[type], heading: str = "###") -> str:
    """One Markdown section per dataclass under the roots: a table of its fields."""
    parts = []
    for cls, default in structs_under(roots).items():
        doc = ("Drake's integrator settings (`pydrake.systems.analysis.SimulatorConfig`), "
               "applied by `ApplySimulatorConfig`." if cls is SimulatorConfig
               else (inspect.getdoc(cls) or "").split("\n\n")[0].replace("\n", " "))
        rows = ["| field | type | default | meaning |", "| --- | --- | --- | --- |"]
        rows += [f"| `{f.name}` | {_cell(f.type)} | {_cell(f.default)} | {_cell(f.comment)} |"
                 for f in struct_fields(cls, default)]
        parts.append(f"({anchor(cls)})=\n{heading} {cls.__name__}\n\n{doc}\n\n"
                     + "\n".join(rows) + "\n")
    return "\n".join(parts)
