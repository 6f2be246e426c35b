"""Reading a DPMFoam / MPPICFoam case (reconstructed, ascii) into snapshot arrays.

The fields are parsed directly (not through VTK): a uniform single-block blockMesh
numbers its cells x fastest, then y, then z, so an internal field reshapes to
``(nz, ny, nx)`` and is transposed to the contract's ``[ix, iy, iz]``. The cloud is
read from ``lagrangian/kinematicCloud/positions`` (v1912 writes the old
``(x y z) celli`` form next to the barycentric ``coordinates``), ``U`` and ``origId``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import drive
from ..snapshot import Snapshot

CLOUD = "kinematicCloud"


class FoamReadError(ValueError):
    """A case or field that cannot be read; the message names the file."""


def time_directories(case: Path) -> list[tuple[float, Path]]:
    """Written time directories (excluding 0 only if it has no cloud), sorted by time."""
    out = []
    for child in Path(case).iterdir():
        if not child.is_dir():
            continue
        try:
            t = float(child.name)
        except ValueError:
            continue
        out.append((t, child))
    return sorted(out)


def nearest_time(case: Path, time: float, tolerance: float) -> Path:
    """The time directory closest to ``time``; an error if none is within ``tolerance``."""
    times = time_directories(case)
    if not times:
        raise FoamReadError(f"{case}: no time directories")
    t, path = min(times, key=lambda tp: abs(tp[0] - time))
    if abs(t - time) > tolerance:
        have = ", ".join(f"{tt:.6g}" for tt, _ in times[-5:])
        raise FoamReadError(f"{case}: no time directory at t = {time:.6g} s (latest: {have})")
    return path


_BINARY = re.compile(rb"format\s+binary")


def is_binary(path: Path) -> bool:
    """Whether an OpenFOAM file says ``format binary`` in its header."""
    try:
        with open(path, "rb") as fh:
            return _BINARY.search(fh.read(2000)) is not None
    except FileNotFoundError:
        return False


def _body(path: Path) -> str:
    if is_binary(path):
        raise FoamReadError(
            f"{path}: a binary file where an ascii one was expected (read_snapshot converts "
            "binary times with foamFormatConvert; decomposed binary cases must be "
            "reconstructed first)"
        )
    try:
        return path.read_text()
    except FileNotFoundError:
        raise FoamReadError(f"{path}: missing") from None
    except UnicodeDecodeError:
        raise FoamReadError(f"{path}: not a text file (corrupt?)") from None


_ARCH = re.compile(rb"arch\s+\"LSB;label=(\d+);scalar=(\d+)\"")
_COUNT = re.compile(rb"\n(\d+)\s*([({])")


def read_binary_list(path: Path, components: int, kind: str) -> NDArray[Any]:
    """A binary IOField/List (``N(raw bytes)`` or uniform ``N{raw value}``) of ``kind``
    ``label`` or ``scalar`` with ``components`` per entry, from the header's arch."""
    raw = Path(path).read_bytes()
    arch = _ARCH.search(raw[:2000])
    label_bits, scalar_bits = (int(arch.group(1)), int(arch.group(2))) if arch else (32, 64)
    bits = label_bits if kind == "label" else scalar_bits
    dtype = np.dtype(f"<{'i' if kind == 'label' else 'f'}{bits // 8}")
    start = raw.find(b"}", raw.find(b"FoamFile"))
    m = _COUNT.search(raw, start)
    if start < 0 or m is None:
        raise FoamReadError(f"{path}: no binary list found")
    n = int(m.group(1))
    width = (1 if m.group(2) == b"{" else n) * components * dtype.itemsize
    body = raw[m.end() : m.end() + width]
    close = raw[m.end() + width : m.end() + width + 1]
    if len(body) != width or close not in (b")", b"}"):
        raise FoamReadError(f"{path}: binary list of {n} entries is truncated")
    vals = np.frombuffer(body, dtype=dtype).reshape(-1, components)
    if m.group(2) == b"{":
        vals = np.broadcast_to(vals, (n, components))
    return np.array(vals).squeeze(axis=1) if components == 1 else np.array(vals)


def ascii_copy(case: Path, time_name: str, work: Path) -> Path:
    """``case`` at ``time_name`` (mesh, fields, cloud) converted to ascii in ``work`` by
    OpenFOAM's own ``foamFormatConvert`` at 17 significant digits (lossless for doubles).

    Why this route: it is OpenFOAM's reader and writer for every class it writes (fields,
    clouds, mesh), so no binary layout is guessed here; the run directory is not touched."""
    import shutil
    import subprocess

    from ..runner import foam_env

    case, work = Path(case), Path(work)
    (work / "system").mkdir(parents=True, exist_ok=True)
    control = (case / "system" / "controlDict").read_text()
    for key, value in (("writeFormat", "ascii"), ("writePrecision", "17"),
                       ("writeCompression", "off")):  # fmt: skip
        control = re.sub(rf"(?m)^{key}\s+[^;]+;", f"{key} {value};", control)
    (work / "system" / "controlDict").write_text(control)
    shutil.copytree(
        case / "constant", work / "constant", ignore=shutil.ignore_patterns(f"{CLOUD}Positions")
    )
    shutil.copytree(case / time_name, work / time_name)
    for name in ("coarsedrag.json", drive.DRIVE_LOG):
        if (case / name).exists():
            shutil.copy2(case / name, work / name)
    r = subprocess.run(
        ["foamFormatConvert", "-case", str(work), "-constant", "-time", time_name],
        capture_output=True, text=True, env=foam_env(),
    )  # fmt: skip
    if r.returncode != 0:
        raise FoamReadError(
            f"{case / time_name}: foamFormatConvert could not convert this binary time to "
            f"ascii (exit {r.returncode}): {r.stdout[-800:]}{r.stderr[-400:]}"
        )
    # v1912's foamFormatConvert turns the cloud's label fields into a uniform -1 (seen on
    # origId): keep the binary originals, which read_cloud parses itself
    for name in ("origId", "origProcId"):
        src = case / time_name / "lagrangian" / CLOUD / name
        if src.exists():
            shutil.copy2(src, work / time_name / "lagrangian" / CLOUD / name)
    return work


def _binary_time(case: Path, tdir: Path) -> bool:
    names = [
        *(tdir / n for n in ("alpha.air", "U.air", "p")),
        tdir / "lagrangian" / CLOUD / "positions",
        case / "constant" / "polyMesh" / "points",
    ]
    return any(is_binary(p) for p in names)


_LIST = re.compile(r"\n(\d+)\s*\(")


def _list_block(text: str, path: Path, after: int = 0) -> tuple[int, str]:
    """The count and the body of the first ``N ( ... )`` list after ``after``: either the
    multi-line form, or the one-line form OpenFOAM writes for short lists (``1((0 0 1))``)."""
    m = _LIST.search(text, after)
    if not m:
        raise FoamReadError(f"{path}: no list found")
    n = int(m.group(1))
    body_start = m.end()
    newline = text.find("\n", body_start)
    if text[body_start:newline].strip() == "":  # multi-line list
        end = text.find("\n)", body_start - 1)
        if end < 0:
            raise FoamReadError(f"{path}: list of {n} entries is not closed (truncated file?)")
        return n, text[body_start:end]
    line = text[body_start : newline if newline >= 0 else len(text)]
    close = line.rfind(")")
    if close < 0:
        raise FoamReadError(f"{path}: list of {n} entries is not closed (truncated file?)")
    return n, line[:close]


def _numbers(block: str, path: Path) -> NDArray[np.float64]:
    cleaned = block.replace("(", " ").replace(")", " ")
    try:
        return np.array(cleaned.split(), dtype=np.float64)
    except ValueError as exc:
        raise FoamReadError(f"{path}: unreadable numbers ({exc})") from None


def read_internal_field(path: Path, n_cells: int, components: int) -> NDArray[np.float64]:
    """``internalField`` of a volScalarField (components=1) or volVectorField (3)."""
    text = _body(path)
    m = re.search(r"internalField\s+uniform\s+([^;]+);", text)
    if m:
        vals = _numbers(m.group(1), path)
        return np.broadcast_to(vals, (n_cells, components)).copy().squeeze()
    start = text.find("internalField")
    if start < 0:
        raise FoamReadError(f"{path}: no internalField")
    n, block = _list_block(text, path, start)
    if n != n_cells:
        raise FoamReadError(f"{path}: {n} values for a mesh of {n_cells} cells")
    vals = _numbers(block, path)
    if vals.size != n * components:
        raise FoamReadError(f"{path}: expected {n * components} numbers, found {vals.size}")
    return vals.reshape(n, components).squeeze()


def to_grid(values: NDArray[np.float64], shape: tuple[int, int, int]) -> NDArray[np.float64]:
    """Cell list in blockMesh order -> array indexed [ix, iy, iz] (C order)."""
    nx, ny, nz = shape
    extra = values.shape[1:]
    grid = values.reshape((nz, ny, nx, *extra))
    return np.ascontiguousarray(np.swapaxes(grid, 0, 2))


@dataclass
class CloudData:
    x: NDArray[np.float64]
    v: NDArray[np.float64]
    ids: NDArray[np.int64]
    d: NDArray[np.float64]


def read_cloud(time_dir: Path, cloud: str = CLOUD) -> CloudData:
    base = time_dir / "lagrangian" / cloud
    ptext = _body(base / "positions")
    n, block = _list_block(ptext, base / "positions")
    # each line: (x y z) celli
    rows = _numbers(block, base / "positions")
    if rows.size != 4 * n:
        raise FoamReadError(f"{base / 'positions'}: expected {n} entries of (x y z) celli")
    x = rows.reshape(n, 4)[:, :3].copy()

    def field(name: str, comps: int) -> NDArray[np.float64]:
        if is_binary(base / name):
            kind = "label" if name.startswith("orig") else "scalar"
            vals = read_binary_list(base / name, comps, kind).astype(np.float64)
            if vals.shape[0] != n:
                raise FoamReadError(f"{base / name}: {vals.shape[0]} entries for {n} particles")
            return vals
        text = _body(base / name)
        m = re.search(r"\n(\d+)\{([^}]*)\}", text)
        if m:  # uniform list: N{value}
            vals = _numbers(m.group(2), base / name)
            return np.broadcast_to(vals, (int(m.group(1)), comps)).copy().squeeze()
        k, blk = _list_block(text, base / name)
        if k != n:
            raise FoamReadError(f"{base / name}: {k} entries for {n} particles")
        return _numbers(blk, base / name).reshape(n, comps).squeeze()

    v = field("U", 3).reshape(n, 3)
    # origId counts per injecting processor: (origProcId, origId) is the stable identity
    ids = field("origId", 1).reshape(n).astype(np.int64)
    if (base / "origProcId").exists():
        ids += field("origProcId", 1).reshape(n).astype(np.int64) << 32
    d = field("d", 1).reshape(n)
    return CloudData(x=x, v=v, ids=ids, d=d)


_JUMP_START = re.compile(rb"zmin\s*\{[^}]*?\bjump\s+", re.S)
_JUMP_UNIFORM = re.compile(rb"uniform\s+([-+0-9.eE]+)\s*;")
_JUMP_LIST = re.compile(rb"nonuniform\s+List<scalar>\s*(\d+)\s*\(")


def _jump_entry(p_file: Path) -> tuple[bytes, int, int, float]:
    """(file bytes, start and end of the zmin ``jump`` value, the jump) of a written ``p``.

    OpenFOAM writes the jump ``uniform X`` or, after reconstructPar (seen with an odd cell
    count split over two ranks), ``nonuniform List<scalar> N(X X ...)``, ascii or binary; a
    list whose values are not all equal is refused (the drive here is one jump)."""
    raw = Path(p_file).read_bytes()
    head = _JUMP_START.search(raw, max(raw.rfind(b"boundaryField"), 0))
    if head is None:
        raise FoamReadError(f"{p_file}: no zmin fixedJump entry")
    at = head.end()
    m = _JUMP_UNIFORM.match(raw, at)
    if m is not None:
        return raw, at, m.end(), float(m.group(1))
    m = _JUMP_LIST.match(raw, at)
    if m is None:
        raise FoamReadError(
            f"{p_file}: the zmin jump is neither 'uniform X' nor 'nonuniform List<scalar>'"
        )
    n, body = int(m.group(1)), m.end()
    binary = re.search(rb"^\s*format\s+binary\s*;", raw[:2000], re.M) is not None
    if binary:
        values = np.frombuffer(raw[body : body + 8 * n], dtype="<f8")
        close = body + 8 * n
    else:
        close = raw.find(b")", body)
        values = np.array(raw[body:close].split(), dtype=np.float64)
    end = raw.find(b";", close)
    if values.size != n or close < 0 or end < 0 or raw[close : close + 1] != b")":
        raise FoamReadError(f"{p_file}: the zmin jump list is cut (expected {n} values)")
    lo, hi = float(values.min()), float(values.max())
    if hi - lo > 1e-9 * max(abs(lo), abs(hi), 1e-300):
        raise FoamReadError(
            f"{p_file}: the zmin fixedJump is not uniform ({n} values from {lo:.10g} to "
            f"{hi:.10g}); coarsedrag drives the box with one jump and cannot read or correct "
            "a varying one"
        )
    return raw, at, end + 1, float(values[0])


def pressure_jump_in(p_file: Path) -> float:
    """The zmin fixedJump written in a ``p`` file (ascii or binary; uniform, or a list of
    equal values)."""
    return _jump_entry(p_file)[3]


def set_pressure_jump(p_file: Path, jump: float) -> None:
    """Rewrite the zmin fixedJump of a written ``p`` as ``uniform jump`` (ascii or binary: the
    boundary entries are text in both, except a binary list, replaced whole), atomically."""
    from .. import atomic

    p_file = Path(p_file)
    raw, start, end, _ = _jump_entry(p_file)
    with atomic.output(p_file) as tmp:
        tmp.write_bytes(raw[:start] + f"uniform {float(jump)!r};".encode() + raw[end:])


@dataclass
class MomentumSeries:
    """Per-step momentum of the box [kg m/s]: gas (rho_g sum alpha u V) and particles."""

    t: NDArray[np.float64]
    gas: NDArray[np.float64]  # (n, 3)
    particles: NDArray[np.float64]  # (n, 3)

    @property
    def mixture(self) -> NDArray[np.float64]:
        return self.gas + self.particles


def _series_rows(root: Path, pattern: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(t, values) from ``root/<start time>/<pattern>`` files in the order they were written
    (start time, then file age). A restart from t0 supersedes every row at t >= t0 (a killed
    run wrote some of those before dying), so each time appears once."""
    files = []
    for d in root.glob("*"):
        try:
            start = float(d.name)
        except ValueError:
            continue
        files += [(start, f.stat().st_mtime, f) for f in d.glob(pattern)]
    t_all: list[float] = []
    v_all: list[list[float]] = []
    for _, _, f in sorted(files, key=lambda e: (e[0], e[1])):
        for line in f.read_text().splitlines():
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = line.replace("(", " ").replace(")", " ").split()
            try:
                t, vals = float(parts[0]), [float(v) for v in parts[1:4]]
            except (ValueError, IndexError):
                raise FoamReadError(f"{f}: cannot read the row {line[:80]!r}") from None
            if len(vals) != 3:
                raise FoamReadError(f"{f}: the row {line[:80]!r} has no vector")
            while t_all and t_all[-1] >= t * (1 - 1e-12):
                t_all.pop()
                v_all.pop()
            t_all.append(t)
            v_all.append(vals)
    return np.asarray(t_all), np.asarray(v_all, dtype=float).reshape(-1, 3)


def momentum_series(case: Path) -> MomentumSeries:
    """The per-step gas and particle momentum of a DPMFoam/MPPICFoam run, from the gas
    function object and the cloud's own log lines, on the steps both have."""
    case = Path(case)
    rho_g = float(case_metadata(case)["material"]["rho_g"])  # type: ignore[index]
    tg, g = _series_rows(case / "postProcessing" / drive.GAS_MOMENTUM, "*.dat")
    tp, pp = _series_rows(case / "postProcessing" / drive.CLOUD_MOMENTUM, "*.dat")
    if tg.size == 0 or tp.size == 0:
        raise FoamReadError(
            f"{case}/postProcessing: no {drive.GAS_MOMENTUM} or {drive.CLOUD_MOMENTUM} "
            "series (a run from an older coarsedrag, or one that never stepped)"
        )
    kg = np.round(tg, 12)
    kp = np.round(tp, 12)
    common, ig, ip = np.intersect1d(kg, kp, return_indices=True)
    return MomentumSeries(t=tg[ig], gas=rho_g * g[ig], particles=pp[ip])


def snapshot_constants(meta: dict[str, object]) -> dict[str, object]:
    """The Snapshot fields every reader takes from a case's coarsedrag.json."""
    mat = meta["material"]
    assert isinstance(mat, dict)
    return {
        "d_p": float(meta["d_p"]),  # type: ignore[arg-type]
        "rho_p": float(mat["rho_p"]),
        "rho_g": float(mat["rho_g"]),
        "mu_g": float(mat["mu_g"]),
        "gravity": np.array([0.0, 0.0, -float(mat["gravity"])]),
        "origin": np.zeros(3),
    }


def case_metadata(case: Path) -> dict[str, object]:
    path = Path(case) / "coarsedrag.json"
    try:
        return dict(json.loads(path.read_text()))
    except FileNotFoundError:
        raise FoamReadError(f"{path}: missing; was this case generated by coarsedrag?") from None


def check_uniform_mesh(case: Path, shape: tuple[int, int, int], lengths: np.ndarray) -> None:
    """The snapshot contract needs a uniform box grid: check the case's points against it."""
    path = Path(case) / "constant" / "polyMesh" / "points"
    text = _body(path)
    n, block = _list_block(text, path)
    nx, ny, nz = shape
    if n != (nx + 1) * (ny + 1) * (nz + 1):
        raise FoamReadError(
            f"{path}: {n} points, but a {nx} x {ny} x {nz} block has "
            f"{(nx + 1) * (ny + 1) * (nz + 1)}: the mesh is not the uniform box the snapshot "
            "format needs"
        )
    pts = _numbers(block, path).reshape(nz + 1, ny + 1, nx + 1, 3)
    for axis, (count, length) in enumerate(zip(shape, lengths, strict=True)):
        expect = np.linspace(0.0, length, count + 1)
        line = np.moveaxis(pts[..., axis], 2 - axis, 0)
        if np.abs(line - expect.reshape(-1, *([1] * (line.ndim - 1)))).max() > 1e-9 * length:
            raise FoamReadError(
                f"{path}: the grid is not uniform along {'xyz'[axis]} (expected {count} cells "
                f"of {length / count:.6g} m); the snapshot format needs a uniform box grid"
            )


def _decomposed_fields(
    case: Path, tname: str, n_cells: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], CloudData]:
    """alpha.air, U.air, p (global cell order) and the cloud of a decomposed case at ``tname``,
    assembled from processor*/ with each rank's cellProcAddressing."""
    alpha = np.full(n_cells, np.nan)
    u = np.full((n_cells, 3), np.nan)
    p = np.full(n_cells, np.nan)
    clouds = []
    procs = sorted(Path(case).glob("processor*"), key=lambda d: int(d.name[9:]))
    if not procs:
        raise FoamReadError(f"{case}: no processor* directories (not a decomposed case)")
    for proc in procs:
        addr_path = proc / "constant" / "polyMesh" / "cellProcAddressing"
        k, block = _list_block(_body(addr_path), addr_path)
        addr = _numbers(block, addr_path).astype(np.int64)
        tdir = proc / tname
        if not tdir.is_dir():
            raise FoamReadError(f"{tdir}: missing (the ranks did not all write time {tname})")
        alpha[addr] = read_internal_field(tdir / "alpha.air", k, 1)
        u[addr] = read_internal_field(tdir / "U.air", k, 3).reshape(k, 3)
        p[addr] = read_internal_field(tdir / "p", k, 1)
        if (tdir / "lagrangian" / CLOUD / "positions").exists():
            clouds.append(read_cloud(tdir))
    if np.isnan(alpha).any():
        raise FoamReadError(f"{case}: the processor directories do not cover every cell")
    cloud = CloudData(
        x=np.concatenate([c.x for c in clouds]),
        v=np.concatenate([c.v for c in clouds]),
        ids=np.concatenate([c.ids for c in clouds]),
        d=np.concatenate([c.d for c in clouds]),
    )
    return alpha, u, p, cloud


def read_snapshot(
    case: Path,
    time: float,
    *,
    tolerance: float | None = None,
    check_mesh: bool = True,
    decomposed: bool = False,
) -> Snapshot:
    """The snapshot at ``time`` of a coarsedrag-generated, reconstructed case.

    p is kinematic in the case and carries the mean-gradient ramp implied by the
    fixedJump drive; the snapshot's p_g is the periodic part p'' in Pa, mean zero.
    """
    case = Path(case)
    meta = case_metadata(case)
    dt = float(meta["dt"])  # type: ignore[arg-type]
    where = (
        sorted(case.glob("processor*"))[0] if decomposed and list(case.glob("processor*")) else case
    )
    tdir = nearest_time(where, time, tolerance if tolerance is not None else 0.5 * dt)
    if _binary_time(case, tdir):
        if decomposed:
            raise FoamReadError(
                f"{tdir}: binary and decomposed: reconstruct the case first (reconstructPar)"
            )
        import tempfile

        with tempfile.TemporaryDirectory(prefix="coarsedrag-ascii-") as tmp:
            converted = ascii_copy(case, tdir.name, Path(tmp))
            snap = read_snapshot(converted, float(tdir.name), tolerance=0.5 * dt,
                                 check_mesh=check_mesh)  # fmt: skip
        snap.source = f"{tdir.resolve()} (binary; converted by foamFormatConvert)"
        return snap
    shape = tuple(int(s) for s in meta["shape"])  # type: ignore[union-attr]
    lengths = np.asarray(meta["lengths"], dtype=np.float64)
    n_cells = int(np.prod(shape))
    spacing = lengths / np.asarray(shape)
    if check_mesh:
        check_uniform_mesh(case, shape, lengths)  # type: ignore[arg-type]
    if decomposed:
        a_list, u_list, p_list, cloud = _decomposed_fields(case, tdir.name, n_cells)
    else:
        a_list = read_internal_field(tdir / "alpha.air", n_cells, 1)
        u_list = read_internal_field(tdir / "U.air", n_cells, 3)
        p_list = read_internal_field(tdir / "p", n_cells, 1)
        cloud = read_cloud(tdir)
    alpha = to_grid(a_list, shape)  # type: ignore[arg-type]
    u_g = to_grid(u_list, shape)  # type: ignore[arg-type]
    p_kin = to_grid(p_list, shape)  # type: ignore[arg-type]
    mat = meta["material"]
    assert isinstance(mat, dict)
    rho_g = float(mat["rho_g"])
    # remove the ramp: across the box p rises by -jump from zmax to zmin, i.e. slope jump/Lz
    z = (np.arange(shape[2]) + 0.5) * spacing[2]
    jump = drive.jump_at(case, float(tdir.name), float(meta["pressure_jump"]), dt)  # type: ignore[arg-type]
    slope = jump / lengths[2]
    p_per = (p_kin - slope * z[None, None, :]) * rho_g
    p_per -= p_per.mean()
    order = np.argsort(cloud.ids, kind="stable")
    x = np.mod(cloud.x[order], lengths)
    x[x >= lengths] = 0.0  # guard against round-up of mod at the upper face
    return Snapshot(
        time=float(tdir.name),
        **snapshot_constants(meta),  # type: ignore[arg-type]
        spacing=spacing,
        phi=1.0 - alpha,
        u_g=u_g,
        p_g=p_per,
        x=x,
        v=cloud.v[order],
        ids=cloud.ids[order],
        backend=str(meta["application"]),
        source=str((case / tdir.name).resolve()) + (" (decomposed)" if decomposed else ""),
    )


def read_momentum_transfer(case: Path, time: float) -> NDArray[np.float64]:
    """Per-cell ``kinematicCloud:UTrans`` [kg m/s] of the step that ended at ``time``, on the
    grid [ix, iy, iz, 3]: the momentum the cloud gave the gas (divide by -dt for the drag
    the gas exerted on the particles of each cell)."""
    case = Path(case)
    meta = case_metadata(case)
    shape = tuple(int(s) for s in meta["shape"])  # type: ignore[union-attr]
    tdir = nearest_time(case, time, 0.5 * float(meta["dt"]))  # type: ignore[arg-type]
    path = tdir / f"{CLOUD}:UTrans"
    text = _body(path)
    n, block = _list_block(text, path, text.find("value"))
    if n != int(np.prod(shape)):
        raise FoamReadError(f"{path}: {n} values for {int(np.prod(shape))} cells")
    return to_grid(_numbers(block, path).reshape(n, 3), shape)  # type: ignore[arg-type]
