"""Pictures of the solid fraction like the paper's Fig. 2: grey scale 0 (white) to 0.64 (black).

One PNG per snapshot: a 3-D view of the box rendered off-screen with pyvista (VTK falls
back to its software OpenGL when there is no display), beside a vertical (x-z) and a
horizontal (x-y) slice through the middle of the box drawn with matplotlib.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .snapshot import Snapshot  # noqa: E402

PHI_RANGE = (0.0, 0.64)
CMAP = "gray_r"


def render_3d(snap: Snapshot, out: Path, window: tuple[int, int] = (500, 900)) -> Path:
    """Off-screen 3-D view of phi on the outer faces of the periodic box."""
    os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
    import pyvista as pv

    grid = pv.ImageData(
        dimensions=tuple(int(n) + 1 for n in snap.shape),
        spacing=tuple(float(h) for h in snap.spacing),
        origin=tuple(float(o) for o in snap.origin),
    )
    grid.cell_data["phi"] = snap.phi.ravel(order="F")  # VTK numbers cells x fastest
    plotter = pv.Plotter(off_screen=True, window_size=list(window))
    plotter.set_background("white")
    plotter.add_mesh(
        grid, scalars="phi", cmap=CMAP, clim=PHI_RANGE, show_scalar_bar=False, lighting=False
    )
    plotter.camera_position = "iso"
    plotter.camera.zoom(1.2)
    plotter.screenshot(str(out))
    plotter.close()
    return Path(out)


def phi_picture(snap: Snapshot, out: Path, title: str = "") -> Path:
    """3-D view and two mid-plane slices of phi in one PNG (and the slices' CSV-free PDF)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    nx, ny, nz = snap.shape
    lx, ly, lz = (snap.lengths / snap.d_p).tolist()
    with tempfile.TemporaryDirectory() as tmp:
        view = render_3d(snap, Path(tmp) / "view.png")
        image = plt.imread(view)
    fig, axes = plt.subplots(1, 3, figsize=(9.0, 5.2), gridspec_kw={"width_ratios": [1.1, 1, 1]})
    axes[0].imshow(image)
    axes[0].set_axis_off()
    axes[0].set_title("3-D view")
    kw = {"cmap": CMAP, "vmin": PHI_RANGE[0], "vmax": PHI_RANGE[1], "origin": "lower"}
    axes[1].imshow(snap.phi[:, ny // 2, :].T, extent=(0, lx, 0, lz), **kw)
    axes[1].set_title(f"x-z slice at y = {(ny // 2 + 0.5) * snap.spacing[1] / snap.d_p:.0f} $d_p$")
    axes[1].set_xlabel("x / $d_p$")
    axes[1].set_ylabel("z / $d_p$ (gravity down)")
    im = axes[2].imshow(snap.phi[:, :, nz // 2].T, extent=(0, lx, 0, ly), **kw)
    axes[2].set_title(f"x-y slice at z = {(nz // 2 + 0.5) * snap.spacing[2] / snap.d_p:.0f} $d_p$")
    axes[2].set_xlabel("x / $d_p$")
    axes[2].set_ylabel("y / $d_p$")
    fig.colorbar(im, ax=axes[1:], shrink=0.8, label=r"solid fraction $\phi$")
    fig.suptitle(title or f"t = {snap.time:.4g} s, N = {snap.n_particles:,}", fontsize=10)
    from .atomic import output

    with output(out) as tmp:
        fig.savefig(tmp, dpi=130, format="png")
    plt.close(fig)
    return out
