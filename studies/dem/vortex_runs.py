"""Vortices of recorded shear runs: the census and the correlation size over strain increments of a run's
fields.csv (every disk's position per frame, written by studies/run_shear_box.py with `records` and `fieldFrom`).
Shared by the vortex study (dem.vortex_study) and the vortex size scan (dem.vortex_scan)."""
import json
import os

import numpy as np
import pandas as pd

from dem import vortices

DGAMMAS = [0.01, 0.02, 0.05, 0.1, 0.2]


def increments(fields, dgamma):
    """Pairs of frames (a, b) whose strains differ by about dgamma, consecutive and not overlapping."""
    frames = fields.groupby('frame').strain.first().sort_index()
    fr, st = list(frames.index), list(frames.values)
    pairs, k = [], 0
    while k < len(fr):
        j = next((j for j in range(k + 1, len(fr)) if st[j] - st[k] >= dgamma * (1 - 1e-6)), None)
        if j is None:
            break
        pairs.append((fr[k], fr[j]))
        k = j
    return pairs


def displacement(fields, a, b, band):
    """Disks present in frames a and b: positions at a in the material's frame and the non-affine displacement from
    a to b: the displacement minus the mean displacement of the disks' horizontal band (`band` [m] high), which
    removes the mean flow profile whatever its shape (dem.vortices.remove_profile)."""
    fa = fields[fields.frame == a].set_index('id')
    fb = fields[fields.frame == b].set_index('id')
    j = fa.join(fb[['x', 'y']], rsuffix='1', how='inner')
    ux, uy = vortices.remove_profile(j.ym.values, (j.x1 - j.x).values, (j.y1 - j.y).values, band)
    return j.xm.values, j.ym.values, ux, uy


def run_info(folder):
    """(mean diameter [m], box width over the mean diameter [-]) of a run folder's params.json."""
    with open(os.path.join(folder, 'params.json')) as f:
        p = json.load(f)
    return p['meanDiameter'], p['width0'] / p['meanDiameter']


def analyse_run(folder, name, params, dmean, dgammas=DGAMMAS, field_of=None):
    """The census and correlation rows of one run folder over every increment of each dgamma, the field's area [m^2],
    and (for the increment `field_of` = (dgamma, index)) that increment's field and vortices as data frames."""
    fields = pd.read_csv(os.path.join(folder, 'fields.csv'), comment='#')
    rows, sizes, area, extra = [], [], None, {}
    tag = dict(run=name, setup=params['variant'], inertial=params['inertial'])
    for dg in dgammas:
        for k, (a, b) in enumerate(increments(fields, dg)):
            x, y, ux, uy = displacement(fields, a, b, 2 * dmean)
            found, _ = vortices.census(x, y, ux, uy, diameter=dmean, cell=2 * dmean)
            size, _, corr = vortices.correlation_size(x, y, ux, uy, diameter=dmean, cell=2 * dmean)
            sizes.append(dict(tag, dgamma=dg, pair=k, correlationSizeOverD=size / dmean,
                              correlationMinimum=float(np.nanmin(corr))))
            area = (x.max() - x.min()) * (y.max() - y.min())
            for v in found:
                rows.append(dict(tag, dgamma=dg, pair=k, x=v['x'], y=v['y'], diameterOverD=v['diameter'] / dmean,
                                 sign=v['sign'], circulation=v['circulation']))
            if not found:  # an increment without vortices still counts
                rows.append(dict(tag, dgamma=dg, pair=k, x=np.nan, y=np.nan, diameterOverD=np.nan, sign=0,
                                 circulation=np.nan))
            if field_of is not None and np.isclose(dg, field_of[0]) and k == field_of[1]:
                extra = dict(field=pd.DataFrame(dict(x=x, y=y, ux=ux, uy=uy)), vortices=pd.DataFrame(found))
    return rows, sizes, area, extra
