"""The shear comparison's summary as a Markdown table (the one the README shows), from summary.csv.

Run:  python3.11 studies/comparison_table.py [SUMMARY_CSV]   (default: the committed results)
One row per (N, inertial number, window): the periodic cell's stress ratio, and each set-up's difference
from the cell in per cent, +- one standard error across the seeds; for the weak box with contacts also
solid fraction, dilatancy, disks lost (each run's largest number at any frame of the whole run, averaged
over the seeds) and the left/right difference of the mean flow per height (RMS over 10 bins, over V). A group missing from a window broke down before its
end (see the window's comparison.txt).
"""
import os
import sys

import numpy as np
import pandas as pd

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
DEFAULT = os.path.join(ROOT, 'studies', 'results', 'shear-comparison', 'summary.csv')


def _diff(t, q, setup):
    r = t[(t.quantity == q) & (t.setup == setup)]
    if not len(r):
        return 'broke down'
    r = r.iloc[0]
    return '%+.1f ± %.1f %%' % (r.diffToCellPercent, r.diffStderrPercent)


def _value(t, q, setup, fmt):
    r = t[(t.quantity == q) & (t.setup == setup)]
    if not len(r):
        return '—'
    r = r.iloc[0]
    return fmt % r['mean'] + ('' if np.isnan(r.stderr) or r.quantity == 'maxLost' else ' ± ' + fmt % r.stderr)


def markdown(summary):
    head = ('| N | I | strain window | cell τ/σ | contact: τ/σ | solid fraction | dilatancy | disks lost | left−right / V '
            '| velocity (paper): τ/σ | walls: τ/σ |')
    lines = [head, '|' + '|'.join(['---'] * (head.count('|') - 1)) + '|']
    for (n, i, lo, hi), t in summary.groupby(['nParticles', 'inertial', 'strainFrom', 'strainTo'], sort=True):
        lines.append('| %d | %g | %g–%g | %s | %s | %s | %s | %s | %s | %s | %s |' % (
            n, i, lo, hi, _value(t, 'stressRatio', 'periodicCell', '%.3f'), _diff(t, 'stressRatio', 'weakContact'),
            _diff(t, 'solidFraction', 'weakContact'), _diff(t, 'dilatancy', 'weakContact'),
            _value(t, 'maxLost', 'weakContact', '%.2g'), _value(t, 'sideMismatchOverV', 'weakContact', '%.3f'),
            _diff(t, 'stressRatio', 'weakVelocity'), _diff(t, 'stressRatio', 'walls')))
    return '\n'.join(lines) + '\n'


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    path = argv[0] if argv else DEFAULT
    text = markdown(pd.read_csv(path, comment='#'))
    sys.stdout.write(text)
    return text


if __name__ == '__main__':
    main()
