"""The docs' generated Markdown tables, each from a study's CSV file (no YADE, no matplotlib). Each function takes
the CSV file's path and returns the block that scripts/reproduce writes between the <!-- marker --> lines of
README.md and docs/*.md; the functions are named after the markers:

  brief_comparison, comparison_table, packing_table   the shear comparison's summary.csv (README.md and
                        docs/shear-box.md; command line: studies/comparison_table.py)
  speed_accuracy_table  the speed-accuracy study's speed-accuracy.csv (docs/studies.md)
  biaxial_table         the biaxial study's summary.csv (docs/boundary-pressure.md; studies/biaxial_study.py --table)
  vortex_table          the vortex study's summary.csv (docs/vortices.md; studies/vortex_study.py --table)
"""
import os

import numpy as np
import pandas as pd

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
COMPARISON_SUMMARY = os.path.join(ROOT, 'studies', 'results', 'shear-comparison', 'summary.csv')
VORTEX_DGAMMA = 0.05  # the strain increment of the vortex table, the one the vortex study's figures show


def _read(summary_csv):
    """A summary.csv; its first lines may be '#' comments (the run's description)."""
    return pd.read_csv(summary_csv, comment='#')


# the shear comparison's summary.csv (studies/shear_comparison.py)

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


def comparison_table(summary_csv):
    """The full table of docs/shear-box.md: one row per (N, inertial number, window) of the compacted packings."""
    summary = _read(summary_csv)
    head = ('| N | I | strain window | cell τ/σ | contact: τ/σ | solid fraction | dilatancy | disks lost | left−right / V '
            '| never re-cut: disks lost; strain reached | velocity (paper): τ/σ | walls: τ/σ |')
    return _table(head, _compacted(summary).groupby(['nParticles', 'inertial', 'strainFrom', 'strainTo'], sort=True),
                  lambda k, t: ['%d' % k[0], '%g' % k[1], '%g–%g' % k[2:], _value(t, 'stressRatio', 'periodicCell', '%.3f'),
                                _diff(t, 'stressRatio', 'weakContact'), _diff(t, 'solidFraction', 'weakContact'),
                                _diff(t, 'dilatancy', 'weakContact'), _value(t, 'maxLost', 'weakContact', '%.2g'),
                                _value(t, 'sideMismatchOverV', 'weakContact', '%.3f'), _lost_and_reach(t),
                                _diff(t, 'stressRatio', 'weakVelocity'), _diff(t, 'stressRatio', 'walls')])


def packing_table(summary_csv):
    """The packings of the study's own making (one run each) against the compacted N = 400 cell (3 seeds)."""
    summary = _read(summary_csv)
    head = ('| packing | strain window | weak box τ/σ | vs compacted cell | solid fraction vs cell | disks lost | '
            'walls τ/σ vs cell |')
    own = summary[summary.packing.fillna('') != ''] if 'packing' in summary else summary.iloc[:0]
    return _table(head, own.groupby(['packing', 'strainFrom', 'strainTo'], sort=True),
                  lambda k, t: [k[0], '%g–%g' % k[1:], _value(t, 'stressRatio', 'weakContact', '%.3f'),
                                _diff(t, 'stressRatio', 'weakContact'), _diff(t, 'solidFraction', 'weakContact'),
                                _value(t, 'maxLost', 'weakContact', '%.2g'), _diff(t, 'stressRatio', 'walls')])


def brief_comparison(summary_csv):
    """The README's short table: the steady-state window (from strain 2) only, contact coupling and the paper's."""
    summary = _read(summary_csv)
    head = ('| N | I | contact: stress ratio vs cell | solid fraction | dilatancy | disks lost | paper\'s velocity coupling: '
            'stress ratio |')
    steady = _compacted(summary)[_compacted(summary).strainFrom == 2]
    return _table(head, steady.groupby(['nParticles', 'inertial'], sort=True),
                  lambda k, t: ['%d' % k[0], '%g' % k[1], _diff(t, 'stressRatio', 'weakContact'),
                                _diff(t, 'solidFraction', 'weakContact'), _diff(t, 'dilatancy', 'weakContact'),
                                _value(t, 'maxLost', 'weakContact', '%.2g'), _diff(t, 'stressRatio', 'weakVelocity')])


# the other studies

def _setting_label(setting):
    """A setting's name in words."""
    fixed = {'weak-default': 'weak box, contacts, N = 400, iterPeriod 100 (default)', 'cell-N800': 'periodic cell, N = 800 (reference)'}
    if setting in fixed:
        return fixed[setting]
    kind, _, knob = setting.partition('-')
    words = {'weak': 'weak box, contacts', 'weakVelocity': 'weak box, velocity coupling (v_x, v_y)', 'cell': 'periodic cell',
             'walls': 'rigid walls'}[kind]
    if knob.startswith('neighbourMove'):
        value = knob[len('neighbourMove'):]
        return '%s, identified when a boundary disk moved %s %s against its contour neighbour (iterPeriod 1000 at most)' % (
            words, value, 'radius' if value == '1' else 'radii')
    if knob.startswith('neighbourFraction'):
        return '%s, identified when %g %% of the boundary disks moved 0.3 radii against their contour neighbour (iterPeriod 1000 at most)' % (
            words, 100 * float(knob[len('neighbourFraction'):]))
    if knob.startswith('moveTrigger'):
        return '%s, identified when a boundary disk moved %s radii (iterPeriod 1000 at most)' % (words, knob[len('moveTrigger'):])
    for key, text in (('iterPeriod', 'iterPeriod '), ('stiffness', 'stiffness '), ('N', 'N = ')):
        if knob.startswith(key):
            return '%s, %s%s' % (words, text, knob[len(key):])
    return words


def speed_accuracy_table(csv_path):
    """The table of docs/studies.md of a speed-accuracy.csv: cost, error and its parts (+- one standard error across
    the seeds), Pareto flag."""
    res = pd.read_csv(csv_path)
    lines = ['| setting | CPU s / strain | identifications / strain | error [%] | stress ratio err. [%] | dilatancy err. [%] | Pareto |',
             '|---|---|---|---|---|---|---|']
    per = res.identificationsPerStrain if 'identificationsPerStrain' in res else pd.Series(np.nan, index=res.index)
    for (_, r), ident in zip(res.iterrows(), per):
        name = _setting_label(r.setting)
        if r.outcome != 'completed':
            lines.append('| %s | – | – | – | unstable (a run blew up) | | |' % name)
            continue
        lines.append('| %s | %.2g ± %.1g | %s | %.3g | %.2g ± %.2g | %.2g ± %.2g | %s |' % (
            name, r.cpuSecondsPerStrain, r.cpuSpread, '–' if np.isnan(ident) else '%.0f' % ident, r.errorPercent, r.stressRatioErrorPercent, r.stressRatioErrorStderr,
            r.dilatancyErrorPercent, r.dilatancyErrorStderr, 'yes' if r.pareto else ''))
    return '\n'.join(lines) + '\n'


def biaxial_table(summary_csv):
    """The summary as the Markdown table docs/boundary-pressure.md shows: mean +- standard error across seeds."""
    t = _read(summary_csv)
    cols = [('peakFriction', 'peak (s1−s3)/(s1+s3)', '%.3f'), ('strainAtPeak', 'axial strain at peak', '%.3f'),
            ('residualFriction', 'residual (last quarter)', '%.3f'),
            ('finalVolumetricStrain', 'final volumetric strain', '%+.4f'),
            ('localisation', 'localisation index', '%.3f'), ('sideStraightness', 'side roughness [d]', '%.2f'),
            ('escapedDisks', 'disks outside the sample', '%.1f')]
    lines = ['| set-up | runs | ' + ' | '.join(c[1] for c in cols) + ' |', '|' + '---|' * (len(cols) + 2)]
    for _, r in t.iterrows():
        cells = [(f + ' ± ' + f.replace('+', '')) % (r[c], r[c + 'Err']) for c, _, f in cols]
        lines.append('| %s | %d | %s |' % (r.setup, r.nRuns, ' | '.join(cells)))
    return '\n'.join(lines) + '\n'


def vortex_table(summary_csv, dgamma=VORTEX_DGAMMA):
    """The docs' table (docs/vortices.md) from a summary.csv, at the strain increment `dgamma`."""
    t = _read(summary_csv)
    t = t[np.isclose(t.dgamma, dgamma)].sort_values(['setup', 'inertial'], ascending=[False, True])
    lines = ['| set-up | I | increments | correlation size / d | census: vortices per 1000 d² | census: mean diameter / d |',
             '|---|---|---|---|---|---|']
    for _, r in t.iterrows():
        size = '%.1f ± %.1f' % (r.correlationSizeOverD, r.correlationSizeErr) if np.isfinite(r.correlationSizeErr) else (
            '%.1f' % r.correlationSizeOverD if np.isfinite(r.correlationSizeOverD) else '—')
        diam = '%.1f' % r.meanDiameterOverD if np.isfinite(r.meanDiameterOverD) else '—'
        lines.append('| %s | %g | %d | %s | %.2f | %s |' % (r.setup, r.inertial, r.increments, size,
                                                         1000 * r.perAreaTimesD2, diam))
    return '\n'.join(lines) + '\n'


def scan_table(scan_csv):
    """The docs' table of the vortex size scan (docs/vortices.md) from its scan.csv: per set-up, N and I, the box
    width L/d, the mean correlation size and census diameter over seeds (± their standard deviation over seeds),
    the size over the box, d I^(-1/2), and the shear rate of the box's middle half over the mean (1: homogeneous)."""
    t = _read(scan_csv).sort_values(['setup', 'inertial', 'nParticles'], ascending=[False, False, True])
    lines = ['| set-up | N | I | L / d | seeds | correlation size / d | size / L | census diameter / d | I^(−1/2) '
             '| middle shear / mean |', '|---|---|---|---|---|---|---|---|---|---|']

    def pm(mean, sd):
        if not np.isfinite(mean):
            return '—'
        return '%.1f ± %.1f' % (mean, sd) if np.isfinite(sd) else '%.1f' % mean
    for _, r in t.iterrows():
        lines.append('| %s | %d | %g | %.0f | %d | %s | %.2f | %s | %.0f | %.2f |' % (
            r.setup, r.nParticles, r.inertial, r.boxOverD, r.seeds, pm(r.correlationSizeOverD, r.correlationSizeSd),
            r.correlationSizeOverD / r.boxOverD, pm(r.censusDiameterOverD, r.censusDiameterSd), r.inertialScaleOverD,
            r.middleShearOverMean))
    return '\n'.join(lines) + '\n'
