"""Is a snapshot's drag the drag the solver applied? The drag recomputed from a run's written
state (what conversion stores as ``particles/f_drag``) set beside the momentum the solver
itself gave the gas (``kinematicCloud:UTrans``) in the step that ended at that state and in
the step that started from it (``coarsedrag.validation.drag_against_transfer``: the write is
copied and run on for a few fixed steps on one rank, writing every step).

    .venv/bin/python bench/drag_transfer.py run RUNDIR WORK OUT.json --time T [T ...] [--steps 2]
    .venv/bin/python bench/drag_transfer.py show OUT.json

``run`` measures each start time T (a reconstructed write of RUNDIR, e.g. a snapshot time and
a baseline one) in WORK/t<T> and writes the rows to OUT.json; ``show`` prints them (committed:
bench/figures/drag_transfer_clusters.json and .txt). Per row: the total of the recomputed
drag over the transferred one and the per-cell rms mismatch (over every cell, and over the
"clean" cells no particle can have entered or left during the step).
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path


def run(rundir: Path, work: Path, out: Path, times: list[float], steps: int) -> None:
    from coarsedrag import validation

    found = []
    for t in times:
        t0 = time.monotonic()
        found.append(validation.drag_against_transfer(rundir, t, work / f"t{t:.9g}", steps))
        print(f"{rundir} at {t:.9g}: {time.monotonic() - t0:.0f} s", file=sys.stderr)
    record = {
        "machine": f"{platform.node()} ({platform.machine()})",
        "date": time.strftime("%Y-%m-%d"),
        "starts": found,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(record, indent=1) + "\n")
    show(out)


def _cells(m: dict) -> str:
    return (
        f"total {m['total']:.4f}, per cell {100 * m['per_cell_every']:.1f} % rms, "
        f"clean cells {100 * m['per_cell_clean']:.1f} % ({m['clean_cells']})"
    )


def show(path: Path) -> None:
    record = json.loads(Path(path).read_text())
    print(f"# {Path(path).name}: {record['date']}, {record['machine']}")
    print("# recomputed drag (z) against the solver's UTrans of the step ending at / starting from")
    print("# each written state: total ratio; per-cell rms / rms transfer over every cell and")
    print("# over the cells no particle can have entered or left in the step")
    for start in record["starts"]:
        print(f"{start['case']} ({start['application']}) from t = {start['start']:.9g} s:")
        for row in start["rows"]:
            print(f"  t = {row['time']:.9g} s (step {row['dt']:.4g} s)")
            print(f"    step ending here:  {_cells(row['ending'])}")
            if row["next"] is not None:
                print(f"    step starting here: {_cells(row['next'])}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("rundir", type=Path)
    r.add_argument("work", type=Path)
    r.add_argument("out", type=Path)
    r.add_argument("--time", type=float, nargs="+", required=True)
    r.add_argument("--steps", type=int, default=2)
    s = sub.add_parser("show")
    s.add_argument("out", type=Path)
    args = parser.parse_args(argv)
    if args.command == "run":
        run(args.rundir, args.work, args.out, args.time, args.steps)
    else:
        show(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
