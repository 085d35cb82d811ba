"""Typed configurations layered from YAML: defaults, then a file, then texts, each through
Drake's ``yaml_load_typed`` (the idiom of Drake's ``hardware_sim`` example)."""

from collections.abc import Iterable
from pathlib import Path

from pydrake.common.yaml import yaml_load_typed

from drake_vs.errors import ConfigError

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
    try:
        if filename is not None:
            if not Path(filename).is_file():
                raise ConfigError(f"no such {what} file: {filename}")
            result = yaml_load_typed(schema=schema, filename=str(filename), defaults=result)
        for text in texts:
            result = yaml_load_typed(schema=schema, data=text, defaults=result)
    except ConfigError:
        raise
    except Exception as error:  # yaml_load_typed raises RuntimeError, PyYAML its own errors.
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
        renamed = renamed_field_error(
            name for name in RENAMED_FIELDS if f"'{name}'" in first_line)
        if renamed is not None:
            raise renamed from None
        if isinstance(error, AssertionError):  # pydrake's: a value where fields belong
            first_line = f"expected a mapping of fields, got {first_line}"
        raise ConfigError(f"{what}: {first_line}") from None
    return result
