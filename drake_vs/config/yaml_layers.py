"""Typed configurations layered from YAML: defaults, then a file, then texts, each through
Drake's ``yaml_load_typed`` (the idiom of Drake's ``hardware_sim`` example)."""

import dataclasses as dc
import typing
from collections.abc import Iterable
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump, yaml_load_data, yaml_load_typed

from drake_vs.errors import ConfigError, did_you_mean

# Fields that were renamed: old spelling → new. Either way in, the error names the new one.
RENAMED_FIELDS = {"initial_pose_D": "X_DC_initial"}


def renamed_field_error(names: Iterable[str]) -> ConfigError | None:
    """The error for the first renamed field among ``names``, if any."""
    for name in names:
        if name in RENAMED_FIELDS:
            return ConfigError(f"{name} was renamed {RENAMED_FIELDS[name]}: write "
                               f"{RENAMED_FIELDS[name]} (the same value)")
    return None


def layer_yaml(schema, defaults, *, filename: str | Path | None = None,
               texts: Iterable[str] = (), what: str = "configuration"):
    """``defaults``, then a YAML file, then YAML texts, each through ``yaml_load_typed``.

    Raises:
        ConfigError: for a missing file, an unknown field, a wrong type or bad YAML (one
            line, naming ``what``).
    """
    result = defaults
    layer = what  # the layer being read, for a YAML error's line and column
    try:
        if filename is not None:
            layer = f"the {what} file {filename}"
            if not Path(filename).exists():
                raise ConfigError(f"no such {what} file: {filename}")
            if not Path(filename).is_file():
                raise ConfigError(f"the {what} file {filename} is not a regular file")
            check_unique_keys(Path(filename).read_text(encoding="utf-8"),
                              f"the {what} file {filename}")
            loaded = yaml_load_typed(schema=schema, filename=str(filename), defaults=result)
            result = with_paths_from(loaded, result, Path(filename).parent)
        layer = what
        for text in texts:
            if text.strip():  # an empty text changes nothing
                check_unique_keys(text, what)
                result = yaml_load_typed(schema=schema, data=text, defaults=result)
    except ConfigError:
        raise
    except Exception as error:  # yaml_load_typed raises RuntimeError, PyYAML its own errors.
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
        renamed = renamed_field_error(
            name for name in RENAMED_FIELDS if f"'{name}'" in first_line)
        if renamed is not None:
            raise renamed from None
        if isinstance(error, UnicodeDecodeError):
            raise ConfigError(f"the {what} file {filename} is not UTF-8 text") from None
        if isinstance(error, yaml.MarkedYAMLError) and error.problem_mark is not None:
            mark = error.problem_mark
            raise ConfigError(f"{layer}: not valid YAML at line {mark.line + 1}, column "
                              f"{mark.column + 1}: {error.problem}") from None
        unknown = _unknown_field(schema, filename, texts) if "unknown to the schema" in \
            first_line else None
        if unknown is not None:
            raise ConfigError(f"{what}: {unknown}") from None
        if isinstance(error, AssertionError):  # pydrake's: a value where fields belong
            first_line = f"expected a mapping of fields, got {first_line}"
        field = _failing_field(schema, result, filename, texts)
        if field is not None and f"'{field.rsplit('.', 1)[-1]}'" not in first_line:
            first_line = f"{field}: {first_line}"
        if "yaml data of type <class 'bool'>" in first_line and "<class 'str'>" in first_line:
            first_line += (" (YAML reads an unquoted true, false, yes, no, on or off as a "
                           "boolean: quote it" + (", or write the estimator true-pose)"
                                                  if "'estimator'" in first_line else ")"))
        raise ConfigError(f"{what}: {first_line}") from None
    return result


def check_unique_keys(text: str, where: str) -> None:
    """Raise ConfigError for a key written twice in one YAML mapping of ``text``.

    YAML 1.2 requires a mapping's keys to be unique; PyYAML and Drake's loader both keep the
    last value silently. The check composes the node tree (no object is constructed); text
    that does not parse is left to the loader, whose message names the fault.
    """
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return
    pending = [root] if root is not None else []
    while pending:
        node = pending.pop()
        if isinstance(node, yaml.SequenceNode):
            pending.extend(node.value)
        elif isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode):
                    line = key.start_mark.line + 1
                    if key.value in seen:
                        lines = (f"line {line}" if seen[key.value] == line
                                 else f"lines {seen[key.value]} and {line}")
                        raise ConfigError(f"{where}: the key {key.value!r} is written twice "
                                          f"in one mapping ({lines}); keep one")
                    seen[key.value] = line
                pending.append(value)


def with_paths_from(loaded, before, folder: Path):
    """``loaded`` with each relative file path a file layer set (a ``*_file`` field that
    differs from ``before``; None: no earlier value) taken relative to ``folder``, the
    file's own folder, as a configuration file's paths are read (a path given on the
    command line stays relative to the working folder)."""
    if not dc.is_dataclass(loaded):
        return loaded
    changed = {}
    for field in dc.fields(loaded):
        if not field.init:
            continue
        value = getattr(loaded, field.name)
        old = getattr(before, field.name, None) if before is not None else None
        if (field.name.endswith("_file") and isinstance(value, str) and value != old
                and value and not Path(value).is_absolute()):
            changed[field.name] = str(folder / value)
        elif dc.is_dataclass(value) and (new := with_paths_from(
                value, old if dc.is_dataclass(old) else None, folder)) is not value:
            changed[field.name] = new
    return dc.replace(loaded, **changed) if changed else loaded


def _layers(filename, texts) -> list:
    """Each layer's YAML data, the file's first."""
    return [yaml_load_data(data=text) for text in (
        [Path(filename).read_text(encoding="utf-8")] if filename is not None else []
    ) + [text for text in texts if text.strip()]]


def _dataclass_of(hint) -> type | None:
    """The dataclass a field's type holds: itself, in an Optional, or a list's items."""
    for candidate in (hint, *typing.get_args(hint)):
        if dc.is_dataclass(candidate):
            return candidate
        for inner in typing.get_args(candidate):
            if dc.is_dataclass(inner):
                return inner
    return None


def _unknown_in(schema, data, prefix: str) -> str | None:
    """"unknown field a.b; did you mean …? valid fields of a: …" for the first key of
    ``data`` that ``schema`` (or a nested dataclass) does not have, or None."""
    if isinstance(data, list):
        return next((found for i, item in enumerate(data)
                     if (found := _unknown_in(schema, item, f"{prefix[:-1]}[{i}].")) is not None),
                    None)
    if not isinstance(data, dict) or not dc.is_dataclass(schema):
        return None
    hints = typing.get_type_hints(schema)
    names = [field.name for field in dc.fields(schema) if field.init]
    for key, value in data.items():
        if key not in names:
            where = f"of {prefix[:-1]}" if prefix else "of the schema"
            return (f"unknown field {prefix}{key}; valid fields {where}: {', '.join(names)}"
                    + did_you_mean(key, names))
        nested = _dataclass_of(hints.get(key))
        if nested is not None and (found := _unknown_in(nested, value, f"{prefix}{key}.")):
            return found
    return None


def _unknown_field(schema, filename, texts) -> str | None:
    try:
        return next((found for data in _layers(filename, texts)
                     if (found := _unknown_in(schema, data, "")) is not None), None)
    except Exception:
        return None


def _failing_field(schema, defaults, filename, texts) -> str | None:
    """The dotted name of the first field whose value alone does not load (for the error
    message: Drake's and PyYAML's often name only the value), if one can be found."""
    try:
        return next((found for data in _layers(filename, texts)
                     if (found := _first_bad_field(schema, defaults, data, "")) is not None),
                    None)
    except Exception:
        return None


def _first_bad_field(schema, defaults, data, prefix: str) -> str | None:
    if not isinstance(data, dict) or not dc.is_dataclass(schema):
        return None
    hints = typing.get_type_hints(schema)
    for key, value in data.items():
        try:
            yaml_load_typed(schema=schema, data=yaml_dump({key: value}), defaults=defaults)
            continue
        except Exception:
            pass
        nested = [t for t in (typing.get_args(hints.get(key)) or (hints.get(key),))
                  if dc.is_dataclass(t)]
        if nested and isinstance(value, dict):
            inner = getattr(defaults, key, None)
            found = _first_bad_field(nested[0], inner if inner is not None else nested[0](),
                                     value, f"{prefix}{key}.")
            if found is not None:
                return found
        return f"{prefix}{key}"
    return None
