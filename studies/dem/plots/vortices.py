"""Figures of the vortex study (studies/vortex_study.py) from its CSV files only.

  vortex-sizes.png     distribution of vortex diameters (over the mean diameter d) per inertial number, both
                       set-ups, at the study's reference strain increment
  vortex-scaling.png   vortex size (correlation size, and the census's mean diameter) against the inertial number
                       with the d I^(-1/2) scaling, the census count per area, and the size against the increment
  fig6b-vortices.png   the paper's Fig. 6b redrawn: non-affine displacement of one increment of the weak box at the
                       smallest inertial number, with the vortices found outlined (where fig6b-field.csv exists)
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from dem.plots import save  # noqa: E402

COLOURS = dict(weakContact='tab:blue', periodicCell='tab:gray')
LABELS = dict(weakContact='weak box (contacts)', periodicCell='periodic cell')
REF_DGAMMA = 0.05


def figures(out):
    """The figures of the study folder `out` (census.csv, summary.csv, fig6b-field.csv, fig6b-vortices.csv), written
    there; their paths."""
    census = pd.read_csv(os.path.join(out, 'census.csv'))
    summary = pd.read_csv(os.path.join(out, 'summary.csv'), comment='#')
    inertials = sorted(census.inertial.unique())
    ref = census[np.isclose(census.dgamma, REF_DGAMMA)].dropna(subset=['diameterOverD'])
    paths = []

    fig, axs = plt.subplots(1, len(inertials), figsize=(4.2 * len(inertials), 3.6), sharey=True, squeeze=False)
    bins = np.linspace(0, max(4.0, np.nanpercentile(census.diameterOverD, 99)), 20)
    for ax, i in zip(axs[0], inertials):
        for setup in COLOURS:
            d = ref[(ref.setup == setup) & np.isclose(ref.inertial, i)].diameterOverD
            if len(d):
                ax.hist(d, bins=bins, histtype='step', lw=1.5, color=COLOURS[setup], density=True,
                        label='%s (%d)' % (LABELS[setup], len(d)))
        ax.set(title='I = %g' % i, xlabel='vortex diameter / d')
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axs[0][0].set_ylabel('probability density')
    fig.suptitle('Vortex sizes, strain increment %g' % REF_DGAMMA)
    fig.tight_layout()
    paths.append(os.path.join(out, 'vortex-sizes.png'))
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    fig, axs = plt.subplots(1, 3, figsize=(13, 3.8))
    s = summary[np.isclose(summary.dgamma, REF_DGAMMA)]
    for setup in COLOURS:
        g = s[s.setup == setup].sort_values('inertial')
        if not len(g):
            continue
        axs[0].errorbar(g.inertial, g.correlationSizeOverD, yerr=g.correlationSizeErr.fillna(0), marker='o',
                        color=COLOURS[setup], label=LABELS[setup] + ': correlation size', capsize=3)
        axs[0].plot(g.inertial, g.meanDiameterOverD, 's:', color=COLOURS[setup], label=LABELS[setup] + ': census diameter')
        axs[1].errorbar(g.inertial, g.perAreaTimesD2, marker='o', color=COLOURS[setup], label=LABELS[setup])
        h = summary[(summary.setup == setup) & np.isclose(summary.inertial, min(inertials))].sort_values('dgamma')
        axs[2].errorbar(h.dgamma, h.correlationSizeOverD, yerr=h.correlationSizeErr.fillna(0), marker='o',
                        color=COLOURS[setup], label='%s, I = %g' % (LABELS[setup], min(inertials)), capsize=3)
    g = s[s.setup == 'periodicCell'].sort_values('inertial').dropna(subset=['correlationSizeOverD'])
    if len(g):
        i0, d0 = g.inertial.iloc[-1], g.correlationSizeOverD.iloc[-1]
        ii = np.array(inertials)
        axs[0].plot(ii, d0 * (ii / i0) ** -0.5, 'k--', lw=1, label='∝ I^(-1/2)')
    axs[0].set(xscale='log', yscale='log', xlabel='inertial number I', ylabel='vortex size / d',
               title='size against I (dgamma %g)' % REF_DGAMMA)
    axs[1].set(xscale='log', xlabel='inertial number I', ylabel='vortices per area × d²', title='count per area')
    axs[2].set(xscale='log', xlabel='strain increment dgamma', ylabel='correlation size / d',
               title='dependence on the increment')
    for ax in axs:
        ax.grid(alpha=0.3, which='both')
        ax.legend(fontsize=8)
    fig.tight_layout()
    paths.append(os.path.join(out, 'vortex-scaling.png'))
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    path = fig6b(out)
    if path:
        paths.append(path)
    return paths


def fig6b(out, note=''):
    """fig6b-vortices.png of the folder `out` from its fig6b-field.csv and fig6b-vortices.csv (the paper's Fig. 6b
    redrawn: one increment's non-affine displacement, the census's vortices outlined); its path, or None without
    the field file. `note` ends the title."""
    fpath = os.path.join(out, 'fig6b-field.csv')
    if not os.path.exists(fpath):
        return None
    f = pd.read_csv(fpath)
    vpath = os.path.join(out, 'fig6b-vortices.csv')
    v = pd.read_csv(vpath) if os.path.exists(vpath) and os.path.getsize(vpath) > 1 else pd.DataFrame()
    slope = np.polyfit(f.y, f.ux, 1)
    na = f.ux - np.polyval(slope, f.y)  # non-affine part of the horizontal displacement
    aspect = (f.y.max() - f.y.min()) / max(f.x.max() - f.x.min(), 1e-300)
    fig, ax = plt.subplots(figsize=(11, min(11.0, max(4.5, 9.0 * aspect))))
    sub = slice(None, None, max(1, len(f) // 1500))
    ax.quiver(f.x[sub], f.y[sub], na[sub], (f.uy - f.uy.mean())[sub], color='0.3', width=0.0015)
    for _, r in v.iterrows():
        ax.add_patch(Circle((r.x, r.y), r.diameter / 2, fill=False, lw=1.8,
                            color='tab:red' if r.sign > 0 else 'tab:blue'))
    ax.set_aspect('equal')
    ax.set(xlabel='x [m] (material frame)', ylabel='y [m]',
           title='Fig. 6b redrawn: non-affine displacement over strain %g, vortices outlined '
                 '(red counter-clockwise, blue clockwise)%s' % (REF_DGAMMA, note))
    return save(fig, out, 'fig6b-vortices.png')


SCAN_MARKERS = {1e-2: 'o', 3e-3: 's', 1e-3: '^'}


def scan_figure(out):
    """vortex-scan.png of the vortex size scan's folder `out` (studies/vortex_scan.py) from its scan.csv: the
    correlation size and the census's mean diameter over d against the box width L/d, per set-up and inertial
    number, error bars the standard deviation over seeds (none with one seed), with the box's own size L/d and the
    d I^(-1/2) scale (Kharel & Rognon 2017) drawn for comparison; its path."""
    s = pd.read_csv(os.path.join(out, 'scan.csv'), comment='#')
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.4))
    box = np.geomspace(s.boxOverD.min() / 1.3, s.boxOverD.max() * 1.3, 20)
    for ax, (col, err, what) in zip(axs, [('correlationSizeOverD', 'correlationSizeSd', 'correlation size'),
                                          ('censusDiameterOverD', 'censusDiameterSd', 'census mean diameter')]):
        for (setup, inertial), g in s.groupby(['setup', 'inertial']):
            g = g.sort_values('boxOverD').dropna(subset=[col])
            mk = SCAN_MARKERS.get(min(SCAN_MARKERS, key=lambda i: abs(np.log(i / inertial))), 'o')
            ax.errorbar(g.boxOverD, g[col], yerr=g[err].fillna(0).values, marker=mk, capsize=3,
                        color=COLOURS.get(setup, 'k'), ls='-' if setup == 'weakContact' else 'none',
                        label='%s, I = %g' % (LABELS.get(setup, setup), inertial))
        ax.plot(box, box / 3, 'k:', lw=1, label='L / 3')
        for inertial in sorted(s.inertial.unique()):
            ax.plot(box, np.full_like(box, inertial ** -0.5), color='0.5', ls='--', lw=0.8,
                    label='I^(-1/2) = %.1f (I = %g)' % (inertial ** -0.5, inertial))
        ax.set(xscale='log', yscale='log', xlabel='box width L / d', ylabel='vortex size / d',
               title=what + ' against the box size')
        ticks = sorted(set(np.round(s.boxOverD).astype(int)))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xticks(ticks, ['%d' % t for t in ticks])
        ax.grid(alpha=0.3, which='both')
        ax.legend(fontsize=7)
    return save(fig, out, 'vortex-scan.png')
