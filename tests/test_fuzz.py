"""Bad input never escapes as a traceback from deep inside: fuzzed configs and snapshots."""

import copy

import h5py
import numpy as np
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


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    target=st.sampled_from(
        ["fields/phi", "fields/u_g", "fields/p_g", "particles/x", "particles/v", "particles/id"]
    ),
    kind=st.sampled_from(["nan", "shape", "dtype", "outside", "delete"]),
)
def test_fuzzed_snapshots_are_refused_by_name(tmp_path_factory, target, kind):
    path = tmp_path_factory.mktemp("s") / "s.h5"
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
