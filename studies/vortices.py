"""Vortices of the fluctuating velocity field (velocity minus the mean profile), coarse-grained on a grid.

Pure numpy/scipy: used while a run records (studies/run_shear_box.py) and by the figure scripts.
A vortex is a connected group of grid cells where the Okubo-Weiss parameter
    Q = s_n^2 + s_s^2 - omega^2   (s_n = du/dx - dv/dy, s_s = dv/dx + du/dy, omega = dv/dx - du/dy)
is below -threshold * std(Q) (cells with fewer than 2 disks, and their neighbours, are left out as
outside the material): rotation dominates strain there (Okubo 1970, Weiss 1991; the 0.2 threshold
is the one common in 2D-turbulence eddy censuses). Groups smaller than `min_cells` are ignored. Its size is
the diameter of the circle of the same area. Units: lengths [m], velocities [m/s], vorticity [1/s].
"""
import numpy as np
from scipy import ndimage


def fluctuation(y, vx):
    """vx minus its least-squares linear profile in y (the mean shear flow of the frame) [m/s]."""
    if len(y) < 3:
        raise ValueError('need at least 3 disks, got %d' % len(y))
    slope, icpt = np.polyfit(y, vx, 1)
    return vx - (slope * y + icpt)


def grid_field(x, y, ux, uy, x0, x1, y0, y1, cell, min_count=2):
    """Mean of (ux, uy) per grid cell of about `cell` [m] on [x0, x1] x [y0, y1]; cells with fewer than
    `min_count` disks are NaN (outside the material), and so are the gradients next to them.
    Returns ux_grid, uy_grid (shape nx, ny), x edges, y edges."""
    if not cell > 0 or not x1 > x0 or not y1 > y0:
        raise ValueError('grid needs cell > 0 and a non-empty window')
    nx, ny = max(3, int(round((x1 - x0) / cell))), max(3, int(round((y1 - y0) / cell)))
    ex, ey = np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)
    cnt = np.histogram2d(x, y, [ex, ey])[0]
    with np.errstate(invalid='ignore', divide='ignore'):
        gx = np.histogram2d(x, y, [ex, ey], weights=ux)[0] / cnt
        gy = np.histogram2d(x, y, [ex, ey], weights=uy)[0] / cnt
    sparse = cnt < min_count
    gx[sparse] = np.nan
    gy[sparse] = np.nan
    return gx, gy, ex, ey


def okubo_weiss(gx, gy, dx, dy):
    """(vorticity, Q) on the grid of grid_field [1/s, 1/s^2]."""
    dux, duy = np.gradient(gx, dx, axis=0), np.gradient(gx, dy, axis=1)
    dvx, dvy = np.gradient(gy, dx, axis=0), np.gradient(gy, dy, axis=1)
    omega = dvx - duy
    return omega, (dux - dvy) ** 2 + (dvx + duy) ** 2 - omega ** 2


def detect(x, y, vx, vy, window, cell, threshold=0.2, min_cells=2):
    """Vortices of one frame. x, y, vx, vy: disk centres [m] and velocities [m/s]; window (x0, x1, y0, y1)
    [m]; cell: grid spacing [m]. Returns (vortices, field) with vortices a list of dicts
    x, y (centre [m]), diameter [m], cells, sign (+1 counter-clockwise), and field a dict of the grid
    (ux, uy, omega, q, ex, ey, labels)."""
    ux = fluctuation(y, vx)
    gx, gy, ex, ey = grid_field(x, y, ux, vy, *window, cell)
    dx, dy = ex[1] - ex[0], ey[1] - ey[0]
    omega, q = okubo_weiss(gx, gy, dx, dy)
    sd = np.nanstd(q) if np.isfinite(q).any() else 0.0
    with np.errstate(invalid='ignore'):
        core = np.nan_to_num(q, nan=np.inf) < -threshold * sd
    labels, n = ndimage.label(core) if sd > 0 else (np.zeros(q.shape, int), 0)
    found = []
    cx, cy = 0.5 * (ex[1:] + ex[:-1]), 0.5 * (ey[1:] + ey[:-1])
    for k in range(1, n + 1):
        where = labels == k
        cells = int(where.sum())
        if cells < min_cells:
            labels[where] = 0
            continue
        ii, jj = np.nonzero(where)
        found.append(dict(x=float(cx[ii].mean()), y=float(cy[jj].mean()), cells=cells,
                          diameter=float(2 * np.sqrt(cells * dx * dy / np.pi)),
                          sign=int(np.sign(np.nansum(omega[where])))))
    return found, dict(ux=gx, uy=gy, omega=omega, q=q, ex=ex, ey=ey, labels=labels)
