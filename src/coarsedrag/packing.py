"""Initial particle positions in a fully periodic box, without overlaps.

:func:`random_packing` is random sequential addition in batches, checked with a
periodic k-d tree: uniform up to the faces (the periodic images are checked, so there
is no thinner outer layer), exact count, reproducible from a seed. It is fast up to
<phi> ~ 0.3 (the random sequential addition limit is ~0.38).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from . import physics
from .physics import Material


class PackingError(RuntimeError):
    pass


def random_packing(
    n: int,
    lengths: tuple[float, float, float],
    d_p: float,
    seed: int = 0,
    *,
    gap: float = 1e-3,
    max_rounds: int = 2000,
) -> NDArray[np.float64]:
    """``n`` non-overlapping spheres of diameter ``d_p`` in the periodic box ``lengths``.

    Centres are at least ``d_p (1 + gap)`` apart under periodic distances.
    """
    box = np.asarray(lengths, dtype=np.float64)
    rng = np.random.default_rng(seed)
    dmin = d_p * (1.0 + gap)
    placed = np.empty((0, 3))
    for _ in range(max_rounds):
        need = n - len(placed)
        if need == 0:
            return placed
        cand = rng.random((max(2 * need, 64), 3)) * box
        if len(placed):
            tree = cKDTree(placed, boxsize=box)
            dist, _ = tree.query(cand, k=1, distance_upper_bound=dmin)
            cand = cand[~np.isfinite(dist)]
        if len(cand) == 0:
            continue
        # resolve overlaps among the candidates: keep greedily in order
        ctree = cKDTree(cand, boxsize=box)
        pairs = ctree.query_pairs(dmin, output_type="ndarray")
        keep = np.ones(len(cand), dtype=bool)
        if len(pairs):
            pairs = pairs[np.argsort(pairs[:, 1], kind="stable")]
            for i, j in pairs:
                if keep[i] and keep[j]:
                    keep[j] = False
        cand = cand[keep][:need]
        placed = np.vstack([placed, cand])
    raise PackingError(
        f"could place only {len(placed)} of {n} particles of {d_p} m in {tuple(box)} m "
        f"after {max_rounds} rounds; <phi> is too close to the random packing limit"
    )


def min_periodic_distance(x: NDArray[np.float64], lengths: tuple[float, float, float]) -> float:
    """Smallest centre-to-centre distance under periodic wrap."""
    tree = cKDTree(np.mod(x, lengths), boxsize=np.asarray(lengths, dtype=np.float64))
    dist, _ = tree.query(np.mod(x, lengths), k=2)
    return float(dist[:, 1].min())


# ------------------------------------------------------------------------- LIGGGHTS


def contact_commands(m: Material) -> str:
    """LIGGGHTS material properties and the Hertz pair style of Table 1's particles; shared by
    the packing and the coupled run, so both see the same contacts."""
    return (
        f"fix m1 all property/global youngsModulus peratomtype {m.young:.6g}\n"
        f"fix m2 all property/global poissonsRatio peratomtype {m.poisson:.6g}\n"
        f"fix m3 all property/global coefficientRestitution peratomtypepair 1 "
        f"{m.restitution:.6g}\n"
        f"fix m4 all property/global coefficientFriction peratomtypepair 1 {m.friction:.6g}\n"
        "pair_style gran model hertz tangential history\n"
        "pair_coeff * *"
    )


#: the set-up lines every coarsedrag LIGGGHTS input starts with: spheres in a fully periodic
#: SI box; Table 1's Y = 1 MPa is below LIGGGHTS' SI floor of 5 MPa, hence soft_particles
PERIODIC_SI = """atom_style granular
atom_modify map array
boundary p p p
newton off
communicate single vel yes
units si
soft_particles yes"""

LIGGGHTS_TEMPLATE = """# coarsedrag: initial packing of {n} particles of {d_p:.6g} m, periodic box
{header}
region domain block 0 {lx:.12g} 0 {ly:.12g} 0 {lz:.12g} units box
create_box 1 domain
neighbor {skin:.6g} bin
neigh_modify delay 0
{contacts}
timestep {dt:.6g}
# inflated by {inflate:.3g} so that the shaken and relaxed packing has no overlap at d_p
fix pts all particletemplate/sphere {seed1} atom_type 1 density constant {rho_p:.6g} &
    radius constant {radius:.12g} volume_limit 1e-16
fix pdd all particledistribution/discrete {seed2} 1 pts 1.0
fix integr all nve/sphere
# insert/pack tops up to exactly {n} in the box; dense packings need a few passes, with a
# shake in between. The shake (a short granular-gas run at zero gravity) also removes the
# ~10 % thin layer next to the faces that insert/pack leaves: uniform up to the faces.
{passes}
# relax: stop the particles and let the contacts push them apart, with viscous damping
velocity all set 0 0 0
fix visc all viscous {damping:.6g}
run {relax_steps}
write_dump all custom {dump} id x y z radius modify format "%d %.17g %.17g %.17g %.17g"
"""


def liggghts_input(
    n: int,
    lengths: tuple[float, float, float],
    d_p: float,
    material: Material,
    *,
    seed: int = 1,
    inflate: float = 0.03,
    shake_steps: int = 2000,
    relax_steps: int = 4000,
    insert_passes: int = 4,
    dump: str = "packing.dump",
) -> str:
    """The ``in.liggghts_pack`` text: insert/pack of exactly ``n`` spheres, then shake and relax."""
    shake_speed = 0.3
    big = d_p * (1 + inflate)
    t_c = physics.hertz_contact_time(big, material, 3 * shake_speed)
    dt = t_c / 50.0
    mass = physics.particle_mass(big, material.rho_p)
    passes = (
        "variable nat equal atoms\n"
        + "\n".join(
            f'if "${{nat}} < {n}" then "fix ins{i} all insert/pack seed '
            f"{_prime_at_least(49979693 + 7919 * seed + 104729 * i)} distributiontemplate pdd "
            f"vel gaussian 0 0 0 {shake_speed} {shake_speed} {shake_speed} insert_every once "
            f'overlapcheck yes all_in no particles_in_region {n} region domain" '
            f'"run 1" "unfix ins{i}"\nrun {shake_steps}'
            for i in range(insert_passes)
        )
        + f"\n# straddling particles count half: trim any overshoot to exactly {n}\n"
        + (f"group extra id > {n}\ndelete_atoms group extra")
    )
    primes = tuple(_prime_at_least(base + 7919 * seed) for base in (15485863, 32452843))
    return LIGGGHTS_TEMPLATE.format(
        n=n,
        d_p=d_p,
        lx=lengths[0],
        ly=lengths[1],
        lz=lengths[2],
        skin=0.2 * big,
        header=PERIODIC_SI,
        contacts=contact_commands(material),
        dt=dt,
        inflate=inflate,
        seed1=primes[0],
        seed2=primes[1],
        passes=passes,
        rho_p=material.rho_p,
        radius=big / 2,
        shake_speed=shake_speed,
        shake_steps=shake_steps,
        relax_steps=relax_steps,
        damping=mass / (20 * t_c),
        dump=dump,
    )


def _prime_at_least(n: int) -> int:
    """LIGGGHTS wants its random seeds prime (and > 10000)."""
    n = max(int(n), 10007)
    while any(n % p == 0 for p in range(2, int(n**0.5) + 1)):
        n += 1
    return n


def read_liggghts_dump(path: str | Path) -> NDArray[np.float64]:
    """Positions (N, 3) of a ``dump custom`` / ``write_dump`` file, ordered by id."""
    from .readers import liggghts

    try:
        return liggghts.read_frame(path).vector("x", "y", "z")
    except liggghts.DumpError as exc:
        raise PackingError(str(exc)) from None


def liggghts_packing(
    n: int,
    lengths: tuple[float, float, float],
    d_p: float,
    workdir: str | Path,
    material: Material,
    *,
    seed: int = 1,
    executable: str = "liggghts",
) -> NDArray[np.float64]:
    """Run LIGGGHTS in ``workdir`` and return ``n`` overlap-free, uniform, wrapped positions."""
    import shutil
    import subprocess

    if shutil.which(executable) is None:
        raise PackingError(f"{executable} not found; install it (apt install liggghts)")
    work = Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    text = liggghts_input(n, lengths, d_p, material, seed=seed)
    (work / "in.liggghts_pack").write_text(text)
    # (Debian's LIGGGHTS 3.8 segfaults at exit with "-screen none": keep the screen, discard it)
    proc = subprocess.run(
        [executable, "-in", "in.liggghts_pack", "-log", "log.liggghts"],
        cwd=work,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        tail = (
            (work / "log.liggghts").read_text()[-1500:] if (work / "log.liggghts").exists() else ""
        )
        raise PackingError(f"LIGGGHTS packing failed in {work} (exit {proc.returncode}):\n{tail}")
    x = np.mod(read_liggghts_dump(work / "packing.dump"), lengths)
    if len(x) != n:
        raise PackingError(f"LIGGGHTS placed {len(x)} of {n} particles in {work}")
    gap = min_periodic_distance(x, lengths)
    if gap < d_p:
        raise PackingError(
            f"LIGGGHTS packing in {work} has overlaps: closest centres {gap / d_p:.6f} d_p apart"
        )
    return x
