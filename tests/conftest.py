"""Shared fixtures: small synthetic snapshots, solver availability."""

from __future__ import annotations

import os
import shutil

import numpy as np
import pytest

from coarsedrag.snapshot import Snapshot

os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")


def have_openfoam() -> bool:
    return shutil.which("DPMFoam") is not None and shutil.which("blockMesh") is not None


needs_openfoam = pytest.mark.skipif(not have_openfoam(), reason="OpenFOAM (DPMFoam) not installed")


def bench_script(name: str):
    """``bench/<name>.py`` imported as a module (the bench scripts are not a package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "bench" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def smoke_template(directory, **kwargs):
    """The smoke case written as a DPMFoam template in ``directory`` (randomly packed, seed 1):
    (config, case, plan, template directory); ``coarsedrag.validation.smoke_case``."""
    from coarsedrag import validation

    return validation.smoke_case(directory, **kwargs)


PROJECT_FILES = (".venv", "Snakefile", "rules", "scripts", "envs", "profiles", "config", "src")


@pytest.fixture(scope="session")
def smoke_project(tmp_path_factory):
    """A directory laid out like the project root (its files linked in) where the smoke scene
    has been run end to end by ``.venv/bin/snakemake -c2 --configfile config/scenes/smoke.yaml``,
    as the README says: (directory, the finished process). One real run shared by
    test_workflow's end-to-end checks and test_readme's ``--report`` command (which needs a
    finished run), instead of one each."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    d = tmp_path_factory.mktemp("project")
    for name in PROJECT_FILES:
        (d / name).symlink_to(root / name)
    snakemake = str(Path(sys.executable).with_name("snakemake"))
    done = subprocess.run(
        [snakemake, "-c2", "--configfile", "config/scenes/smoke.yaml"],
        cwd=d,
        capture_output=True,
        text=True,
        timeout=900,
    )
    return d, done


def random_snapshot(
    seed: int = 0,
    shape: tuple[int, int, int] = (6, 5, 7),
    n: int = 300,
    d_p: float = 1e-4,
    cell_dp: float = 3.0,
) -> Snapshot:
    """A random but physically plausible snapshot (not a solver output)."""
    rng = np.random.default_rng(seed)
    spacing = np.full(3, cell_dp * d_p)
    lengths = spacing * np.asarray(shape)
    x = rng.random((n, 3)) * lengths
    phi = np.clip(0.1 + 0.05 * rng.standard_normal(shape), 0.001, 0.5)
    u_g = 0.05 * rng.standard_normal((*shape, 3))
    u_g[..., 2] += 0.5
    snap = Snapshot(
        time=0.1,
        d_p=d_p,
        rho_p=1500.0,
        rho_g=1.3,
        mu_g=1.8e-5,
        gravity=np.array([0.0, 0.0, -9.81]),
        origin=np.zeros(3),
        spacing=spacing,
        phi=phi,
        u_g=u_g,
        p_g=rng.standard_normal(shape),
        x=x,
        v=0.05 * rng.standard_normal((n, 3)),
        ids=np.arange(n),
        backend="synthetic",
        source="tests",
    )
    # the drag a model-B solver with `cell` interpolation would have applied
    from coarsedrag import checks

    snap.f_drag = checks.solver_drag(snap, "cell", "B")
    return snap


@pytest.fixture
def snap() -> Snapshot:
    return random_snapshot()
