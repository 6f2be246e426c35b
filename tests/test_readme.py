"""Every command README.md shows in a ``bash`` block is run as printed: Snakemake commands as
dry runs (``-n`` appended: a real run is the demo or a cluster study), ``make`` targets with
``make -n`` (``make test`` is what runs this very test), the ``coarsedrag`` commands for real
on a synthetic snapshot and a real (smoke-sized) DPMFoam run put where the README's paths
point. ``SNAPSHOT.h5`` (the README's placeholder) is that snapshot. Snakemake's ``--report``
needs a finished run: the smoke scene's (conftest's ``smoke_project``, shared with
test_workflow) and the command is given its configfile."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
from pathlib import Path

import pytest

from coarsedrag import runner, snapshot

from .conftest import PROJECT_FILES, needs_openfoam, random_snapshot, smoke_template

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    out = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            cmd = re.split(r"\s+#", line, maxsplit=1)[0].strip()
            if cmd:
                out.append(cmd)
    return out


def test_the_readme_shows_commands():
    cmds = readme_commands()
    assert "make run" in cmds and "make test" in cmds
    assert any(c.startswith(".venv/bin/coarsedrag balance") for c in cmds)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A directory that looks like the project root after `make run`: the project's files
    linked in, the demo's snapshot path holding a snapshot, its run path a real run."""
    d = tmp_path_factory.mktemp("readme")
    for name in (*PROJECT_FILES, "bench"):  # bench: the realizations' overlays
        (d / name).symlink_to(ROOT / name)
    snap = random_snapshot(seed=1, shape=(8, 8, 16), n=1000)  # the demo's grid
    snapshot.write(d / "results/demo/snapshots/d75_phi0.100/003.h5", snap)
    snapshot.write(d / "SNAPSHOT.h5", snap)
    return d


@needs_openfoam
@pytest.mark.solver
@pytest.mark.parametrize("command", readme_commands())
def test_every_readme_command_runs_as_printed(command, workdir, tmp_path, request):
    args = shlex.split(command)
    env = {**os.environ, "WM_PROJECT_DIR": "/usr/share/openfoam"}
    if args[0] == "make":
        r = subprocess.run(["make", "-n", *args[1:]], cwd=ROOT, capture_output=True, text=True)
    else:
        if "--report" in args:  # a report needs a finished run: the smoke scene's
            workdir, done = request.getfixturevalue("smoke_project")
            assert done.returncode == 0, done.stderr[-1500:]
            args += ["--configfile", "config/scenes/smoke.yaml"]
            report = workdir / args[args.index("--report") + 1]
            report.parent.mkdir(parents=True, exist_ok=True)  # results/demo/ after `make run`
        elif args[0].endswith("snakemake"):
            args.append("-n")
        if "startup" in args:  # realizations of one case: smoke runs from two packings
            for seed, rundir in enumerate(args[2:], 1):
                if not (workdir / rundir).exists():
                    _, _, _, tmpl = smoke_template(
                        tmp_path / f"tmpl{seed}", tasks=1, seed=seed, schedule={"warmup_tau":
                        0.004, "snapshot_every_tau": 0.004, "snapshots": 3}
                    )  # fmt: skip
                    runner.run_case(tmpl, workdir / rundir, tmp_path / f"log{seed}.txt")
        if "balance" in args and not (workdir / args[-1]).exists():
            _, _, _, tmpl = smoke_template(
                tmp_path / "tmpl", tasks=1, schedule={"warmup_tau": 0.004,
                "snapshot_every_tau": 0.004, "snapshots": 1}
            )  # fmt: skip
            runner.run_case(tmpl, workdir / args[-1], tmp_path / "log.txt")
        r = subprocess.run(args, cwd=workdir, capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, (command, r.stdout[-1500:], r.stderr[-1500:])
    if "--report" in args:
        assert (workdir / args[args.index("--report") + 1]).stat().st_size > 100_000


def _readme_text() -> str:
    return re.sub(r"\s+", " ", (ROOT / "README.md").read_text())


def test_the_readme_paper_cost_table_is_what_the_cost_model_prints():
    from coarsedrag import config, cost

    cfg = config.validate(config.load("paper"))
    table = cost.format_markdown(
        cost.table(cfg), cfg["cost"]["max_runtime_h"], cfg["cost"]["safety"]
    )
    assert table in (ROOT / "README.md").read_text()


COST_CLAIM = re.compile(
    r"`coarsedrag cost ([\w-]+)`[^`0-9]{0,20}([\d.]+) (h|s) without its (?:1\.5 )?safety "
    r"factor.{0,100}?([\d.]+) (h|s)(?: and (\d+) chunks)? with it"
)


def test_the_readme_cost_figures_are_what_the_cost_model_gives():
    """Every "`coarsedrag cost SCENE` gives A without its safety factor ... B with it" in the
    README is the model's figure (to the digits shown), so a changed default cannot leave
    a stale number behind; so is a number of chunks given with it (one case: its chunks)."""
    from coarsedrag import config, cost

    claims = COST_CLAIM.findall(_readme_text())
    assert len(claims) >= 5, claims
    assert any(c[5] for c in claims), "no claim gives its chunks: the pattern went stale"
    for scene, a, a_unit, b, b_unit, chunks in claims:
        cfg = config.validate(config.load(scene))
        rows = cost.table(cfg)
        if chunks:
            assert len(rows) == 1 and rows[0]["chunks"] == int(chunks), (scene, chunks, rows)
        with_safety = sum(r["wall_hours"] for r in rows) * 3600.0
        safety = cfg["cost"]["safety"]
        for shown, unit, seconds in (
            (a, a_unit, with_safety / safety),
            (b, b_unit, with_safety),
        ):
            value = seconds / 3600.0 if unit == "h" else seconds
            digits = len(shown.split(".")[1]) if "." in shown else 0
            assert float(shown) == pytest.approx(value, abs=0.5 * 10**-digits + 1e-12), (
                scene,
                shown,
                unit,
                value,
            )
