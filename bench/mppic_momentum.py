"""Where does the particles' weight go in a clustered MP-PIC state? From one written state of
a run, a few fixed steps on one rank with MPPICFoam's particle-phase models as the case has
them and with each switched off or changed in turn; at every written step, in units of the
solids' buoyant weight W_b (``coarsedrag.validation.momentum_budget``):

* ``drag``: what the cloud transferred to the gas in the step (UTrans / dt), the drag the
  particles felt;
* ``dP_p/dt``: the particles' momentum change over the step;
* ``other`` = dP_p/dt - drag + 1: the net force on the particles that is neither drag nor
  gravity. In a periodic box a stress has no net force, so this is what MPPICFoam's packing,
  damping and isotropy steps add (they change the parcels' velocities without passing any
  momentum to the gas);
* ``gas received``: the drag the gas received by its own momentum balance (the drive minus
  its weight minus its momentum change), to set beside the cloud's own account.

    .venv/bin/python bench/mppic_momentum.py run RUNDIR WORK OUT.json --time T
        [--steps 30] [--every 5] [--variants base no_limiting ...]
    .venv/bin/python bench/mppic_momentum.py show OUT.json

Committed: bench/figures/mppic_momentum_clusters.json and .txt.
"""

from __future__ import annotations

import argparse
import json
import platform
import shutil
import sys
import time
from pathlib import Path

import numpy as np

VARIANTS: dict[str, dict[str, str]] = {
    "base": {},
    "no_limiting": {"applyLimiting": "no"},
    "no_surrogates": {"dampingModel": "none", "isotropyModel": "none"},
    "basic_averaging": {"averagingMethod": "basic"},
    "no_packing": {"packingModel": "none"},
}
KEYS = (("drag", "drag"), ("particles_rate", "dP_p/dt"), ("other", "other"),
        ("gas_received", "gas received"))  # fmt: skip


def run(
    rundir: Path, work: Path, out: Path, t: float, steps: int, every: int, names: list[str]
) -> None:
    from coarsedrag import validation

    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        raise SystemExit(f"unknown variants {unknown}; known: {', '.join(VARIANTS)}")
    found = []
    for name in names:
        t0 = time.monotonic()
        where = work / name
        budget = validation.momentum_budget(rundir, t, where, steps, every, VARIANTS[name])
        budget["variant"] = name
        budget["wall_s"] = round(time.monotonic() - t0, 1)
        found.append(budget)
        print(f"{name}: {budget['wall_s']:.0f} s", file=sys.stderr)
        for d in where.iterdir():  # the written states: ~60 MB each for `clusters`
            if d.is_dir() and d.name[0].isdigit():
                shutil.rmtree(d)
    record = {
        "machine": f"{platform.node()} ({platform.machine()})",
        "date": time.strftime("%Y-%m-%d"),
        "steps": steps,
        "every": every,
        "variants": found,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(record, indent=1) + "\n")
    show(out)


def show(path: Path) -> None:
    record = json.loads(Path(path).read_text())
    first = record["variants"][0]
    print(f"# {Path(path).name}: {record['date']}, {record['machine']}")
    print(f"# {first['case']} ({first['application']}) from t = {first['start']:.9g} s, "
          f"{record['steps']} fixed steps on one rank, a row every {record['every']}")  # fmt: skip
    print("# per written step, / the solids' buoyant weight: mean [min, max] over the rows")
    print("variant          changed                                rows  " + "  ".join(
        f"{label:>22}" for _, label in KEYS))  # fmt: skip
    for v in record["variants"]:
        changed = ", ".join(f"{k} {val}" for k, val in v["cloud"].items()) or "(as run)"
        cells = []
        for key, _ in KEYS:
            x = np.array([r[key] for r in v["rows"]], dtype=float)
            cells.append(f"{x.mean():+.4f} [{x.min():+.3f}, {x.max():+.3f}]")
        print(f"{v['variant']:<16} {changed:<38} {len(v['rows']):>4}  " + "  ".join(
            f"{c:>22}" for c in cells))  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("rundir", type=Path)
    r.add_argument("work", type=Path)
    r.add_argument("out", type=Path)
    r.add_argument("--time", type=float, required=True)
    r.add_argument("--steps", type=int, default=30)
    r.add_argument("--every", type=int, default=5)
    r.add_argument("--variants", nargs="+", default=list(VARIANTS))
    s = sub.add_parser("show")
    s.add_argument("out", type=Path)
    args = parser.parse_args(argv)
    if args.command == "run":
        run(args.rundir, args.work, args.out, args.time, args.steps, args.every, args.variants)
    else:
        show(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
