"""Bad input never escapes as a traceback from deep inside: fuzzed configs and snapshots."""

import copy

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coarsedrag import config, snapshot

from .conftest import random_snapshot

BASE = config.load()
values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-10, 10**6),
    st.floats(allow_nan=True),
    st.text(max_size=8),
    st.lists(st.integers(-3, 50), max_size=4),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def _paths(tree, prefix=()):
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield (*prefix, i)
            yield from _paths(v, (*prefix, i))


PATHS = list(_paths(BASE))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(edits=st.lists(st.tuples(st.sampled_from(PATHS), values), min_size=1, max_size=4))
def test_fuzzed_configs_are_accepted_or_refused_clearly(edits):
    cfg = copy.deepcopy(BASE)
    for path, value in edits:
        node = cfg
        try:
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value
        except (KeyError, IndexError, TypeError):
            continue
    try:
        out = config.validate(cfg)
    except config.ConfigError as err:
        assert err.problems and all(isinstance(p, str) and p for p in err.problems)
    else:
        assert config.cases(out)  # a config that passes yields usable cases


@pytest.mark.parametrize(
    "target",
    ["fields/phi", "fields/u_g", "fields/p_g", "particles/x", "particles/v", "particles/id"],
)
@pytest.mark.parametrize("kind", ["nan", "shape", "dtype", "outside", "delete"])
def test_damaged_snapshots_are_refused_by_name(tmp_path, target, kind):
    """Every one of the 30 (dataset, damage) pairs."""
    path = tmp_path / "s.h5"
    snapshot.write(path, random_snapshot(n=50), paraview=False)
    with h5py.File(path, "a") as h5:
        data = h5[target][...]
        del h5[target]
        if kind == "nan":
            data = data.astype(float)
            data.flat[0] = np.nan
        elif kind == "shape":
            data = data[..., :-1] if data.ndim > 1 else data[:-1]
        elif kind == "dtype":
            data = np.array(["x"] * data.size, dtype="S1").reshape(data.shape)
        elif kind == "outside":
            data = data.astype(float) + 1.0  # beyond the 1-2 mm box for positions
        if kind != "delete":
            h5[target] = data
    try:
        snap = snapshot.read(path)
    except snapshot.SnapshotError as err:
        assert "s.h5" in str(err)
    else:
        # only harmless edits may pass: shifted velocities/ids/pressure or fields still in range
        assert kind == "outside" and target in (
            "fields/u_g",
            "fields/p_g",
            "particles/v",
            "particles/id",
            "fields/phi",
        )
        assert np.all(np.isfinite(snap.u_g))


DUMP = (
    "ITEM: TIMESTEP\n73\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 2\n"
    "ITEM: ATOMS id x y z vx vy vz\n1 0.1 0.2 0.3 0 0 -1\n2 0.5 0.5 1.5 0 0 -1\n"
    "3 0.9 0.1 1.9 0 0 -1\n"
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    cut=st.integers(0, len(DUMP)),
    junk=st.text(max_size=12),
    where=st.integers(0, len(DUMP)),
    drop=st.booleans(),
)
def test_fuzzed_liggghts_dumps_are_read_or_refused_by_name(tmp_path_factory, cut, junk, where,
                                                           drop):  # fmt: skip
    """Truncated, corrupted or spliced dump frames: a DumpError naming the file, never another
    exception; what is accepted is a consistent frame."""
    from coarsedrag.readers import liggghts

    text = DUMP[:cut] if drop else DUMP[:where] + junk + DUMP[where:]
    path = tmp_path_factory.mktemp("d") / "dump.73"
    path.write_text(text)
    try:
        frame = liggghts.read_frame(path, require=("id", "x", "y", "z", "vx", "vy", "vz"))
    except liggghts.DumpError as err:
        assert "dump.73" in str(err)
    else:
        assert frame.n == len(frame.columns["x"]) and np.all(np.isfinite(frame.vector("x", "y")))
        assert np.all(np.diff(frame.columns["id"]) >= 0)


def test_no_rule_runs_a_shell_command():
    """Wildcards and config values never reach a shell: every rule runs a Python script (the
    solvers are started by the library with argument lists, never through a shell), and
    scene names and wildcards are restricted to [A-Za-z0-9_.-]."""
    import re

    rules = sorted((config.ROOT / "rules").glob("*.smk")) + [config.ROOT / "Snakefile"]
    for path in rules:
        text = path.read_text()
        assert not re.search(r"^\s*(shell|run):", text, re.M), path
    src = (config.ROOT / "src" / "coarsedrag").rglob("*.py")
    for path in src:
        assert "shell=True" not in path.read_text(), path
    common = (config.ROOT / "rules" / "common.smk").read_text()
    for constraint in re.findall(r'(\w+)=r"([^"]+)"', common):
        assert re.fullmatch(r"[\[\]A-Za-z0-9_.\-+{}()?|\\]+", constraint[1]), constraint
    assert config.schema()["properties"]["scene"]["pattern"] == "^[A-Za-z0-9_-]+$"
