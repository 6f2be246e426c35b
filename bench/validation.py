"""The figures the README's "Validation of the solver set-up" quotes, measured: the same
cases as ``tests/test_validation.py`` (``coarsedrag.validation``), which asserts the
tolerances; this prints what was seen.

    .venv/bin/python bench/validation.py [--seeds 1 2] [--out bench/figures/validation.txt]

Cases: one 75 um particle settling (6 tau_p); a homogeneous suspension at <phi> = 0.1 (660
particles, smoke box, 2 ranks, 2 tau_p; once per packing seed: its drag-against-transfer
figures are given per snapshot of every run); 2640 particles at <phi> = 0.1 with the
collisions off on cells of 6 and 3 d_p (0.25 and 0.5 tau_p).
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from coarsedrag import validation


def pct(a: float, b: float) -> str:
    """a against b, as a signed percentage."""
    return f"{100.0 * (a / b - 1.0):+.2f} %"


def join(values, spec: str = ".4f", scale: float = 1.0, unit: str = "") -> str:
    return ", ".join(f"{scale * v:{spec}}{unit}" for v in values)


def span(values) -> str:
    v = list(values)
    return f"{min(v):.4g}-{max(v):.4g}" if len(v) > 1 else f"{v[0]:.4g}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    lines = [
        f"# bench/validation.py on {time.strftime('%Y-%m-%d')}, "
        f"{platform.machine()} {platform.processor() or ''}".rstrip()
    ]

    def say(text: str) -> None:
        print(text, flush=True)
        lines.append(text)

    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        t0 = time.perf_counter()
        m = validation.single_particle(work / "single")
        say("## one 75 um particle, box 80 d_p, cells 20 d_p, 6 tau_p")
        say(
            f"slip at the snapshots {', '.join(f'{v:.4f}' for v in m['slips'])} m/s; "
            f"model B at its cell's voidage {m['expected']:.4f} m/s; "
            f"last {pct(m['slips'][-1], m['expected'])}; "
            f"case check: steady {m['steady']}, budget error {100 * m['budget_error']:+.2f} % "
            f"({time.perf_counter() - t0:.0f} s)"
        )

        for cell_dp in (6, 3):
            t0 = time.perf_counter()
            m = validation.initial_slip(work / f"initial{cell_dp}", cell_dp)
            say(f"## 2640 particles, <phi> = 0.1, 24^3 d_p, cells {cell_dp} d_p, collisions off")
            e = m["expected"]
            say(
                f"Wen & Yu (B) at <phi>: {e:.4f} m/s; at 0.25, 0.5 tau_p: seen slip "
                f"{', '.join(pct(v, e) for v in m['seen'])}; domain-mean slip "
                f"{', '.join(pct(v, e) for v in m['domain'])}; particle-weighted cell phi "
                f"{', '.join(f'{v:.4f}' for v in m['weighted_phi'])}; drag / weight "
                f"{', '.join(f'{v:.4f}' for v in m['drag_over_weight'])} "
                f"({time.perf_counter() - t0:.0f} s)"
            )

        every, clean, n_clean, totals = [], [], [], []
        for seed in args.seeds:
            t0 = time.perf_counter()
            m = validation.homogeneous_suspension(work / f"homog{seed}", tasks=2, seed=seed)
            e = m["expected"]
            say(f"## 660 particles, <phi> = 0.1, smoke box, 2 ranks, 2 tau_p, packing seed {seed}")
            say(
                f"Wen & Yu (B) at <phi>: {e:.4f} m/s; seen slip per snapshot "
                f"{', '.join(pct(v, e) for v in m['seen'])} (against own-cell phi: "
                f"{', '.join(pct(v, o) for v, o in zip(m['seen'], m['own'], strict=True))}); "
                f"particle-weighted cell phi {', '.join(f'{v:.3f}' for v in m['weighted_phi'])}; "
                f"domain-mean slip {', '.join(pct(v, e) for v in m['domain'])}"
            )
            corr = m["corrections"]
            before = ", ".join(f"{100 * c['rate_over_weight']:+.2f} %" for c in corr)
            after = "none" if m["rate"] is None else f"{100 * m['rate']['rate']:+.2f} %"
            say(
                f"drag / weight {', '.join(f'{v:.4f}' for v in m['drag_over_weight'])}; mixture "
                f"momentum rate / W: {before} before the drive correction(s) at "
                f"{join([c['time'] for c in corr], '.4g', unit=' s')}, {after} after"
            )
            say(
                f"drag recomputed / solver's transfer (total) "
                f"{', '.join(f'{v:.4f}' for v in m['drag_over_transfer'])}; per cell rms, every "
                f"cell {', '.join(f'{100 * v:.1f} %' for v in m['per_cell_every'])}; cells no "
                f"particle can have entered or left {join(m['per_cell_clean'], '.1f', 100, ' %')} "
                f"({', '.join(str(v) for v in m['clean_cells'])} of {m['cells']}) "
                f"({time.perf_counter() - t0:.0f} s)"
            )
            every += m["per_cell_every"]
            clean += m["per_cell_clean"]
            n_clean += m["clean_cells"]
            totals += m["drag_over_transfer"]
        say(
            f"## over {len(every)} snapshots of {len(args.seeds)} runs: total drag / transfer "
            f"{span(totals)}, per cell rms every cell {span(100 * np.array(every))} %, "
            f"untouched cells {span(100 * np.array(clean))} % ({span(n_clean)} cells)"
        )
    if args.out is not None:
        args.out.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
