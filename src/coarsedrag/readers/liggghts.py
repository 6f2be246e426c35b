"""LIGGGHTS ``dump custom`` files (one frame per file, e.g. ``dump.<step>``).

A frame is read in one pass with numpy; columns are looked up by name, so any column
order works. Rows are returned sorted by ``id``. Truncated frames, missing columns and
non-numeric rows are refused with the file named.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray


class DumpError(ValueError):
    """A dump file that cannot be read; the message names the file and the problem."""


@dataclass
class Frame:
    step: int
    box: NDArray[np.float64]  # (3, 2) lower/upper bounds
    columns: dict[str, NDArray[np.float64]]

    @property
    def n(self) -> int:
        return int(self.columns["id"].shape[0])

    def vector(self, *names: str) -> NDArray[np.float64]:
        return np.column_stack([self.columns[n] for n in names])


def read_frame(path: str | Path, require: tuple[str, ...] = ("id", "x", "y", "z")) -> Frame:
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except FileNotFoundError:
        raise DumpError(f"{path}: missing") from None
    except UnicodeDecodeError:
        raise DumpError(f"{path}: not a text dump (binary or corrupt)") from None
    try:
        step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
        n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
        b = next(i for i, s in enumerate(lines) if s.startswith("ITEM: BOX BOUNDS"))
        box = np.array([[float(v) for v in lines[b + k].split()[:2]] for k in (1, 2, 3)])
        head = next(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    except (ValueError, StopIteration, IndexError):
        raise DumpError(
            f"{path}: not a LIGGGHTS dump custom frame (TIMESTEP / NUMBER OF ATOMS / "
            "BOX BOUNDS / ATOMS header missing or unreadable)"
        ) from None
    names = lines[head].split()[2:]
    missing = [c for c in require if c not in names]
    if missing:
        raise DumpError(f"{path}: columns {missing} missing (the dump has {names})")
    rows = lines[head + 1 : head + 1 + n]
    if len(rows) != n:
        raise DumpError(f"{path}: header says {n} atoms, found {len(rows)} rows (truncated?)")
    try:
        data = np.loadtxt(rows, ndmin=2, dtype=np.float64) if n else np.zeros((0, len(names)))
    except ValueError as exc:
        raise DumpError(f"{path}: unreadable numbers ({exc})") from None
    if data.shape[1] != len(names):
        raise DumpError(f"{path}: {data.shape[1]} numbers per row for {len(names)} columns")
    if not np.all(np.isfinite(data)):
        raise DumpError(f"{path}: non-finite values (NaN or inf) in the particle data")
    order = np.argsort(data[:, names.index("id")], kind="stable")
    data = data[order]
    return Frame(step, box, {c: np.ascontiguousarray(data[:, i]) for i, c in enumerate(names)})


STEP = re.compile(r"\.(\d+)$")


def frames(prefix: str | Path) -> dict[int, Path]:
    """Dump files ``<prefix>.<step>`` by step."""
    prefix = Path(prefix)
    out = {}
    for p in prefix.parent.glob(prefix.name + ".*"):
        m = STEP.search(p.name)
        if m:
            out[int(m.group(1))] = p
    return dict(sorted(out.items()))
