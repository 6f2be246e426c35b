"""Wallis' criterion for the MP-PIC set-up: the dynamic wave speed of MPPICFoam's
HarrisCrighton particle stress against the kinematic wave speed of the homogeneous
suspension, per particle size, <phi> and pSolid (the README's "Clusters with MP-PIC" quotes it).

    .venv/bin/python bench/wave_speeds.py [--d-p 50e-6 75e-6] [--phi 0.05 0.1 0.2]
                                          [--p-solid 10 1 0.1]

Uniform fluidization is stable where the dynamic wave outruns the kinematic one (c_d > c_k),
both relative to the particles: c_d = sqrt((d tau / d phi) / rho_p) with tau = pSolid phi^beta
/ max(a_p - phi, eps (1 - phi)), c_k = phi |dU/dphi| with U = (1 - phi) w the gas's superficial
velocity relative to the particles, w the uniform suspension's slip with OpenFOAM's Wen & Yu
drag against the gas buoyancy (coarsedrag.physics.kinematic_wave_speed). The material is the paper's
Table 1 (config/config.yaml's defaults); beta, alpha_packed and eps are the project's defaults
for solver.mppic. Pure arithmetic: no solver runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from coarsedrag import config, physics


def mppic_defaults() -> dict[str, float]:
    """beta, alpha_packed, eps of solver.mppic as the schema sets them."""
    schema = yaml.safe_load((Path(config.__file__).parents[2] / "config/schema.yaml").read_text())
    props = schema["properties"]["solver"]["properties"]["mppic"]["properties"]
    return {k: float(props[k]["default"]) for k in ("beta", "alpha_packed", "eps")}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d-p", type=float, nargs="+", default=[50e-6, 75e-6])
    ap.add_argument("--phi", type=float, nargs="+", default=[0.05, 0.1, 0.2])
    ap.add_argument("--p-solid", type=float, nargs="+", default=[10.0, 1.0, 0.1])
    args = ap.parse_args(argv)
    mat = physics.Material()
    mp = mppic_defaults()
    print(
        f"HarrisCrighton beta {mp['beta']:g}, alpha_packed {mp['alpha_packed']:g}, eps "
        f"{mp['eps']:g}; rho_p {mat.rho_p:g} kg/m^3, model-B Wen & Yu, gas buoyancy"
    )
    print("d_p_um\tphi\tslip_m_s\tc_k_m_s\tp_solid_Pa\tdtau_dphi_Pa\tc_d_m_s\tc_d/c_k\tWallis")
    for d_p in args.d_p:
        for phi in args.phi:
            w = physics.wen_yu_terminal_velocity(d_p, phi, mat, model="B")
            c_k = physics.kinematic_wave_speed(phi, d_p, mat)
            for p_solid in args.p_solid:
                slope = physics.harris_crighton_slope(
                    phi, p_solid, mp["beta"], mp["alpha_packed"], mp["eps"]
                )
                c_d = physics.dynamic_wave_speed(mat, slope)
                ratio = physics.wallis_ratio(phi, d_p, mat, p_solid=p_solid, **mp)
                verdict = "stable" if ratio > 1.0 else "unstable"
                print(
                    f"{d_p * 1e6:g}\t{phi:g}\t{w:.4f}\t{c_k:.4f}\t{p_solid:g}\t{slope:.3g}\t"
                    f"{c_d:.4f}\t{ratio:.2f}\t{verdict}"
                )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
