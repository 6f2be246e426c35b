"""Coverage of the 95 % intervals on synthetic data with a known answer, the project's
interval (snapshot bootstrap, sd inflated by sqrt(2 tau_int), Student t) side by side with
the plain bootstrap of the same replicates (no inflation for the time correlation: the
percentile interval of the bin ratios, and for kappa the replicates' sd with n - 1 dof).

    .venv/bin/python bench/interval_coverage.py [--seeds 100] [--boot 200] [--rho 0.5]

The data: ``coarsedrag.synthetic`` (a prescribed H(Delta_f, phi) whose limit is
1 - 3.1 h(phi), 28 phi bins x 6 widths, 20 snapshots with AR(1) noise of coefficient rho in
time). A seed covers kappa when kappa_lo <= 3.1 <= kappa_hi; bins are counted over all
seeds. Prints one table; the README quotes it.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from coarsedrag import fitting
from coarsedrag.synthetic import KAPPA, synthetic_tables, true_ratio


def one_seed(seed: int, n_boot: int, rho: float) -> dict[str, float]:
    st = fitting.stack(synthetic_tables(seed, rho=rho))
    corr, reps = fitting.correction_table(st, n_boot=n_boot, seed=seed, min_count=10)
    centres = 0.5 * (corr["phi_lo"] + corr["phi_hi"]).to_numpy()
    truth = true_ratio(corr["filter_dp"].to_numpy(), centres)
    ours = (corr["ratio_lo"] <= truth) & (truth <= corr["ratio_hi"])
    lo, hi = np.nanpercentile(reps, [2.5, 97.5], axis=1)
    plain = (lo <= truth) & (truth <= hi)
    ext = fitting.extrapolate(corr, reps)
    kap = fitting.fit_kappa(ext, reps, fitting.interval_of(corr, 0.95)).iloc[0]
    # the plain bootstrap: the same replicates, tau_int = 1/2 (independent snapshots)
    corr0 = corr.assign(tau_int=0.5)
    ext0 = fitting.extrapolate(corr0, reps)
    kap0 = fitting.fit_kappa(ext0, reps, fitting.interval_of(corr0, 0.95)).iloc[0]
    return {
        "bins": len(corr),
        "bins_ours": int(ours.sum()),
        "bins_plain": int(plain.sum()),
        "kappa_ours": float(kap["kappa_lo"] <= KAPPA <= kap["kappa_hi"]),
        "kappa_plain": float(kap0["kappa_lo"] <= KAPPA <= kap0["kappa_hi"]),
        "tau": float(np.median(corr["tau_int"])),
        "width_ratio": float(
            (kap["kappa_hi"] - kap["kappa_lo"]) / (kap0["kappa_hi"] - kap0["kappa_lo"])
        ),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--boot", type=int, default=200)
    ap.add_argument("--rho", type=float, default=0.5)
    args = ap.parse_args()
    start = time.perf_counter()
    rows = [one_seed(100 + s, args.boot, args.rho) for s in range(args.seeds)]
    n_bins = sum(r["bins"] for r in rows)

    def share(key: str) -> float:
        return sum(r[key] for r in rows) / (n_bins if key.startswith("bins") else len(rows))

    print(
        f"{args.seeds} seeds, {args.boot} replicates, AR(1) rho = {args.rho} "
        f"(true tau_int = {0.5 + args.rho / (1 - args.rho):.2f}; median measured "
        f"{np.median([r['tau'] for r in rows]):.2f}), {time.perf_counter() - start:.0f} s"
    )
    print("| interval (nominal 95 %) | kappa covered | bin ratios covered |")
    print("|---|---|---|")
    print(f"| inflated (coarsedrag) | {share('kappa_ours'):.0%} | {share('bins_ours'):.1%} |")
    print(f"| plain bootstrap | {share('kappa_plain'):.0%} | {share('bins_plain'):.1%} |")
    print(
        f"kappa interval width, inflated / plain: median "
        f"{np.median([r['width_ratio'] for r in rows]):.2f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
