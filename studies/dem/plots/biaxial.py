"""Figures of the biaxial study (studies/biaxial_study.py) from its CSV files only.

  biaxial-curves.png        mobilised friction (s1-s3)/(s1+s3) and volumetric strain against axial strain,
                            every run, membrane and rigid walls (runs-summary.csv, each run's series.csv)
  biaxial-localisation.png  local shear strain over the last half of the test, seed 1 of each set-up
                            (each run's local-strain.csv)
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

COLOURS = dict(membrane='tab:blue', walls='tab:red')
LABELS = dict(membrane='membrane (BoundaryPressure)', walls='rigid side walls')


def curves(out, runs):
    """biaxial-curves.png in `out` of the runs (the rows of runs-summary.csv); returns its path."""
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for _, r in runs.iterrows():
        s = pd.read_csv(os.path.join(out, r['name'], 'series.csv'))
        kw = dict(color=COLOURS[r.setup], lw=1, label=LABELS[r.setup] if r.seed == runs.seed.min() else None)
        ax[0].plot(s.axialStrain, s.mobilisedFriction, **kw)
        ax[1].plot(s.axialStrain, s.volumetricStrain, **kw)
    ax[0].set(xlabel='axial strain', ylabel='(s1 - s3) / (s1 + s3)', title='strength')
    ax[1].set(xlabel='axial strain', ylabel='volumetric strain (< 0: dilation)', title='volume')
    for a in ax:
        a.grid(alpha=0.3)
        a.legend()
    fig.suptitle('2D biaxial test, N = %d, %d seeds per set-up' % (runs.nParticles.iloc[0], runs.seed.nunique()))
    fig.tight_layout()
    path = os.path.join(out, 'biaxial-curves.png')
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def localisation(out, runs):
    """biaxial-localisation.png in `out`: the local-strain.csv of each set-up's first seed; returns its path."""
    first = runs[runs.seed == runs.seed.min()]
    fig, ax = plt.subplots(1, len(first), figsize=(5.5 * len(first), 5.5))
    ax = np.atleast_1d(ax)
    data = {r['name']: pd.read_csv(os.path.join(out, r['name'], 'local-strain.csv')) for _, r in first.iterrows()}
    vmax = np.nanpercentile(np.concatenate([d.localShearStrain.values for d in data.values()]), 98)
    for a, (_, r) in zip(ax, first.iterrows()):
        d = data[r['name']]
        pc = PatchCollection([Circle((x, y), rr) for x, y, rr in zip(d.x, d.y, d.r)], cmap='viridis')
        pc.set_array(np.nan_to_num(d.localShearStrain.values))
        pc.set_clim(0, vmax)
        a.add_collection(pc)
        # the sample, not the few disks that left it (see escapedDisks in the summary)
        (x0, x1), (y0, y1) = np.percentile(d.x, [0.5, 99.5]), np.percentile(d.y, [0.5, 99.5])
        pad = 4 * d.r.max()
        a.set_xlim(x0 - pad, x1 + pad)
        a.set_ylim(y0 - pad, y1 + pad)
        a.set_aspect('equal')
        a.set_xticks([])
        a.set_yticks([])
        a.set_title('%s: localisation %.2f' % (LABELS[r.setup], r.localisation))
    fig.colorbar(pc, ax=list(ax), label='local shear strain, last half of the test')
    path = os.path.join(out, 'biaxial-localisation.png')
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def figures(out):
    """Both figures of the study folder `out` (runs-summary.csv and the runs' folders), written there; their paths."""
    runs = pd.read_csv(os.path.join(out, 'runs-summary.csv'))
    return [curves(out, runs), localisation(out, runs)]
