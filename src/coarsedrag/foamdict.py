"""Writing OpenFOAM dictionaries from Python values, in one place.

Mappings become ``{ ... }`` blocks, lists and tuples ``( ... )``, booleans
``yes``/``no``, numbers are printed with 12 significant digits, and strings are
written as they are (an OpenFOAM word, or anything already formatted such as
``"uniform (0 0 0)"``). Use :class:`Quoted` for a string that must be quoted.
The generated files are checked with ``foamDictionary`` in the tests.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

BANNER = "/* written by coarsedrag; regenerate instead of editing */\n"


class Quoted(str):
    """A string written with double quotes."""


def _scalar(value: Any) -> str:
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        return f"{float(value):.12g}"
    if isinstance(value, Quoted):
        return f'"{value}"'
    if isinstance(value, str):
        return value
    raise TypeError(f"cannot write {value!r} ({type(value).__name__}) to an OpenFOAM dictionary")


def _value(value: Any) -> str:
    if isinstance(value, Sequence | np.ndarray) and not isinstance(value, str):
        return "(" + " ".join(_value(v) for v in value) + ")"
    return _scalar(value)


def _entries(entries: Mapping[str, Any], indent: int) -> list[str]:
    pad = "    " * indent
    lines: list[str] = []
    for key, value in entries.items():
        if isinstance(value, Mapping):
            lines += [f"{pad}{key}", f"{pad}{{"]
            lines += _entries(value, indent + 1)
            lines.append(f"{pad}}}")
        elif value is None:
            lines.append(f"{pad}{key};")
        else:
            lines.append(f"{pad}{key:<15} {_value(value)};")
    return lines


def dumps(entries: Mapping[str, Any], object_name: str, cls: str = "dictionary") -> str:
    """The text of a FoamFile with header ``object_name``/``cls`` and ``entries``."""
    header = {"version": 2.0, "format": "ascii", "class": cls, "object": object_name}
    lines = [BANNER.rstrip(), "FoamFile", "{"]
    lines += _entries(header, 1)
    lines += ["}", ""]
    lines += _entries(entries, 0)
    return "\n".join(lines) + "\n"


def write(path: Path, entries: Mapping[str, Any], cls: str = "dictionary") -> Path:
    """Write ``entries`` as the FoamFile ``path`` (object name = file name)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps(entries, path.name, cls))
    return path


def write_vector_field(path: Path, vectors: np.ndarray, object_name: str | None = None) -> Path:
    """A ``vectorField`` file (e.g. kinematicCloudPositions) of ``vectors`` (N, 3)."""
    vectors = np.asarray(vectors, dtype=np.float64)
    header = dumps({}, object_name or path.name, "vectorField").rstrip("\n")
    body = "\n".join(f"({x:.12g} {y:.12g} {z:.12g})" for x, y, z in vectors)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"{header}\n{len(vectors)}\n(\n{body}\n)\n")
    return path


def write_label_list(path: Path, labels: np.ndarray, object_name: str | None = None) -> Path:
    """A ``labelList`` file (e.g. a manual decomposition's cellDecomposition)."""
    labels = np.asarray(labels, dtype=np.int64)
    header = dumps({}, object_name or path.name, "labelList").rstrip("\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"{header}\n{len(labels)}\n(\n" + "\n".join(map(str, labels)) + "\n)\n")
    return path
