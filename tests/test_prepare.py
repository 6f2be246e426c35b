"""Resuming a run directory against its (regenerated) case template: what may differ
(a longer schedule, a setting added later with a null default) and what is refused (any
other metadata, any dictionary the run uses). Pure Python: no solver runs here."""

import io
import json

import pytest

from coarsedrag import runner


def _fake_run(rundir, times, decomposed=()):
    for t in times:
        (rundir / t).mkdir(parents=True)
        for name in runner.FIELDS:
            (rundir / t / name).write_bytes(b"x\n" + runner.FOOTER + b"\n")
    for t in decomposed:  # a decomposed run ahead of its reconstruction
        for rank in ("processor0", "processor1"):
            (rundir / rank / t).mkdir(parents=True)
            for name in runner.FIELDS:
                (rundir / rank / t / name).write_bytes(b"x\n" + runner.FOOTER + b"\n")


def test_a_setting_added_later_with_a_null_default_does_not_block_a_resume(tmp_path):
    """A run directory written before solver.max_courant existed resumes against a template
    that carries it as null; a real difference is refused, naming the key."""

    template, rundir = tmp_path / "template", tmp_path / "run"
    template.mkdir()
    (rundir / "CFD").mkdir(parents=True)  # mesh=False: the cfdem layout
    meta = {"case": "d75_phi0.100", "dt": 1e-4}
    (rundir / "coarsedrag.json").write_text(json.dumps(meta))
    (template / "coarsedrag.json").write_text(json.dumps({**meta, "max_courant": None}))
    assert runner.prepare(template, rundir, io.StringIO(), mesh=False)["max_courant"] is None
    (template / "coarsedrag.json").write_text(json.dumps({**meta, "max_courant": 0.5}))
    with pytest.raises(runner.SolverError, match=r"differing: max_courant"):
        runner.prepare(template, rundir, io.StringIO(), mesh=False)


def test_how_the_runner_restarts_is_not_the_set_up(tmp_path):
    """solver.restart_every changes how the runner runs the case, not what it computes: a run
    directory made under another value resumes under the template's."""
    template, rundir = tmp_path / "template", tmp_path / "run"
    template.mkdir()
    (rundir / "CFD").mkdir(parents=True)
    meta = {"case": "d75_phi0.100", "dt": 1e-4, "restart_every": 0}
    (rundir / "coarsedrag.json").write_text(json.dumps(meta))
    (template / "coarsedrag.json").write_text(json.dumps({**meta, "restart_every": 200}))
    assert runner.prepare(template, rundir, io.StringIO(), mesh=False)["restart_every"] == 200


def test_a_longer_schedule_resumes_the_run_and_one_it_passed_is_refused(tmp_path):
    """More snapshots (a longer warm-up) than the run was started with: the run directory
    resumes under the new schedule (its old metadata kept beside); snapshots the run passed
    and wrote are accepted, one it passed without writing is refused, naming the time, also
    when only a processor directory holds the later times; any other difference, alone or
    with the schedule's, still is."""
    template, rundir = tmp_path / "template", tmp_path / "run"
    template.mkdir()
    _fake_run(rundir, ("0", "0.1", "0.2", "0.3"), decomposed=("0.4",))
    old = {"case": "d50_phi0.100", "dt": 0.01, "snapshot_times": [0.2, 0.3], "warmup_end": 0.1}
    (rundir / "coarsedrag.json").write_text(json.dumps({**old, "plan": ["old"]}))
    longer = {**old, "snapshot_times": [0.3, 0.4, 0.5, 0.6], "warmup_end": 0.2, "plan": ["new"]}
    (template / "coarsedrag.json").write_text(json.dumps(longer))
    log = io.StringIO()
    assert runner.prepare(template, rundir, log)["snapshot_times"] == [0.3, 0.4, 0.5, 0.6]
    assert json.loads((rundir / "coarsedrag.json").read_text()) == longer
    assert json.loads((rundir / "coarsedrag.json.1").read_text())["plan"] == ["old"]
    assert "schedule changed: snapshots 2 -> 4, end 0.3 -> 0.6 s; resuming from t = 0.4" in (
        log.getvalue()
    )
    runner.prepare(template, rundir, io.StringIO())  # now the same: nothing to do
    assert not (rundir / "coarsedrag.json.2").exists()
    for times in ([0.25, 0.35], [0.3, 0.35]):  # 0.35 is passed (the ranks are at 0.4), unwritten
        (template / "coarsedrag.json").write_text(json.dumps({**longer, "snapshot_times": times}))
        with pytest.raises(runner.SolverError, match=rf"snapshots at t = {times[0]}"):
            runner.prepare(template, rundir, io.StringIO())
    assert json.loads((rundir / "coarsedrag.json").read_text()) == longer  # untouched
    for other in ({"dt": 0.02}, {"dt": 0.02, "snapshot_times": [0.3, 0.4]}):
        (template / "coarsedrag.json").write_text(json.dumps({**longer, **other}))
        with pytest.raises(runner.SolverError, match=r"differing: dt"):
            runner.prepare(template, rundir, io.StringIO())
    # a new description of the same schedule: accepted, and said so
    (template / "coarsedrag.json").write_text(json.dumps({**longer, "plan": ["newer"]}))
    log = io.StringIO()
    runner.prepare(template, rundir, log)
    assert "the plan's description changed (the schedule did not)" in log.getvalue()


def test_a_changed_dictionary_is_a_different_set_up(tmp_path):
    """The collision steps, the particle stress or the decomposition live in the case's
    dictionaries, not only in its metadata: a template whose constant/ or system/ file
    differs from the run's is refused, naming it, with or without a schedule change; the
    files the runner owns (controlDict, the initial positions) may differ."""
    template, rundir = tmp_path / "template", tmp_path / "run"
    _fake_run(rundir, ("0", "0.1"))
    meta = {"case": "d50_phi0.100", "dt": 0.01, "snapshot_times": [0.2], "warmup_end": 0.1}
    for root in (template, rundir):
        (root / "constant").mkdir(parents=True)
        (root / "system").mkdir(parents=True)
        (root / "coarsedrag.json").write_text(json.dumps(meta))
        (root / "constant" / "kinematicCloudProperties").write_text("collisionResolutionSteps 12;")
        (root / "system" / "decomposeParDict").write_text("numberOfSubdomains 2;")
    (rundir / "system" / "controlDict").write_text("endTime 0.1;")
    (template / "system" / "controlDict").write_text("endTime 0.2;")
    (rundir / "constant" / "kinematicCloudPositions").write_text("(0 0 0)")
    (template / "constant" / "kinematicCloudPositions").write_text("(1 1 1)")
    runner.prepare(template, rundir, io.StringIO())  # only runner-owned files differ
    (template / "constant" / "kinematicCloudProperties").write_text("collisionResolutionSteps 8;")
    (template / "system" / "decomposeParDict").write_text("numberOfSubdomains 4;")
    with pytest.raises(
        runner.SolverError,
        match=r"differing: constant/kinematicCloudProperties, system/decomposeParDict\)",
    ):
        runner.prepare(template, rundir, io.StringIO())
    (template / "coarsedrag.json").write_text(json.dumps({**meta, "snapshot_times": [0.2, 0.3]}))
    with pytest.raises(runner.SolverError, match=r"differing: snapshot_times, constant/kinem"):
        runner.prepare(template, rundir, io.StringIO())
    assert json.loads((rundir / "coarsedrag.json").read_text()) == meta  # untouched
