"""Vortices of a 2D particle flow: the per-frame detector used while a shear run records, and the census.

census() (and its command line, scripts/vortices FIELD.csv) is the one to use on any field: Gaussian
coarse-graining at a scale tied to the particle diameter, the swirling strength against the vorticity's noise
scale, and per vortex its centre, diameter (from the azimuthal velocity profile), sign and circulation; it is
tested on planted Lamb-Oseen vortices in noise and shear. detect() below is the simpler per-frame detector of
the shear runs' vortices.csv and Fig. 6b:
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


# ---------------------------------------------------------------- the census (any field, scripts/vortices)
def smooth_field(x, y, ux, uy, cell, width, min_weight=1.0):
    """Gaussian coarse-graining of point values on a grid of spacing `cell` [m] covering the points: each node
    holds sum(w u) / sum(w), w = exp(-r^2 / (2 width^2)); nodes whose summed weight is below `min_weight`
    (fewer than about one point within the kernel) are NaN, outside the material.
    Returns ux_grid, uy_grid (shape nx, ny), node x, node y."""
    from scipy.spatial import cKDTree
    if not cell > 0 or not width > 0:
        raise ValueError('cell and width must be > 0 [m], got %r and %r' % (cell, width))
    gx = np.arange(x.min(), x.max() + 0.5 * cell, cell)
    gy = np.arange(y.min(), y.max() + 0.5 * cell, cell)
    nodes = np.array(np.meshgrid(gx, gy, indexing='ij')).reshape(2, -1).T
    tree = cKDTree(np.column_stack([x, y]))
    su, sv, sw = np.zeros(len(nodes)), np.zeros(len(nodes)), np.zeros(len(nodes))
    for k, nb in enumerate(tree.query_ball_point(nodes, 3 * width)):
        if not nb:
            continue
        r2 = (x[nb] - nodes[k, 0]) ** 2 + (y[nb] - nodes[k, 1]) ** 2
        w = np.exp(-0.5 * r2 / width ** 2)
        su[k], sv[k], sw[k] = w @ ux[nb], w @ uy[nb], w.sum()
    with np.errstate(invalid='ignore', divide='ignore'):
        gu, gv = su / sw, sv / sw
    gu[sw < min_weight], gv[sw < min_weight] = np.nan, np.nan
    return gu.reshape(len(gx), len(gy)), gv.reshape(len(gx), len(gy)), gx, gy


def swirling_strength(gu, gv, dx, dy):
    """(vorticity [1/s], swirling strength [1/s]) of a gridded field: the imaginary part of the complex
    eigenvalues of the velocity gradient, sqrt(max(0, det A - (tr A)^2 / 4)); unlike the Okubo-Weiss
    parameter it is not fooled by dilation, which a granular flow has and an incompressible one does not."""
    dux, duy = np.gradient(gu, dx, axis=0), np.gradient(gu, dy, axis=1)
    dvx, dvy = np.gradient(gv, dx, axis=0), np.gradient(gv, dy, axis=1)
    det, tr = dux * dvy - duy * dvx, dux + dvy
    with np.errstate(invalid='ignore'):
        lam = np.sqrt(np.clip(det - 0.25 * tr ** 2, 0, None))
    return dvx - duy, lam


def census(x, y, ux, uy, diameter=None, cell=None, threshold=1.5, remove_shear=True, min_nodes=4):
    """Vortices of a 2D field of points: positions x, y [m] and velocities or displacements ux, uy ([m/s] or [m]).

    diameter: the particles' mean diameter [m] (default: the mean spacing of the points, sqrt(area / N) of their
    bounding box); cell: the coarse-graining scale [m] (default 2 diameters): the grid spacing is cell / 2 and
    the Gaussian kernel's width cell / 2. The mean linear profile of ux over y (simple shear) and the mean of uy
    are removed first (remove_shear). A vortex is a connected region where the swirling strength exceeds
    `threshold` times the RMS of the vorticity over the field; regions below `min_nodes` nodes are dropped. (With
    the default 1.5 and 4, planted Lamb-Oseen vortices in noise are found and noise alone gives none; a granular
    field's swirls are weaker than that, see correlation_size for a measure that needs no threshold.) Per vortex: centre (x, y) [m], the
    vorticity-weighted centroid of its region; diameter [m], twice the radius at which the mean azimuthal
    velocity around the centre peaks (2.24 core radii for a Lamb-Oseen vortex, whose azimuthal velocity peaks at
    1.12 rc), searched out to 3 times the region's equivalent radius; sign (+1 counter-clockwise); circulation
    [m^2/s, or m^2 for displacements], that of a circle of the vortex diameter; area [m^2] of the region. A
    smaller region of the same sign whose centre lies inside a larger vortex's diameter is a piece of it (noise
    splits a core): it is merged. Vortices are sorted by x, then y.
    Returns (list of dicts, field dict with the grid: ux, uy, omega, swirl, x, y, labels, noise).
    """
    from scipy import ndimage
    x, y, ux, uy = (np.asarray(a, float) for a in (x, y, ux, uy))
    if not (len(x) == len(y) == len(ux) == len(uy)):
        raise ValueError('x, y, ux, uy must have the same length')
    if len(x) < 10:
        raise ValueError('need at least 10 points, got %d' % len(x))
    if not np.isfinite(np.concatenate([x, y, ux, uy])).all():
        raise ValueError('x, y, ux, uy must be finite')
    if diameter is None:
        diameter = np.sqrt((x.max() - x.min()) * (y.max() - y.min()) / len(x))
    if cell is None:
        cell = 2.0 * diameter
    if not diameter > 0 or not cell > 0:
        raise ValueError('diameter and cell must be > 0 [m], got %r and %r' % (diameter, cell))
    if remove_shear:
        ux = fluctuation(y, ux)
        uy = uy - uy.mean()
    h = 0.5 * cell
    gu, gv, gx, gy = smooth_field(x, y, ux, uy, h, h)
    omega, lam = swirling_strength(gu, gv, h, h)
    finite = np.isfinite(omega)
    noise = float(np.std(omega[finite])) if finite.any() else 0.0
    core = np.nan_to_num(lam, nan=0.0) > threshold * noise if noise > 0 else np.zeros(lam.shape, bool)
    labels, n = ndimage.label(core)
    X, Y = np.meshgrid(gx, gy, indexing='ij')
    found = []
    for k in range(1, n + 1):
        where = labels == k
        if where.sum() < min_nodes:
            labels[where] = 0
            continue
        w = np.abs(omega[where])
        cx, cy = float((X[where] * w).sum() / w.sum()), float((Y[where] * w).sum() / w.sum())
        area = float(where.sum() * h * h)
        # mean azimuthal velocity on rings around the centre
        dxg, dyg = X - cx, Y - cy
        r = np.hypot(dxg, dyg)
        with np.errstate(invalid='ignore', divide='ignore'):
            ut = (dxg * gv - dyg * gu) / r
        rmax = 3 * np.sqrt(area / np.pi)
        edges = np.arange(0.5 * h, rmax + h, 0.5 * h)
        ok = np.isfinite(ut) & (r > 0)
        prof = []
        for a, b in zip(edges[:-1], edges[1:]):
            sel = ok & (r >= a) & (r < b)
            prof.append(ut[sel].mean() if sel.any() else np.nan)
        prof = np.array(prof)
        sign = int(np.sign(np.nansum(omega[where])))
        if not np.isfinite(prof).any():
            continue
        j = int(np.nanargmax(sign * prof))
        rpeak = 0.5 * (edges[j] + edges[j + 1])
        found.append(dict(x=cx, y=cy, diameter=2 * rpeak, sign=sign,
                          circulation=float(2 * np.pi * rpeak * prof[j]), area=area))
    # a vortex split by noise: a smaller region of the same sign whose centre lies inside a larger vortex's core
    kept = []
    for v in sorted(found, key=lambda v: -v['area']):
        host = next((u for u in kept if u['sign'] == v['sign']
                     and np.hypot(u['x'] - v['x'], u['y'] - v['y']) < 0.5 * u['diameter']), None)
        if host is None:
            kept.append(v)
        else:
            host['area'] += v['area']
    kept.sort(key=lambda v: (v['x'], v['y']))
    return kept, dict(ux=gu, uy=gv, omega=omega, swirl=lam, x=gx, y=gy, labels=labels, noise=noise)


def correlation_size(x, y, ux, uy, diameter=None, cell=None, remove_shear=True):
    """Vortex size without a threshold: the distance at which the spatial autocorrelation of the (non-affine)
    field reaches its first negative minimum [m], where the flow on the far side of a swirl runs back. The field is
    coarse-grained as in census (grid and kernel cell / 2); the correlation C(r) = <u(p) . u(p + r)> / <u . u> is
    averaged over directions, with the material's mask so that the empty grid outside it does not count. For a
    lattice of counter-rotating square cells of side a (Taylor-Green vortices of diameter a) it is a. Returns
    (size [m] or NaN when C never turns negative, r [m], C(r))."""
    x, y, ux, uy = (np.asarray(a_, float) for a_ in (x, y, ux, uy))
    if len(x) < 10 or not (len(x) == len(y) == len(ux) == len(uy)):
        raise ValueError('need at least 10 points and x, y, ux, uy of the same length')
    if diameter is None:
        diameter = np.sqrt((x.max() - x.min()) * (y.max() - y.min()) / len(x))
    if cell is None:
        cell = 2.0 * diameter
    if remove_shear:
        ux, uy = fluctuation(y, ux), uy - uy.mean()
    h = 0.5 * cell
    gu, gv, gx, gy = smooth_field(x, y, ux, uy, h, h)
    mask = np.isfinite(gu) & np.isfinite(gv)
    gu, gv = np.where(mask, gu, 0.0), np.where(mask, gv, 0.0)
    shape = [2 * n for n in gu.shape]  # zero padding: no wrap-around

    def auto(f):
        F = np.fft.rfft2(f, shape)
        return np.fft.irfft2(F * np.conj(F), shape)

    num = auto(gu) + auto(gv)
    cnt = auto(mask.astype(float))
    ix = np.fft.fftfreq(shape[0], 1.0 / shape[0])
    iy = np.fft.fftfreq(shape[1], 1.0 / shape[1])
    r = np.hypot(*np.meshgrid(ix * h, iy * h, indexing='ij'))
    valid = cnt > 0.25 * cnt.max()  # separations that enough of the material pairs up
    rmax = 0.5 * min((x.max() - x.min()), (y.max() - y.min()))
    edges = np.arange(0, rmax + h, h)
    corr = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = valid & (r >= lo) & (r < hi)
        corr.append(num[sel].sum() / cnt[sel].sum() if sel.any() else np.nan)
    corr = np.array(corr) / corr[0]
    rc = 0.5 * (edges[:-1] + edges[1:])
    size = np.nan
    for k in range(1, len(corr) - 1):
        if corr[k] < 0 and corr[k] <= corr[k - 1] and corr[k] <= corr[k + 1]:
            size = rc[k]
            break
    return size, rc, corr


def main(argv=None):
    """scripts/vortices FIELD.csv [--diameter D] [--cell C] [--threshold T]: the census as CSV on stdout."""
    import argparse
    import sys
    import pandas as pd
    ap = argparse.ArgumentParser(prog='vortices', description='Vortex census of a 2D field: reads CSV columns x, y, ux, uy '
                                 '(positions [m] and velocities or displacements); removes the mean linear profile of ux '
                                 'over y; writes one row per vortex to stdout: x,y,diameter,sign,circulation,area.')
    ap.add_argument('field', help='CSV file with columns x, y, ux, uy (- for stdin)')
    ap.add_argument('--diameter', type=float, help='mean particle diameter [m] (default: the mean point spacing)')
    ap.add_argument('--cell', type=float, help='coarse-graining scale [m] (default: 2 diameters)')
    ap.add_argument('--threshold', type=float, default=1.5, help='swirling strength over the RMS vorticity (default 1.5)')
    a = ap.parse_args(argv)
    try:
        t = pd.read_csv(sys.stdin if a.field == '-' else a.field, comment='#')
    except (OSError, ValueError) as e:
        ap.error('cannot read %s: %s' % (a.field, e))
    missing = [c for c in ('x', 'y', 'ux', 'uy') if c not in t]
    if missing:
        ap.error('%s has no column %s (columns: %s)' % (a.field, ', '.join(missing), ', '.join(t.columns)))
    try:
        found, _ = census(t.x.values, t.y.values, t.ux.values, t.uy.values, a.diameter, a.cell, a.threshold)
    except ValueError as e:
        ap.error(str(e))
    pd.DataFrame(found, columns=['x', 'y', 'diameter', 'sign', 'circulation', 'area']).to_csv(sys.stdout, index=False)
    return 0


if __name__ == '__main__':
    import sys
    sys.exit(main())
