"""Vortices of a 2D particle flow: the census (swirling strength), its per-frame use in the shear runs, and a
threshold-free size.

census() (command line: scripts/vortices FIELD.csv) coarse-grains the field with a Gaussian kernel at a scale tied
to the particle diameter, finds the regions where the swirling strength exceeds a multiple of the RMS vorticity, and
gives per vortex its centre, diameter (from the azimuthal velocity profile), sign, circulation and area; it is tested
on planted Lamb-Oseen vortices in noise and shear. frame_census() is the census of one frame of a shear run
(studies/run_shear_box.py: vortices.csv and series.csv's nVortices, vortexDiameter), with the conventions of the
vortex study (diameter = the mean disk diameter, coarse-graining scale 2 mean diameters). correlation_size() sizes
the swirls without a threshold. Units: lengths [m], velocities [m/s] (or displacements [m]), vorticity [1/s].
"""
import numpy as np

MIN_POINTS = 10  # census's smallest field [points]
FRAME_COLUMNS = ['x', 'y', 'diameter', 'diameterOverD', 'sign', 'circulation', 'area']  # frame_census's, vortices.csv's


class TooFewPoints(ValueError):
    """The field has fewer than MIN_POINTS points: too few for a census (a frame with so few disks has no vortex)."""


def fluctuation(y, vx):
    """vx minus its least-squares linear profile in y (the mean shear flow of the frame) [m/s]."""
    if len(y) < 3:
        raise ValueError('need at least 3 disks, got %d' % len(y))
    slope, icpt = np.polyfit(y, vx, 1)
    return vx - (slope * y + icpt)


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
    splits a core): it is merged. Vortices are sorted by x, then y. Scaling the field by a constant changes no
    vortex but its circulation (the threshold is relative to the field's own RMS vorticity): velocities and the
    displacements over a short time give the same census.
    Returns (list of dicts, field dict with the grid: ux, uy, omega, swirl, x, y, labels, noise).
    Raises TooFewPoints (a ValueError) for fewer than MIN_POINTS points, and ValueError for arrays of different
    lengths, non-finite values, threshold <= 0, diameter or cell <= 0, or a cell so large that the grid has a single
    node across the field in x or y (cell / 2 more than about twice the span).
    """
    from scipy import ndimage
    x, y, ux, uy = (np.asarray(a, float) for a in (x, y, ux, uy))
    if not (len(x) == len(y) == len(ux) == len(uy)):
        raise ValueError('x, y, ux, uy must have the same length')
    if len(x) < MIN_POINTS:
        raise TooFewPoints('need at least %d points, got %d' % (MIN_POINTS, len(x)))
    if not np.isfinite(np.concatenate([x, y, ux, uy])).all():
        raise ValueError('x, y, ux, uy must be finite')
    if not threshold > 0:
        raise ValueError('threshold must be > 0 (a multiple of the RMS vorticity), got %r' % (threshold,))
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
    if min(len(gx), len(gy)) < 2:  # no gradient on a single node
        raise ValueError('cell (%g m) too large for the field: its grid, spacing cell / 2, has %d x %d nodes over the '
                         'field (%g m by %g m); cell must be below about 4 times the smaller span' % (cell, len(gx), len(gy),
                                                                                             np.ptp(x), np.ptp(y)))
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


def remove_profile(y, ux, uy, band):
    """ux and uy minus the mean of their horizontal band, `band` [m] high, counted from the lowest point: the mean
    flow profile of a sheared layer whatever its shape, and the bands' mean vertical motion (dilation) [units of
    ux, uy]. A linear fit would leave a localised profile's curvature in the field, which raises the RMS vorticity
    that census's threshold is measured against."""
    y, ux, uy = (np.asarray(a, float) for a in (y, ux, uy))
    if not band > 0:
        raise ValueError('band must be > 0 [m], got %r' % (band,))
    if len(y) == 0:
        return ux.copy(), uy.copy()
    k = np.floor((y - y.min()) / band).astype(int)
    n = np.maximum(np.bincount(k), 1)
    return ux - (np.bincount(k, weights=ux) / n)[k], uy - (np.bincount(k, weights=uy) / n)[k]


def frame_census(x, y, vx, vy, dmean, window=None):
    """Vortices of one frame of a shear run (studies/run_shear_box.py's vortices.csv and series.csv, and its Fig. 6b).

    x, y: disk centres [m]; vx, vy: their velocities [m/s] (displacements [m] give the same vortices); dmean: the
    mean disk diameter [m]; window (x0, x1, y0, y1) [m]: only the disks strictly inside it count (None: all). The
    mean flow is removed band by band (remove_profile, bands 2 dmean high), then census(diameter=dmean,
    cell=2 dmean) with its default threshold: the conventions of studies/vortex_study.py. Fewer than MIN_POINTS
    disks in the window is a frame without a vortex: the result is empty, and the run goes on; any other bad input
    raises ValueError. Returns (vortices, field): census's vortices (dicts x, y, diameter [m], sign, circulation,
    area [m^2]), each with diameterOverD, its diameter over dmean; and census's grid (None for too few disks)."""
    x, y, vx, vy = (np.asarray(a, float) for a in (x, y, vx, vy))
    if not (len(x) == len(y) == len(vx) == len(vy)):
        raise ValueError('x, y, vx, vy must have the same length')
    if not dmean > 0:
        raise ValueError('dmean must be > 0 [m], got %r' % (dmean,))
    if not np.isfinite(np.concatenate([x, y, vx, vy])).all():
        raise ValueError('x, y, vx, vy must be finite')
    if window is not None:
        x0, x1, y0, y1 = window
        inside = (x > x0) & (x < x1) & (y > y0) & (y < y1)
        x, y, vx, vy = x[inside], y[inside], vx[inside], vy[inside]
    ux, uy = remove_profile(y, vx, vy, 2 * dmean)
    try:
        found, field = census(x, y, ux, uy, diameter=dmean, cell=2 * dmean)
    except TooFewPoints:
        return [], None
    for v in found:
        v['diameterOverD'] = v['diameter'] / dmean
    return found, field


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


def check_scales(x, y, diameter=None, cell=None):
    """The command line's check of --diameter and --cell against the field (positions x, y, finite, at least
    MIN_POINTS): ValueError naming the option and the unit (that of the columns x, y) for a field that spans nothing
    in x or y, a diameter that is not > 0 or not smaller than the field's extent (the smaller of its spans in x and
    y), or a cell that is not > 0 or not smaller than twice the extent (the grid's spacing, cell / 2, must be
    below the extent, or the grid has a single node across and no gradient)."""
    extent = float(min(np.ptp(x), np.ptp(y)))
    if not extent > 0:
        raise ValueError('the field spans %g in x and %g in y [m, the unit of its columns x, y]: a 2D field is needed'
                         % (np.ptp(x), np.ptp(y)))
    if diameter is not None and not 0 < diameter < extent:
        raise ValueError("--diameter [m, the unit of the columns x, y] must be > 0 and smaller than the field's extent "
                         "(the smaller of its spans in x and y), %g, got %g" % (extent, diameter))
    if cell is not None and not 0 < cell < 2 * extent:
        raise ValueError("--cell [m, the unit of the columns x, y] must be > 0 and smaller than twice the field's extent "
                         "(the smaller of its spans in x and y), %g, got %g" % (2 * extent, cell))


def main(argv=None):
    """scripts/vortices FIELD.csv [--diameter D] [--cell C] [--threshold T]: the census as CSV on stdout. A bad option
    or field: argparse's usage line and one error line on stderr, exit code 2."""
    import argparse
    import sys
    import pandas as pd
    ap = argparse.ArgumentParser(prog='vortices', description='Vortex census of a 2D field: reads CSV columns x, y, ux, uy '
                                 '(positions [m] and velocities or displacements); removes the mean linear profile of ux '
                                 'over y; writes one row per vortex to stdout: x,y,diameter,sign,circulation,area.')
    ap.add_argument('field', help='CSV file with columns x, y, ux, uy (- for stdin)')
    ap.add_argument('--diameter', type=float, help='mean particle diameter [m, the unit of x, y], > 0 and smaller than '
                    "the field's extent (default: the mean point spacing)")
    ap.add_argument('--cell', type=float, help='coarse-graining scale [m, the unit of x, y], > 0 and smaller than twice '
                    "the field's extent (default: 2 diameters)")
    ap.add_argument('--threshold', type=float, default=1.5, help='swirling strength over the RMS vorticity (default 1.5)')
    a = ap.parse_args(argv)
    if not a.threshold > 0:
        ap.error('--threshold must be > 0 (a multiple of the RMS vorticity), got %g' % a.threshold)
    try:
        t = pd.read_csv(sys.stdin if a.field == '-' else a.field, comment='#')
    except (OSError, ValueError) as e:
        ap.error('cannot read %s: %s' % (a.field, e))
    missing = [c for c in ('x', 'y', 'ux', 'uy') if c not in t]
    if missing:
        ap.error('%s has no column %s (columns: %s)' % (a.field, ', '.join(missing), ', '.join(t.columns)))
    try:
        x, y, ux, uy = (np.asarray(t[c].values, float) for c in ('x', 'y', 'ux', 'uy'))
    except (TypeError, ValueError):
        ap.error('%s: a value of x, y, ux or uy is not a number' % a.field)
    try:
        if len(x) >= MIN_POINTS and np.isfinite(np.concatenate([x, y])).all():  # else census names the problem
            check_scales(x, y, a.diameter, a.cell)
        found, _ = census(x, y, ux, uy, a.diameter, a.cell, a.threshold)
    except ValueError as e:
        ap.error(str(e))
    pd.DataFrame(found, columns=['x', 'y', 'diameter', 'sign', 'circulation', 'area']).to_csv(sys.stdout, index=False)
    return 0


if __name__ == '__main__':
    import sys
    sys.exit(main())
