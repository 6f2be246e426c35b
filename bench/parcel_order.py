"""How a run's parcel lists lose their order in space: per written time and rank, the median
distance in the cell numbering between consecutive parcels of the cloud as written (the order
the solver reads and walks them in; ``coarsedrag.cloud_order.disorder``).

    .venv/bin/python bench/parcel_order.py RUNDIR [--every 1]

RUNDIR is a run directory (results/<scene>/runs/<case>); its processor directories are read
where it has them, else the case itself. ``--every k`` reads every k-th written time. Times in
tau_p from the run's metadata. Only reads.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from coarsedrag import cloud_order, physics
from coarsedrag.readers import openfoam


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("rundir", type=Path)
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args(argv)
    meta = json.loads((a.rundir / "coarsedrag.json").read_text())
    m = meta["material"]
    tau = physics.stokes_relaxation_time(float(meta["d_p"]), m["rho_p"], m["mu_g"])
    roots = sorted(a.rundir.glob("processor*")) or [a.rundir]
    times = openfoam.time_directories(roots[0])[:: a.every]
    print(f"# {a.rundir}: median cell-label step between consecutive parcels, per rank")
    print("t [s]\tt [tau_p]\t" + "\t".join(r.name for r in roots))
    for t, tdir in times:
        cols = []
        for r in roots:
            cloud = r / tdir.name / "lagrangian" / "kinematicCloud"
            if not cloud.is_dir():
                cols.append("-")
                continue
            cols.append(f"{cloud_order.disorder(cloud_order.parcel_cells(cloud)):g}")
        if all(c == "-" for c in cols):
            continue
        print(f"{t:.6g}\t{t / tau:.2f}\t" + "\t".join(cols))
    return 0


if __name__ == "__main__":
    sys.exit(main())
