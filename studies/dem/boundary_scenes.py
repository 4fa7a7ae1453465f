"""Disk assemblies for the boundary-method sweeps, each with a kind of disorder (numpy; `dense` and the
kinds built on it compact in YADE's periodic cell, so run under YADE).

Every builder returns (x, y, r) numpy arrays [m], mean radius 1 mm, reproducible from `seed`:
  dense(n, poly, seed)       compacted packing (radii uniform in 1 mm * (1 +- poly)), cut out of its periodic
                             cell: straight, rough sides (disorder: polydispersity)
  loose(n, phi, seed)        random non-overlapping cloud at solid fraction about phi (disorder: density);
                             at small tolerances it falls apart into detached groups
  sheared(folder)            the free disks of a shear-box snapshot (studies/run_shear_box.py output)
  eroded(n, frac, seed)      dense, then three rounds removing each true-boundary disk with probability frac:
                             pits and overhangs
  dangling(n, k, seed)       dense plus k chains of 3-6 disks, each touching the previous one, hanging out
                             of the surface (the paper's Fig. 4 situation)
"""
import math
import os

import numpy as np

from dem import referee

RADIUS = 1e-3


def dense(n=400, poly=0.3, seed=1):
    from dem import shear_box
    from dem import packing
    from yade import O
    comp = packing.compact_periodic(n, radius=RADIUS, rel_fuzz=poly, seed=seed, verbose=False)
    pos = [O.cell.wrap(O.bodies[i].state.pos) for i in comp['ids']]
    r = np.array([O.bodies[i].shape.radius for i in comp['ids']])
    O.reset()
    return np.array([p[0] for p in pos]), np.array([p[1] for p in pos]), r


def loose(n=400, phi=0.4, seed=1, poly=0.3):
    if not 0 < phi < 0.55:
        raise ValueError('loose: solid fraction must be in (0, 0.55), got %r' % phi)
    rng = np.random.default_rng(seed)
    r = RADIUS * (1 + poly * rng.uniform(-1, 1, n))
    side = math.sqrt(np.sum(math.pi * r ** 2) / phi)
    xs, ys, rs = [], [], []
    cell = 2.2 * r.max()
    grid = {}
    for ri in r:
        for _ in range(2000):
            x, y = rng.uniform(ri, side - ri, 2)
            gx, gy = int(x / cell), int(y / cell)
            if all((x - xs[k]) ** 2 + (y - ys[k]) ** 2 >= (ri + rs[k]) ** 2
                   for a in (-1, 0, 1) for b in (-1, 0, 1) for k in grid.get((gx + a, gy + b), ())):
                grid.setdefault((gx, gy), []).append(len(xs))
                xs.append(x)
                ys.append(y)
                rs.append(ri)
                break
    return np.array(xs), np.array(ys), np.array(rs)


def sheared(folder):
    import pandas as pd
    p = pd.read_csv(os.path.join(folder, 'particles.csv'))
    b = pd.read_csv(os.path.join(folder, 'boundary.csv'))
    free = p[~p.id.isin(set(b[b.role.isin(['drivenTop', 'drivenBottom'])].id))]
    return free.x.values, free.y.values, free.r.values


def eroded(n=400, frac=0.3, seed=1, poly=0.3):
    if not 0 <= frac <= 1:
        raise ValueError('eroded: fraction must be in [0, 1], got %r' % frac)
    x, y, r = dense(n, poly, seed)
    rng = np.random.default_rng(seed + 1000)
    keep = np.ones(len(x), bool)
    for _ in range(3):
        idx = np.nonzero(keep)[0]
        b = referee.true_boundary(x[idx], y[idx], r[idx], 0.1 * RADIUS)
        for k in set(b):
            if rng.random() < frac:
                keep[idx[k]] = False
    return x[keep], y[keep], r[keep]


def dangling(n=400, k=3, seed=1, poly=0.3):
    x, y, r = dense(n, poly, seed)
    rng = np.random.default_rng(seed + 2000)
    xs, ys, rs = list(x), list(y), list(r)
    cx, cy = x.mean(), y.mean()
    surface = referee.true_boundary(x, y, r, 0.1 * RADIUS)
    made, tries = 0, 0
    while made < k and tries < 200:
        tries += 1
        base = surface[rng.integers(len(surface))]
        ang = math.atan2(ys[base] - cy, xs[base] - cx) + rng.uniform(-0.7, 0.7)
        chain, px, py, pr = [], xs[base], ys[base], rs[base]
        for _ in range(rng.integers(3, 7)):
            ri = RADIUS * (1 + poly * rng.uniform(-1, 1))
            nx, ny = px + (pr + ri) * math.cos(ang), py + (pr + ri) * math.sin(ang)
            others = [(xs[j], ys[j], rs[j]) for j in range(len(xs)) if j != base] + chain[:-1]
            if any((nx - a) ** 2 + (ny - b) ** 2 < (ri + c + 0.2 * RADIUS) ** 2 for a, b, c in others):
                break
            chain.append((nx, ny, ri))
            px, py, pr = nx, ny, ri
            ang += rng.uniform(-0.5, 0.5)
        if len(chain) >= 3:
            for a, b, c in chain:
                xs.append(a)
                ys.append(b)
                rs.append(c)
            made += 1
    return np.array(xs), np.array(ys), np.array(rs)


BUILDERS = dict(dense=dense, loose=loose, eroded=eroded, dangling=dangling)
