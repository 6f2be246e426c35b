"""The cost model against the solver's measured wall time, scene by scene, from the files
committed under bench/figures/ (Snakemake's benchmark files of every chunk a scene's run took,
copied there by ``bench/clusters_summary.py --copy``).

    .venv/bin/python bench/cost_calibration.py [--figures bench/figures] [SCENE ...]
                                               [--measured bench/figures/cost_measure_*.txt]

Per scene and case: the measured wall and CPU seconds of the solver (all chunks, the first
run's kept copies ``<scene>_first-run_benchmark_*`` included; where the run's per-step record
is committed, ``<scene>_steps_<case>_<start>.dat``, the record's: every leg, killed ones too),
``coarsedrag cost``'s wall time without and with its safety factor, measured over model
(without the factor: the convention in which "within 30 %" is judged; the factor is a margin
for a queue's wall limit, not part of the estimate), and the per-particle-step figure that
would have made the model exact (wall x tasks, the cell part at the model's cfd_cell_step_s
taken out; per DPMFoam collision sub-cycle at the plan's count). A run whose CPU seconds are
well below wall x tasks shared the machine with other work and is reported, not compared. The
scene's configuration must still be the one the run was made with: a scene whose schedule
changed after its committed run is reported as such (its case check's last snapshot,
``<scene>_<case>.json``, against the plan's). Per backend it prints the geometric mean of the
measured figures, the value the model's figure is set from (``cost.*_particle_step_s`` in
config/schema.yaml).
With ``--measured RECORD`` (a saved ``coarsedrag cost SCENE --measure`` output) it also sets
each run beside the model scaled by every reading there of its case (matched by the model's
CPU per step, so another scene's reading of a case of the same name is not taken).
No solver runs.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path

import pandas as pd

from coarsedrag import calibration, config, cost
from coarsedrag.cases.plan import plan_case

ROOT = Path(__file__).resolve().parents[1]
# A run whose solver had its cores to itself keeps them busy (2-rank MPI runs here: 0.91-0.96);
# well below that, something else ran beside it and its wall time measures the machine's load.
MIN_CPU_SHARE = 0.85


def measured(
    figures: Path, scene: str, case: str, tasks: int
) -> tuple[float, float, int, int | None]:
    """Wall and CPU seconds of every chunk of ``case`` (no-op reruns, under 60 s, left out
    where a first run's copies exist) and the number of chunk files read; where the run's
    per-step record is committed (``<scene>_steps_<case>_<start>.dat``), the record's instead
    (the solver's own clocks, every leg, a killed leg's steps after its last write not
    counted: a killed job leaves no benchmark; CPU: the master rank's x ``tasks``, so the
    shared-cores check sees the master only) and the number of its legs, and its fluid steps
    (None from the benchmarks). The record's clocks leave out decomposePar, reconstructPar
    and the MPI start-up, which the benchmarks hold (a few per cent of a long run)."""
    record = sorted(figures.glob(f"{scene}_steps_{case}_*.dat"))
    if record:
        # the record's files named as the runner names them, <start>/steps.dat
        rec = cost.read_steps(record, starts=[float(f.stem.rsplit("_", 1)[1]) for f in record])
        return rec.wall_s, rec.cpu_s * tasks, rec.legs, int(rec.t.size)
    files = sorted(figures.glob(f"{scene}_benchmark_{case}.chunk*.tsv"))
    first = sorted(figures.glob(f"{scene}_first-run_benchmark_{case}.chunk*.tsv"))
    tables = [pd.read_csv(f, sep="\t") for f in files]
    if first:
        tables = [t for t in tables if float(t["s"].sum()) >= cost.NOOP_JOB_S]
        tables += [pd.read_csv(f, sep="\t") for f in first]
    if not tables:
        return math.nan, math.nan, 0, None
    rows = pd.concat(tables, ignore_index=True)
    return float(rows["s"].sum()), float(rows["cpu_time"].sum()), len(tables), None


def schedule_changed(figures: Path, scene: str, case: str, p) -> str:
    """A note when the committed case check's snapshot times are not the plan's (the scene's
    schedule changed after the committed run) or there is no check to tell, else ''."""
    path = figures / f"{scene}_{case}.json"
    if not path.is_file():
        return f"no committed case check ({path.name}): the run's schedule is unknown, not compared"
    times = json.loads(path.read_text()).get("times") or []
    planned = list(p.snapshot_times)
    if len(times) != len(planned) or not all(
        math.isclose(a, b, rel_tol=1e-6) for a, b in zip(times, planned, strict=True)
    ):
        return (
            f"committed run's {len(times)} snapshots end at {times[-1] if times else 0:.6g} s, the "
            f"scene now plans {len(planned)} ending at {planned[-1]:.6g} s: its schedule "
            "changed since, not compared"
        )
    return ""


def compare(figures: Path, scenes: list[str] | None = None) -> list[dict]:
    """One row per committed (scene, case) run: measured against the model; ``stale`` set
    (and no ratio) where the scene's schedule changed after the run."""
    scenes = scenes or sorted(
        {
            f.name.split("_benchmark_")[0].removesuffix("_first-run")
            for f in figures.glob("*_benchmark_*.tsv")
        }
        | {f.name.split("_steps_")[0] for f in figures.glob("*_steps_*.dat")}
    )
    # controls run from a scene with a bench overlay (grid, particle stress) are not scenes
    scenes = [s for s in scenes if (config.ROOT / "config" / "scenes" / f"{s}.yaml").is_file()]
    rows = []
    for scene in scenes:
        cfg = config.validate(config.load(scene))
        par = {k: float(v) for k, v in cfg["cost"].items()}
        backend = str(cfg["backend"])
        tasks = int(cfg["solver"]["tasks"])
        for case in config.cases(cfg):
            wall, cpu, n, steps = measured(figures, scene, case.name, tasks)
            if n == 0:
                continue
            row = {"scene": scene, "case": case.name, "backend": backend, "chunks": n,
                   "wall_s": wall, "cpu_s": cpu, "steps": steps}  # fmt: skip
            p = plan_case(case, cfg)
            if stale := schedule_changed(figures, scene, case.name, p):
                rows.append(row | {"stale": stale})
                continue
            if (busy := cpu / (wall * tasks)) < MIN_CPU_SHARE:
                rows.append(
                    row
                    | {
                        "stale": f"CPU-s / (wall x {tasks} tasks) = {busy:.2f} < {MIN_CPU_SHARE}: "
                        "the solver shared the cores with other work, not a cost measurement"
                    }
                )
                continue
            est = cost.estimate(case, cfg, p)
            model_s = est.wall_hours / par["safety"] * 3600.0
            # the model's own step counts: DEM steps are DPMFoam's sub-cycles, cfdem's DEM steps
            implied = (wall * tasks - par["cfd_cell_step_s"] * est.cells * est.cfd_steps) / (
                est.n_particles * est.dem_steps
            )
            rows.append(
                row
                | {
                    "model_s": model_s,
                    "model_safety_s": est.wall_hours * 3600.0,
                    "ratio": wall / model_s,
                    "figure_model": cost.particle_step_s(par, backend),
                    "figure_measured": implied,
                    # per step the record counted, else the model's count (the plan's for a
                    # fixed step, cost.fluid_steps' estimate for an adjustable one)
                    "cpu_per_step_rank": cpu / (tasks * (steps or est.cfd_steps)),
                    "model_steps": est.cfd_steps,
                }
            )
    return rows


# one reading in a record of `coarsedrag cost SCENE --measure`'s output (calibration.describe)
MEASURE = re.compile(
    r"^(?P<case>\S+): \d+ steps of \S+ on \d+ rank\(s\) from rest took (?P<cpu>\S+) CPU-s "
    r"per step and rank against the model's (?P<model>\S+) "
)
STAMP = re.compile(r"^\d{4}-\d\d-\d\dT\S+$")


def measure_readings(record: Path, case: str, model_per_step: float) -> list[tuple[str, float]]:
    """The readings of ``case`` in a saved ``--measure`` output whose model figure per step is
    ``model_per_step`` (to the 4 digits printed: the same scene's case), each as (the time
    stamp before it, measured over model CPU per step)."""
    out, stamp = [], "?"
    for line in record.read_text().splitlines():
        if STAMP.match(line):
            stamp = line
        elif (m := MEASURE.match(line)) and m["case"] == case:
            model = float(m["model"])
            if math.isclose(model, model_per_step, rel_tol=1e-3):
                out.append((stamp, float(m["cpu"]) / model))
    return out


def suggested(rows: list[dict]) -> dict[str, tuple[float, int, float]]:
    """Per backend: the geometric mean of the compared fixed-step runs' measured figures
    (an adjustable-step run's per-step record is reported, not averaged in: its CPU per step
    rises as it clusters, which the model's fixed figure does not follow), their number, and
    the model's figure."""
    out = {}
    fixed = [r for r in rows if "ratio" in r and not r["steps"]]
    for backend in sorted({r["backend"] for r in fixed}):
        figs = [r["figure_measured"] for r in fixed if r["backend"] == backend]
        model = next(r["figure_model"] for r in fixed if r["backend"] == backend)
        out[backend] = (math.exp(sum(math.log(f) for f in figs) / len(figs)), len(figs), model)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    ap.add_argument(
        "--measured",
        type=Path,
        help="a saved `coarsedrag cost SCENE --measure` output: set each run beside the model "
        "scaled by every reading of its case there",
    )
    args = ap.parse_args(argv)
    print(
        "scene\tcase\tbackend\tchunks\twall_s\tcpu_s\tmodel_s\tmodel_safety_s\t"
        "measured/model\tfigure_model\tfigure_measured\tcpu_s_per_fluid_step_per_rank"
    )
    worst, fixed = 0.0, 0
    rows = compare(args.figures, args.scenes)
    for r in rows:
        legs = f"{r['chunks']} legs (step record)" if r.get("steps") else r["chunks"]
        head = f"{r['scene']}\t{r['case']}\t{r['backend']}\t{legs}\t{r['wall_s']:.0f}\t"
        head += f"{r['cpu_s']:.0f}"
        if "stale" in r:
            print(f"{head}\t{r['stale']}")
            continue
        if not r["steps"]:
            worst = max(worst, abs(r["ratio"] - 1.0))
            fixed += 1
        print(
            f"{head}\t{r['model_s']:.0f}\t{r['model_safety_s']:.0f}\t{r['ratio']:.2f}\t"
            f"{r['figure_model']:.2e}\t{r['figure_measured']:.2e}\t{r['cpu_per_step_rank']:.3g}"
        )
    for r in rows:
        if r["steps"] and "ratio" in r:
            print(
                f"{r['scene']} {r['case']} (adjustable step): the step record counts "
                f"{r['steps']} fluid steps, the cost model {r['model_steps']} "
                f"({r['steps'] / r['model_steps']:.2f}x); its wall time is "
                f"{r['ratio']:.2f}x the model's"
            )
    if fixed:
        print(
            "largest |measured/model - 1| over the fixed-step runs (model without its safety "
            f"factor): {worst:.0%}"
        )
    else:
        print("no fixed-step run to compare")
    if args.measured is not None:
        for r in rows:
            if "ratio" not in r:
                continue
            cfg = config.validate(config.load(r["scene"]))
            case = next(c for c in config.cases(cfg) if c.name == r["case"])
            sub = plan_case(case, cfg).foam_subcycles if r["backend"] == "dpmfoam" else 1.0
            readings = measure_readings(
                args.measured, r["case"], calibration.model_per_step(case, cfg, sub)
            )
            for stamp, scale in readings:
                print(
                    f"{r['scene']} {r['case']}: --measure at {stamp} read {scale:.3f}x the "
                    f"model's CPU per step; the model so scaled {r['model_s'] * scale:.0f} s, "
                    f"measured/scaled {r['wall_s'] / (r['model_s'] * scale):.2f}"
                )
            if not readings:
                print(f"{r['scene']} {r['case']}: no --measure reading in {args.measured.name}")
    for backend, figs in sorted(suggested(rows).items()):
        print(
            f"{backend}: the geometric mean of the measured figures is {figs[0]:.2e} over "
            f"{figs[1]} run(s); the model's is {figs[2]:.2e}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
