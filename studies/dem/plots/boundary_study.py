"""Figures of the boundary-robustness study (studies/boundary_study.py) from its CSV files only.

  failure-rate.png, accuracy.png   failure rate and exact boundaries against the tolerance, per scene kind and
                                   method setting (boundary-sweep.csv): charts()
  fig3-large-tolerance.png, fig4-dangling.png   the paper's Fig. 3 and 4 reproduced from one run's particles.csv
                                   and contours.csv: paper_figures()
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

SETTING_ORDER = ['mostRight', 'smallestDeviation', 'mostRight+smallestDeviation', 'smallestDeviation+mostRight']
STYLE = dict(zip(SETTING_ORDER, ['o-', 'x-', 's--', '^:']))  # the pairs often coincide with mostRight


def charts(out, table):
    scenes = sorted(table.scene.unique())
    paths = []
    for name, col, label in (('failure-rate.png', 'ok', 'failure rate [-]'), ('accuracy.png', 'exact', 'exact boundaries (ok, none missed or wrong) [-]')):
        fig, axs = plt.subplots(1, len(scenes), figsize=(3.2 * len(scenes), 3.4), sharey=True, squeeze=False)
        for ax, sc in zip(axs[0], scenes):
            sub = table[table.scene == sc]
            for k, setting in enumerate(SETTING_ORDER):
                s = sub[sub.setting == setting].groupby('tolInRadii')[col].mean()
                y = 1 - s if col == 'ok' else s
                ax.plot(s.index, y, STYLE[setting], ms=5, color='C%d' % k, label=setting, lw=(4, 1, 1.5, 1.5)[k],
                        alpha=(0.45, 0.9, 0.9, 0.9)[k], mfc='none')
            ax.set_xscale('log')
            ax.set_title(sc)
            ax.set_xlabel('tolerance / mean radius')
            ax.grid(alpha=0.3)
        axs[0, 0].set_ylabel(label)
        axs[0, -1].legend(fontsize=7, loc='best')
        fig.suptitle('%s against the neighbour tolerance (%d scenes; where lines overlap, the pairs equal mostRight)'
                     % (label.split(' [')[0], table.run.nunique()))
        fig.tight_layout()
        paths.append(os.path.join(out, name))
        fig.savefig(paths[-1], dpi=130)
        plt.close(fig)
    return paths


def draw_case(ax, folder, tol, setting, title, focus=None):
    p = pd.read_csv(os.path.join(folder, 'particles.csv')).set_index('id')
    c = pd.read_csv(os.path.join(folder, 'contours.csv'))
    c = c[np.isclose(c.tolInRadii, tol)]
    ref = c[c.setting == 'referee'].sort_values('position').id.tolist()
    got = c[c.setting == setting].sort_values('position')
    role = got.role.iloc[0] if len(got) else 'contour'
    got = got.id.tolist()
    rmean = p.r.mean()
    ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(p.x, p.y, p.r)], facecolor='0.88',
                                      edgecolor='0.6', linewidth=0.3))
    ax.add_collection(PatchCollection([Circle((x, y), r + 0.5 * tol * rmean) for x, y, r in zip(p.x, p.y, p.r)],
                                      facecolor='none', edgecolor='0.75', linewidth=0.3, linestyle=':'))
    missed, wrong = set(ref) - set(got), set(got) - set(ref)
    for ids, colour, label in ((missed, 'tab:blue', 'missed (%d)'), (wrong, 'tab:red', 'wrong (%d)')):
        if ids:
            q = p.loc[sorted(ids)]
            ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(q.x, q.y, q.r)], facecolor=colour, alpha=0.6))
            ax.plot([], [], 's', color=colour, alpha=0.6, label=label % len(ids))
    q = p.loc[ref + ref[:1]]
    ax.plot(q.x, q.y, '-', color='tab:green', lw=2.2, alpha=0.7, label='referee (%d disks)' % len(set(ref)))
    if got:
        q = p.loc[got + (got[:1] if role == 'contour' else [])]
        ax.plot(q.x, q.y, '-', color='k', lw=0.9, label='%s: %s' % (setting, 'contour' if role == 'contour' else 'failed walk'))
    if focus is not None:
        fx, fy = p.loc[list(focus)].x.mean(), p.loc[list(focus)].y.mean()
        ax.set_xlim(fx - 8 * rmean, fx + 8 * rmean)
        ax.set_ylim(fy - 8 * rmean, fy + 8 * rmean)
    else:
        ax.autoscale_view()
    ax.set_aspect('equal')
    ax.set_title(title, fontsize=9)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(fontsize=7, loc='upper left', bbox_to_anchor=(1.01, 1))


def paper_figures(out, table):
    paths = []
    # Fig. 3: too large a tolerance: the walk reports ok but takes a wrong disk or skips true ones
    bad = table[(table.ok == 1) & (table.wrong + table.missed > 0) & table.setting.isin(['mostRight', 'smallestDeviation'])]
    if (bad.wrong > 0).any():
        bad = bad[bad.wrong > 0]
    bad = bad.sort_values(['tolInRadii', 'wrong', 'missed', 'run'], ascending=[True, False, False, True])
    if len(bad):
        r = bad.iloc[0]  # the smallest tolerance at which a walk goes wrong without noticing
        folder = os.path.join(out, r.run)
        c = pd.read_csv(os.path.join(folder, 'contours.csv'))
        c = c[np.isclose(c.tolInRadii, r.tolInRadii)]
        ref, got = c[c.setting == 'referee'].sort_values('position').id.tolist(), set(c[c.setting == r.setting].id)
        diff = [next(i for i in ref if i not in got)] if set(ref) - got else sorted(got - set(ref))[:1]
        fig, ax = plt.subplots(figsize=(8, 6))
        draw_case(ax, folder, r.tolInRadii, r.setting, 'Fig. 3 reproduced: %s, %s, tolerance %g r: status ok, %d wrong, %d missed'
                  % (r.run, r.setting, r.tolInRadii, r.wrong, r.missed), focus=diff)
        fig.tight_layout()
        paths.append(os.path.join(out, 'fig3-large-tolerance.png'))
        fig.savefig(paths[-1], dpi=130)
        plt.close(fig)
    # Fig. 4: dangling groups: a walk that fails on them, or the pair that recovers
    dang = table[(table.scene == 'dangling') & (table.ok == 0)]
    if len(dang):
        r = dang.sort_values('tolInRadii').iloc[0]
        folder = os.path.join(out, r.run)
        fig, axs = plt.subplots(1, 2, figsize=(14, 6))
        draw_case(axs[0], folder, r.tolInRadii, r.setting, 'Fig. 4 reproduced: %s, %s, tolerance %g r: %s'
                  % (r.run, r.setting, r.tolInRadii, r.status))
        pair = 'mostRight+smallestDeviation' if r.setting.startswith('smallest') else 'smallestDeviation+mostRight'
        pr = table[(table.run == r.run) & (table.tolInRadii == r.tolInRadii) & (table.setting == pair)].iloc[0]
        draw_case(axs[1], folder, r.tolInRadii, pair, 'same scene, %s: %s (used %s)' % (pair, pr.status, pr.usedMethod))
        fig.tight_layout()
        paths.append(os.path.join(out, 'fig4-dangling.png'))
        fig.savefig(paths[-1], dpi=120)
        plt.close(fig)
    return paths


def figures(out):
    """All four figures of the study folder `out` (boundary-sweep.csv and the runs' folders), written there; their
    paths (the paper's figures only where the sweep has such a case)."""
    table = pd.read_csv(os.path.join(out, 'boundary-sweep.csv'))
    return charts(out, table) + paper_figures(out, table)
