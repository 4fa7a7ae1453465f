"""The shear comparison's summary as Markdown tables (docs/shear-box.md and, brief, README.md), from summary.csv.

Run:  python3.11 studies/comparison_table.py [--brief] [SUMMARY_CSV]   (default: the committed results)
(--brief: the README's short table, the steady-state window only; without it, the full table of docs/shear-box.md)
One row per (N, inertial number, window): the periodic cell's stress ratio, and each set-up's difference
from the cell in per cent, +- one standard error across the seeds; for the weak box with contacts also
solid fraction, dilatancy, disks lost (each run's largest number at any frame of the whole run, averaged
over the seeds) and the left/right difference of the mean flow per height (RMS over 10 bins, over V), and for the
never re-cut box its disks lost. A group missing from a window broke down before its end (see the window's
comparison.txt). --packings: the packings of the study's own making (summary rows with `packing` set) against the
compacted periodic cell.
"""
import os
import sys

import numpy as np
import pandas as pd

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
DEFAULT = os.path.join(ROOT, 'studies', 'results', 'shear-comparison', 'summary.csv')


def _diff(t, q, setup):
    r = t[(t.quantity == q) & (t.setup == setup)]
    if not len(r):  # runs that stopped before the window's end still count in strainReached
        return 'broke down' if len(t[(t.quantity == 'strainReached') & (t.setup == setup)]) else 'not run'
    r = r.iloc[0]
    if np.isnan(r.diffStderrPercent):  # one run: no error across seeds
        return '%+.1f %%' % r.diffToCellPercent
    return '%+.1f ± %.1f %%' % (r.diffToCellPercent, r.diffStderrPercent)


def _value(t, q, setup, fmt):
    r = t[(t.quantity == q) & (t.setup == setup)]
    if not len(r):
        return '—'
    r = r.iloc[0]
    return fmt % r['mean'] + ('' if np.isnan(r.stderr) or r.quantity == 'maxLost' else ' ± ' + fmt % r.stderr)


def _lost_and_reach(t):
    """The never re-cut box: disks lost in the runs that reached the window's end, and the strain its runs reached."""
    r = t[(t.quantity == 'strainReached') & (t.setup == 'weakContactNoRecut')]
    if not len(r):
        return '—'
    lost = t[(t.quantity == 'maxLost') & (t.setup == 'weakContactNoRecut')]
    return '%s; reached strain %.3g ± %.2g' % (('%.3g' % lost['mean'].iloc[0]) if len(lost) else 'all stopped',
                                               r['mean'].iloc[0], r.stderr.iloc[0])


def _compacted(summary):
    """The rows of the compacted packings (not those of a packing of the study's own making)."""
    return summary[summary.packing.fillna('') == ''] if 'packing' in summary else summary


def _table(head, groups, cells):
    """A Markdown table: the header `head`, then one row of cells(key, frame) per (key, frame) of `groups`."""
    lines = [head, '|' + '|'.join(['---'] * (head.count('|') - 1)) + '|']
    lines += ['| ' + ' | '.join(cells(key, t)) + ' |' for key, t in groups]
    return '\n'.join(lines) + '\n'


def markdown(summary):
    head = ('| N | I | strain window | cell τ/σ | contact: τ/σ | solid fraction | dilatancy | disks lost | left−right / V '
            '| never re-cut: disks lost; strain reached | velocity (paper): τ/σ | walls: τ/σ |')
    return _table(head, _compacted(summary).groupby(['nParticles', 'inertial', 'strainFrom', 'strainTo'], sort=True),
                  lambda k, t: ['%d' % k[0], '%g' % k[1], '%g–%g' % k[2:], _value(t, 'stressRatio', 'periodicCell', '%.3f'),
                                _diff(t, 'stressRatio', 'weakContact'), _diff(t, 'solidFraction', 'weakContact'),
                                _diff(t, 'dilatancy', 'weakContact'), _value(t, 'maxLost', 'weakContact', '%.2g'),
                                _value(t, 'sideMismatchOverV', 'weakContact', '%.3f'), _lost_and_reach(t),
                                _diff(t, 'stressRatio', 'weakVelocity'), _diff(t, 'stressRatio', 'walls')])


def packings(summary):
    """The packings of the study's own making (one run each) against the compacted N = 400 cell (3 seeds)."""
    head = ('| packing | strain window | weak box τ/σ | vs compacted cell | solid fraction vs cell | disks lost | '
            'walls τ/σ vs cell |')
    own = summary[summary.packing.fillna('') != ''] if 'packing' in summary else summary.iloc[:0]
    return _table(head, own.groupby(['packing', 'strainFrom', 'strainTo'], sort=True),
                  lambda k, t: [k[0], '%g–%g' % k[1:], _value(t, 'stressRatio', 'weakContact', '%.3f'),
                                _diff(t, 'stressRatio', 'weakContact'), _diff(t, 'solidFraction', 'weakContact'),
                                _value(t, 'maxLost', 'weakContact', '%.2g'), _diff(t, 'stressRatio', 'walls')])


def brief(summary):
    """The README's short table: the steady-state window (from strain 2) only, contact coupling and the paper's."""
    head = ('| N | I | contact: stress ratio vs cell | solid fraction | dilatancy | disks lost | paper\'s velocity coupling: '
            'stress ratio |')
    steady = _compacted(summary)[_compacted(summary).strainFrom == 2]
    return _table(head, steady.groupby(['nParticles', 'inertial'], sort=True),
                  lambda k, t: ['%d' % k[0], '%g' % k[1], _diff(t, 'stressRatio', 'weakContact'),
                                _diff(t, 'solidFraction', 'weakContact'), _diff(t, 'dilatancy', 'weakContact'),
                                _value(t, 'maxLost', 'weakContact', '%.2g'), _diff(t, 'stressRatio', 'weakVelocity')])


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    make = markdown
    for flag, fn in (('--brief', brief), ('--packings', packings)):
        if flag in argv:
            argv.remove(flag)
            make = fn
    path = argv[0] if argv else DEFAULT
    summary = pd.read_csv(path, comment='#')
    text = make(summary)
    sys.stdout.write(text)
    return text


if __name__ == '__main__':
    main()
