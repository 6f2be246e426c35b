"""A written cloud's parcels put back in cell order, for a solver start that reads them.

OpenFOAM keeps a cloud's parcels in a list in the order it read or created them and walks
that list every step, reading and scattering cell data for each parcel. The packing writes
them in space order (in a fresh `clusters` run consecutive parcels are a median of 6 cells
apart); as they mix, the list order loses all relation to space (a median 6,000 cells apart
from about 17 tau_p on, of 21,000 per rank: bench/parcel_order.py), and each parcel's cell
data is a cache miss away from its predecessor's (in a clustered leg, 0.58x the CPU per step
when sorted: bench/figures/restart_cost_sort.txt). Every per-parcel list a time directory
holds is written in the same order, so rewriting each of them with one permutation, the
parcels sorted by cell, gives a restart the same cloud in an order that walks the mesh. The
parcels' identities (origProcId, origId) and values are untouched; only the order changes (the
solver's own sums over parcels may then round differently, and its random numbers fall to
other parcels).

Only ascii lists are rewritten (one entry per line, or OpenFOAM's one-line form for a short
list of numbers or vectors: what these cases write); a uniform list (``N{value}``) needs no
change; a binary file, a list whose length differs from the parcel count, or one with an
entry over several lines (a parcel's sub-list of more than 10 entries, as DPMFoam's collision
records of a parcel with many contacts) is refused with a message naming it, and nothing is
rewritten then. OpenFOAM reads a cloud in file order and matches its collision records by
the parcels' identities, so the order carries no meaning of its own.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .atomic import output
from .readers.openfoam import FoamReadError, is_binary

_SHORT = re.compile(r"(\d+)\((.*)\)")
_GROUP = re.compile(r"\([^()]*\)")
# the files from which the parcels' cells are read, in order of preference
CELL_SOURCES = ("coordinates", "positions")


def _split(path: Path, text: str) -> tuple[str, int, list[str], str] | None:
    """(head, count, entry lines, tail) of a file's one list, None for a uniform list."""
    close = text.find("}", text.find("FoamFile"))
    if close < 0:
        raise FoamReadError(f"{path}: no FoamFile header")
    i = close + 1
    while True:
        nl = text.find("\n", i)
        if nl < 0:
            raise FoamReadError(f"{path}: no list found")
        line = text[i:nl].strip()
        if line and not line.startswith("//"):
            break
        i = nl + 1
    if "{" in line:  # N{value}: uniform, order-free
        return None
    short = _SHORT.fullmatch(line)
    if short:  # N(a b c) or N((x y z) (x y z)): OpenFOAM's form for short lists
        n, body = int(short.group(1)), short.group(2).strip()
        entries = _GROUP.findall(body) if body.startswith("(") else body.split()
        if body.startswith("(") and _GROUP.sub("", body).strip():
            raise FoamReadError(f"{path}: a one-line list of compound entries is not reordered")
        if len(entries) != n:
            raise FoamReadError(f"{path}: {len(entries)} entries in a list of {n}")
        return text[:i] + f"{n}(", n, entries, ")" + text[nl:]
    if not line.isdigit():
        raise FoamReadError(f"{path}: expected a list length, found {line[:40]!r}")
    n = int(line)
    open_ = text.find("\n", nl + 1)
    if text[nl + 1 : open_].strip() != "(":
        raise FoamReadError(f"{path}: the list of {n} entries is not one entry per line")
    end = text.find("\n)", open_)
    if end < 0:
        raise FoamReadError(f"{path}: the list of {n} entries is not closed (truncated?)")
    entries = text[open_ + 1 : end].split("\n") if n else []
    # a parcel's own sub-list of more than 10 entries (DPMFoam's collision records) spans
    # lines, and its closing line would end the search early: whatever follows the list must
    # be comments only, and no entry may be a blank line or a bracket alone
    rest = [ln.strip() for ln in text[end + 2 :].splitlines()]
    if any(ln and not ln.startswith("//") for ln in rest) or any(
        e.strip() in ("", "(", ")") for e in entries
    ):
        raise FoamReadError(f"{path}: an entry spans several lines (a long sub-list)")
    if len(entries) != n:
        raise FoamReadError(f"{path}: {len(entries)} lines for a list of {n} entries")
    return text[: open_ + 1], n, entries, text[end:]


def parcel_cells(cloud_dir: Path) -> NDArray[np.int64]:
    """Each parcel's cell, in the written order (the label after the coordinates' or the
    positions' closing parenthesis)."""
    for name in CELL_SOURCES:
        path = cloud_dir / name
        if not path.exists():
            continue
        if is_binary(path):
            raise FoamReadError(f"{path}: binary; only ascii clouds are reordered")
        parts = _split(path, path.read_text())
        if parts is None:
            raise FoamReadError(f"{path}: a uniform list of positions")
        try:
            return np.array([int(e.rsplit(")", 1)[1].split()[0]) for e in parts[2]], dtype=np.int64)
        except (IndexError, ValueError):
            raise FoamReadError(f"{path}: an entry without a cell label") from None
    raise FoamReadError(f"{cloud_dir}: neither {' nor '.join(CELL_SOURCES)}")


def disorder(cells: NDArray[np.int64]) -> float:
    """Median distance, in cell labels, between consecutive parcels of the list."""
    return float(np.median(np.abs(np.diff(cells)))) if cells.size > 1 else 0.0


def sort_by_cell(cloud_dir: Path) -> tuple[int, float, float]:
    """Rewrite every per-parcel list in ``cloud_dir`` (``<time>/lagrangian/<cloud>``) with
    the parcels in cell order (stable: parcels of one cell keep their order). Returns the
    parcel count and the list's disorder before and after (:func:`disorder`). Every file is
    read and checked before any is rewritten; each is replaced whole (``atomic.output``)."""
    cells = parcel_cells(cloud_dir)
    n = cells.size
    order = np.argsort(cells, kind="stable")
    plans: list[tuple[Path, str]] = []
    files = sorted(p for p in cloud_dir.iterdir() if p.is_file() and not p.name.startswith("."))
    for path in files:
        if is_binary(path):
            raise FoamReadError(f"{path}: binary; only ascii clouds are reordered")
        parts = _split(path, path.read_text())
        if parts is None:
            continue
        head, k, entries, tail = parts
        if k != n:
            raise FoamReadError(f"{path}: {k} entries for {n} parcels")
        sep = " " if head.endswith("(") else "\n"
        plans.append((path, head + sep.join(entries[i] for i in order) + tail))
    for path, text in plans:
        with output(path) as tmp:
            tmp.write_text(text)
    return n, disorder(cells), disorder(cells[order])
