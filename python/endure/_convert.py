"""Python values to the text the C++ core takes, and runs.csv text back to Python values."""

import numbers
import os
import re

import numpy as np

from . import _endure


def toml_value(value, nested=False):
    """`value` as TOML text: bool, int, float, str, lists and tuples, dicts (inline tables).

    At the top level a str is passed as written, as `endure run --set key=TEXT` takes it (a bare
    word for string keys, or any TOML value); inside a list or dict it becomes a TOML string.
    """
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # shortest text that reads back to the same double
    if isinstance(value, str):
        return _toml_string(value) if nested else value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v, nested=True) for v in value) + "]"
    if isinstance(value, dict):
        items = (f"{_toml_key(k)} = {toml_value(v, nested=True)}" for k, v in value.items())
        return "{" + ", ".join(items) + "}"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scenario value")


def _toml_string(text):
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    escaped = re.sub(r"[\x00-\x1f\x7f]", lambda m: f"\\u{ord(m.group()):04x}", escaped)
    return f'"{escaped}"'


def _toml_key(key):
    key = str(key)
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else _toml_string(key)


def override_assignments(overrides):
    """["key=value", ...] from a mapping {key: value} (in its order) or a sequence of
    "key=value" strings (as `--set` takes them)."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={toml_value(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a dict or a list of 'key=value' strings, got a str")
    assignments = list(overrides)
    for a in assignments:
        if not isinstance(a, str):
            raise TypeError(f"overrides: expected 'key=value' strings, got {a!r}")
    return assignments


def scenario_argument(scenario):
    """None, an endure.Scenario, or a path (str or os.PathLike) as str."""
    if scenario is None or isinstance(scenario, _endure.Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return os.fspath(scenario)
    raise TypeError(f"scenario: expected None, a path or an endure.Scenario, got {scenario!r}")


def whole_number(name, value, none_means=-1):
    """A non-negative int option (seed, iterations); None becomes `none_means` (the scenario's
    own value). Raises endure.InputError naming the option otherwise, as the CLI does."""
    if value is None:
        return none_means
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0 \
            or value > 2**63 - 1:
        raise input_error(name, f"expected a whole number from 0 to 2^63 - 1, got {value!r}")
    return int(value)


def input_error(key, message):
    """An endure.InputError for one problem with argument `key` (no file)."""
    error = _endure.InputError(f"{key}: {message}")
    error.problems = [("", key, message)]
    return error


_INTEGER = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|[+-]?(inf|nan)")


def csv_value(column, text):
    """One runs.csv field as a Python value: empty is None, numbers are int or float, anything
    else (names, labels) stays text. Columns named *_hash are hex digits and stay text."""
    if text == "":
        return None
    if column.endswith("_hash"):
        return text
    if _INTEGER.fullmatch(text):
        return int(text)
    if _FLOAT.fullmatch(text):
        return float(text)
    return text


def tidy_row(header, fields):
    """A runs.csv row as a dict of Python values, in header order."""
    return {column: csv_value(column, text) for column, text in zip(header, fields)}
