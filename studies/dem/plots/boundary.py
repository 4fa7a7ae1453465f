"""A boundary drawn over its disks, from the CSV files of a snapshot (studies/dem/snapshots.py).

  draw(ax, particles, rows, title)   disks in grey, the contour as a line in counter-clockwise order (arrow at the
                                     start; a failed walk drawn open), the four segments coloured, excluded disks
                                     marked with a red x
  figures(out)   boundary-<method>.png for each method of studies/boundary_demo.py's output folder
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
import pandas as pd  # noqa: E402

SEGMENT_COLOURS = {'left': 'tab:blue', 'bottom': 'tab:orange', 'right': 'tab:green', 'top': 'tab:purple'}


def draw(ax, particles, rows, title, closed=True):
    p = particles.set_index('id')
    ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(p.x, p.y, p.r)],
                                      facecolor='0.85', edgecolor='0.6', linewidth=0.3))
    for seg, colour in SEGMENT_COLOURS.items():
        ids = rows[rows.role == seg].sort_values('position').id
        if len(ids):
            q = p.loc[ids]
            ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(q.x, q.y, q.r)],
                                              facecolor=colour, alpha=0.55, edgecolor='none'))
            ax.plot([], [], 's', color=colour, alpha=0.55, label='%s (%d)' % (seg, len(ids)))
    contour = rows[rows.role == 'contour'].sort_values('position').id
    if len(contour):
        # a failed walk is drawn open, as far as it went
        c = p.loc[list(contour) + ([contour.iloc[0]] if closed else [])]
        ax.plot(c.x, c.y, '-', color='k', linewidth=0.8, label='contour (%d)' % len(contour))
        if len(c) > 2:
            ax.annotate('', xy=(c.x.iloc[1], c.y.iloc[1]), xytext=(c.x.iloc[0], c.y.iloc[0]),
                        arrowprops=dict(arrowstyle='->', color='red', lw=1.5))
        ax.plot(c.x.iloc[0], c.y.iloc[0], 'o', color='red', markersize=4, label='start (left-most)')
    ex = rows[rows.role == 'excluded'].id
    if len(ex):
        q = p.loc[ex]
        ax.plot(q.x, q.y, 'x', color='red', markersize=4, label='excluded (%d)' % len(ex))
    ax.set_aspect('equal')
    ax.autoscale_view()
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_title(title)
    ax.legend(loc='upper left', bbox_to_anchor=(1.01, 1), fontsize=8)


def figures(out):
    """boundary-<method>.png of the folder `out` (particles.csv, boundary.csv, summary.csv), written there; their paths."""
    particles = pd.read_csv(os.path.join(out, 'particles.csv'))
    boundary = pd.read_csv(os.path.join(out, 'boundary.csv'))
    summary = pd.read_csv(os.path.join(out, 'summary.csv')).set_index('method')
    written = []
    for method, rows in boundary.groupby('method'):
        fig, ax = plt.subplots(figsize=(8, 6))
        status = summary.loc[method, 'status']
        draw(ax, particles, rows, '%s: status %s' % (method, status), closed=(status == 'ok'))
        fig.tight_layout()
        path = os.path.join(out, 'boundary-%s.png' % method)
        fig.savefig(path, dpi=150)
        plt.close(fig)
        written.append(path)
    return written
