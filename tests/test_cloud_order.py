"""Parcels put in cell order (coarsedrag.cloud_order): one permutation for every per-parcel
list, identities and values kept with their parcels, bad input refused before anything is
rewritten."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from coarsedrag import cloud_order
from coarsedrag.readers import openfoam

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    location    "0.5/lagrangian/kinematicCloud";
    object      {name};
}}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

"""


def _write(d: Path, name: str, body: str, cls: str = "vectorField") -> None:
    (d / name).write_text(HEADER.format(cls=cls, name=name) + body + "\n\n// ***** //\n")


def _multi(entries: list[str]) -> str:
    return f"{len(entries)}\n(\n" + "\n".join(entries) + "\n)"


def _cloud(tmp_path: Path, n: int = 40, seed: int = 3) -> tuple[Path, np.ndarray]:
    rng = np.random.default_rng(seed)
    d = tmp_path / "0.5" / "lagrangian" / "kinematicCloud"
    d.mkdir(parents=True)
    cells = rng.integers(0, 25, n)
    x = rng.random((n, 3))
    _write(d, "coordinates", _multi([f"(0.1 0.2 0.3 0.4) {c} {7 * c} 1" for c in cells]))
    pos = [f"({a:.6g} {b:.6g} {c:.6g}) {k}" for (a, b, c), k in zip(x, cells, strict=True)]
    _write(d, "positions", _multi(pos))
    _write(d, "U", _multi([f"({i} {-i} {2 * i})" for i in range(n)]))
    _write(d, "origId", _multi([str(i) for i in range(n)]), "labelField")
    _write(d, "origProcId", f"{n}{{0}}", "labelField")
    _write(d, "d", f"{n}{{5e-05}}", "scalarField")
    return d, cells


def test_sorting_puts_parcels_in_cell_order_and_keeps_each_parcels_values(tmp_path):
    d, cells = _cloud(tmp_path)
    before = openfoam.read_cloud(d.parent.parent)
    uniform = (d / "d").read_bytes()
    n, was, now = cloud_order.sort_by_cell(d)
    assert n == cells.size and now <= 1.0 < was
    after_cells = cloud_order.parcel_cells(d)
    assert np.all(np.diff(after_cells) >= 0)
    assert sorted(after_cells) == sorted(cells)
    after = openfoam.read_cloud(d.parent.parent)
    # every parcel, found by its identity, has its own position, velocity and diameter
    i = np.argsort(before.ids)
    j = np.argsort(after.ids)
    assert np.array_equal(before.ids[i], after.ids[j])
    assert np.array_equal(before.x[i], after.x[j])
    assert np.array_equal(before.v[i], after.v[j])
    assert np.array_equal(after.v[:, 1], -after.v[:, 0])  # U entries stayed whole
    # the stable sort keeps parcels of one cell in their order
    for c in np.unique(cells):
        assert list(after.ids[after_cells == c]) == sorted(after.ids[after_cells == c])
    assert (d / "d").read_bytes() == uniform
    # sorting a sorted cloud changes nothing
    texts = {p.name: p.read_bytes() for p in d.iterdir()}
    cloud_order.sort_by_cell(d)
    assert {p.name: p.read_bytes() for p in d.iterdir()} == texts


def test_short_one_line_lists_are_reordered_too(tmp_path):
    d, cells = _cloud(tmp_path, n=4, seed=5)
    _write(d, "age", "4(" + " ".join(str(float(i)) for i in range(4)) + ")", "scalarField")
    _write(d, "UTurb", "4(" + " ".join(f"({i} 0 0)" for i in range(4)) + ")")
    cloud_order.sort_by_cell(d)
    order = np.argsort(cells, kind="stable")
    age = (d / "age").read_text().split("\n")
    assert f"4({' '.join(str(float(i)) for i in order)})" in age
    assert f"4({' '.join(f'({i} 0 0)' for i in order)})" in (d / "UTurb").read_text()


@pytest.mark.parametrize("defect", ["count", "binary", "compound", "long-sublist"])
def test_bad_lists_are_refused_and_nothing_is_rewritten(tmp_path, defect):
    d, cells = _cloud(tmp_path, n=16 if defect == "long-sublist" else 40)
    if defect == "count":
        _write(d, "age", _multi(["1.0"] * (cells.size - 1)), "scalarField")
        match = f"{cells.size - 1} entries for {cells.size} parcels"
    elif defect == "binary":
        binary = HEADER.replace("ascii", "binary").format(cls="scalarField", name="age")
        (d / "age").write_text(binary + "40(...)\n")
        match = "binary"
    elif defect == "compound":
        _write(d, "age", "2((0 0 0 1) 3 (0 0 0 1) 4)", "scalarField")
        match = "compound"
    else:
        # a list of lists (collision records): the 3rd parcel's 11 entries are written over
        # 14 lines, and 2 + 1 + 1 + 1 + 11 lines come before its closing bracket: as many as
        # the parcels (16): the count alone would not tell
        rows = ["1(7)", "0()", "", "11", "(", *[str(i) for i in range(11)], ")"]
        rows += ["0()"] * (cells.size - 3)
        _write(
            d,
            "age",
            _multi(rows).replace(f"{len(rows)}\n", f"{cells.size}\n", 1),
            "labelFieldField",
        )
        match = "spans several lines"
    texts = {p.name: p.read_bytes() for p in d.iterdir()}
    with pytest.raises(openfoam.FoamReadError, match=match):
        cloud_order.sort_by_cell(d)
    assert {p.name: p.read_bytes() for p in d.iterdir()} == texts


def test_a_cloud_without_positions_is_refused(tmp_path):
    d = tmp_path / "c"
    d.mkdir()
    with pytest.raises(openfoam.FoamReadError, match="neither coordinates nor positions"):
        cloud_order.parcel_cells(d)
