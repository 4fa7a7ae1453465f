"""docs/vortices.md's numbers: the vortex study (studies/results/vortex-study/), the size scan
(studies/results/vortex-scan/), the 400-disk box it is compared with (studies/results/shear-box/) and the shear
comparison's localisation (studies/results/localisation/)."""
import glob
import os
import re

import numpy as np

from . import ROOT, csv, json_file, pm, spaced, span, text_file

STUDY = os.path.join('studies', 'results', 'vortex-study')
SCAN = os.path.join('studies', 'results', 'vortex-scan')
SMALL_BOX = os.path.join('studies', 'results', 'shear-box', 'params.json')
LOCALISATION = os.path.join('studies', 'results', 'localisation', 'localisation-summary.csv')
DGAMMA = 0.05  # the increment of the study's table and of the scan
# the localisation the page quotes: the shear comparison's runs at N = 1600 and I = 1e-3
LOCAL_N, LOCAL_I = 1600, 1e-3
# the scan's degraded runs the page names, in its order
DEGRADED = ['weakContact-N4000-I0.01-s2', 'weakContact-N16000-I0.01-s1', 'weakContact-N16000-I0.003-s1',
            'weakContact-N16000-I0.003-s2']


def minus(text):
    """Typographic minus signs, as the page prints negative numbers."""
    return text.replace('-', '−')


def box_over_d(params):
    return params['width0'] / params['meanDiameter']


# the vortex study

def study_params():
    """{run: params.json} of the vortex study's runs."""
    return {os.path.basename(os.path.dirname(f)): json_file(os.path.relpath(f, ROOT))
            for f in sorted(glob.glob(os.path.join(ROOT, STUDY, '*', 'params.json')))}


def study_box_over_d():
    """The study's box width over the mean diameter (one packing for every run)."""
    widths = {round(box_over_d(p), 6) for p in study_params().values()}
    if len(widths) != 1:
        raise ValueError('the vortex study\'s runs have box widths %s, not one' % sorted(widths))
    return widths.pop()


def study_summary():
    return csv(os.path.join(STUDY, 'summary.csv'))


def study_table():
    """summary.csv at the table's increment, indexed by set-up and inertial number."""
    t = study_summary()
    return t[np.isclose(t.dgamma, DGAMMA)].set_index(['setup', 'inertial'])


def study_seconds():
    return csv(os.path.join(STUDY, 'runs.csv')).seconds.sum()


def study_cell_size():
    return study_table().loc['periodicCell'].correlationSizeOverD


def study_prefactor():
    """The cell's correlation size at I = 1e-2 in units of d I^(-1/2)."""
    return study_cell_size()[0.01] * 0.01 ** 0.5


def study_weak_over_cell_per_area():
    t = study_table()
    return t.loc['weakContact'].perAreaTimesD2 / t.loc['periodicCell'].perAreaTimesD2


def study_dgamma_spread():
    """Over the increments, each run's largest distance of its correlation size from its mean, over that mean."""
    return study_summary().groupby(['setup', 'inertial']).correlationSizeOverD.apply(
        lambda s: (s - s.mean()).abs().max() / s.mean())


def study_core_disks(diameter_over_d):
    """The disks in a circle of the given diameter: the weak box's disks per area (its packing) times its area."""
    p = study_params()['weakContact-I0.01-s1']
    per_d2 = p['nParticles'] / (p['width0'] * p['height0']) * p['meanDiameter'] ** 2
    return per_d2 * np.pi * diameter_over_d ** 2 / 4


def localisation(setup, window):
    t = csv(LOCALISATION).set_index(['nParticles', 'inertial', 'setup', 'window'])
    return t.loc[(LOCAL_N, LOCAL_I, setup, window)]


# the size scan

def scan():
    return csv(os.path.join(SCAN, 'scan.csv')).set_index(['setup', 'nParticles', 'inertial'])


def scan_runs():
    return csv(os.path.join(SCAN, 'scan-runs.csv')).set_index('run')


def scan_runs_table():
    return csv(os.path.join(SCAN, 'runs.csv'))


def scan_weak():
    """scan.csv's weak box at I = 1e-2, indexed by N."""
    return scan().loc['weakContact'].xs(0.01, level='inertial')


def scan_cell():
    return scan().loc[('periodicCell', 16000, 0.01)]


def scan_slow():
    return scan().loc[('weakContact', 16000, 0.003)]


def scan_slow_seeds():
    r = scan_runs()
    return r[(r.setup == 'weakContact') & (r.nParticles == 16000) & np.isclose(r.inertial, 3e-3)].set_index('seed').sort_index()


def scan_followed():
    """The size at I = 3e-3 had it followed d I^(-1/2) from the weak box's at I = 1e-2 (N = 16 000)."""
    return scan_weak().correlationSizeOverD[16000] * scan_slow().inertialScaleOverD / scan_weak().inertialScaleOverD[16000]


def scan_profile(seed):
    """The N = 16 000, I = 3e-3 run's velocity profile over the fields' window: vx/V per yOverH."""
    return csv(os.path.join(SCAN, 'weakContact-N16000-I0.003-s%d' % seed, 'scan-profile.csv'))


def scan_bottom(seed):
    low = scan_profile(seed)
    low = low[low.yOverH < 0.8].vxOverV
    return minus('%.2f to %.2f' % (low.min(), low.max()))


def degraded_strain(run):
    return float(re.search(r'at strain ([0-9.]+)', scan_runs().status[run]).group(1))


def lost():
    """(disks lost, disks in the layer) of the run that lost disks."""
    m = re.search(r'([0-9]+) of ([0-9]+) disks lost', scan_runs().status[DEGRADED[-1]])
    return int(m.group(1)), int(m.group(2))


def compactions():
    """[(seconds, steps, solid fraction as logged, run)] of the N = 16 000 runs' compaction (their log.txt)."""
    t = scan_runs_table()
    out = []
    for name in t[t.nParticles == 16000].name:
        m = re.search(r'compacted in ([0-9.]+) s: p = \S+ Pa, solid fraction ([0-9.]+), ([0-9]+) steps',
                      text_file(os.path.join(SCAN, name, 'log.txt')))
        out.append((float(m.group(1)), int(m.group(3)), m.group(2), name))
    return out


def compaction_state(seed):
    """(steps, solid fraction) of the N = 16 000 compaction of a seed: one state for every run of that seed."""
    states = {(steps, phi) for _, steps, phi, name in compactions() if name.endswith('-s%d' % seed)}
    if len(states) != 1:
        raise ValueError('seed %d\'s N = 16 000 runs end their compaction in %s, not one state' % (seed, sorted(states)))
    return states.pop()


def scan_commit():
    commits = {json_file(os.path.join(SCAN, name, 'params.json'))['commit'][:7] for name in scan_runs_table().name}
    if len(commits) != 1:
        raise ValueError('the scan\'s runs ran at %s, not one commit' % sorted(commits))
    return commits.pop()


def spaced_span(values):
    """'2 971–6 877': the smallest and the largest, thousands spaced."""
    values = list(values)
    return '%s–%s' % (spaced(min(values)), spaced(max(values)))


def _listed(values, fmt):
    values = [fmt % v for v in values]
    return ', '.join(values[:-1]) + ' and ' + values[-1]


NUMBERS = {
    'vortices.smallBoxOverD': lambda: '%.0f' % box_over_d(json_file(SMALL_BOX)),
    # the vortex study
    'vortices.studyBoxOverD': lambda: '%.0f' % study_box_over_d(),
    'vortices.studySeconds': lambda: '%.0f' % study_seconds(),
    'vortices.studyHours': lambda: '%.1f' % (study_seconds() / 2 / 3600),  # two runs at a time
    'vortices.studySizeRange': lambda: span(study_table().correlationSizeOverD),
    'vortices.studySizeOverBoxMax': lambda: '%.2f' % (study_table().correlationSizeOverD.max() / study_box_over_d()),
    'vortices.studyCellFall': lambda: '%.0f' % (100 * (1 - study_cell_size()[0.001] / study_cell_size()[0.01])),
    # the growth d I^(-1/2) predicts from the study's largest I to its smallest
    'vortices.studyScaleGrowth': lambda: '%.1f' % (min(study_cell_size().index) / max(study_cell_size().index)) ** -0.5,
    'vortices.studyPrefactor': lambda: '%.1f' % study_prefactor(),
    'vortices.studyWideAt1e-3': lambda: '%.0f' % round(study_prefactor() * 0.001 ** -0.5, -1),
    'vortices.studyPerArea': lambda: span(1000 * study_table().perAreaTimesD2, '%.2f'),
    'vortices.studyWeakDiameter': lambda: span(study_table().loc['weakContact'].meanDiameterOverD),
    'vortices.studyWeakCoreDisks': lambda: span(study_core_disks(study_table().loc['weakContact'].meanDiameterOverD), '%.0f'),
    'vortices.studyCellCores': lambda: span(study_table().loc['periodicCell'].vortices, '%d'),
    'vortices.studyWeakOverCell': lambda: span(study_weak_over_cell_per_area(), '%.0f'),
    'vortices.studyDgammaSpread': lambda: '%.0f' % (100 * study_dgamma_spread().max()),
    # the shear comparison's localisation at N = 1600, I = 1e-3
    'vortices.localSeeds': lambda: '%d' % localisation('weakContact', '1-1.5').runs,
    'vortices.localWeakWidth': lambda: pm(*localisation('weakContact', '1-1.5')[['width', 'widthSd']], digits=2, unit=''),
    'vortices.localCellWidth': lambda: pm(*localisation('periodicCell', '1-1.5')[['width', 'widthSd']], digits=2, unit=''),
    'vortices.localWeakWidthLate': lambda: pm(*localisation('weakContact', '2-10')[['width', 'widthSd']], digits=2, unit=''),
    'vortices.localCellWidthLate': lambda: '%.2f' % localisation('periodicCell', '2-10').width,
    # the size scan
    'vortices.scanBoxes': lambda: _listed(scan_weak().boxOverD[[1000, 4000, 16000]], '%.0f'),
    'vortices.scanScale': lambda: '%.0f' % scan_weak().inertialScaleOverD[16000],
    'vortices.scanSizeOverBox': lambda: _listed((scan_weak().correlationSizeOverD / scan_weak().boxOverD)[[1000, 4000, 16000]], '%.2f'),
    'vortices.scanCellSizeOverBox': lambda: '%.2f' % (scan_cell().correlationSizeOverD / scan_cell().boxOverD),
    'vortices.scanCellBox': lambda: '%.0f' % scan_cell().boxOverD,
    'vortices.scanCellMiddleShear': lambda: '%.2f' % scan_cell().middleShearOverMean,
    'vortices.scanSizeOverScale16k': lambda: '%.0f' % (scan_weak().correlationSizeOverD[16000] / scan_weak().inertialScaleOverD[16000]),
    'vortices.scanWeakCensus': lambda: span(scan_weak().censusDiameterOverD),
    'vortices.scanCellCores': lambda: '%d' % scan_runs().vortices['periodicCell-N16000-I0.01-s1'],
    'vortices.scanCellIncrements': lambda: '%d' % scan_runs().increments['periodicCell-N16000-I0.01-s1'],
    'vortices.scanWeakCores16k': lambda: _listed(scan_runs().vortices[['weakContact-N16000-I0.01-s1', 'weakContact-N16000-I0.01-s2']], '%d'),
    'vortices.scanMiddleShearSmall': lambda: _listed(scan_weak().middleShearOverMean[[1000, 4000]], '%.2f'),
    'vortices.scanMiddleShear16k': lambda: '%.2f' % scan_weak().middleShearOverMean[16000],
    'vortices.scanSize16k': lambda: '%.1f' % scan_weak().correlationSizeOverD[16000],
    'vortices.scanSlowSize': lambda: pm(scan_slow().correlationSizeOverD, scan_slow().correlationSizeSd, unit=' d'),
    'vortices.scanSlowSeedSizes': lambda: _listed(scan_slow_seeds().correlationSizeOverD, '%.1f'),
    'vortices.scanSlowOverBox': lambda: '%.2f' % (scan_slow().correlationSizeOverD / scan_slow().boxOverD),
    'vortices.scanScaleRatio': lambda: '%.1f' % (scan_slow().inertialScaleOverD / scan_weak().inertialScaleOverD[16000]),
    'vortices.scanSlowScale': lambda: '%.0f' % scan_slow().inertialScaleOverD,
    'vortices.scanFollowed': lambda: '%.0f' % scan_followed(),
    'vortices.scanFollowedSds': lambda: '%.1f' % ((scan_followed() - scan_slow().correlationSizeOverD) / scan_slow().correlationSizeSd),
    'vortices.scanSlowBottom1': lambda: scan_bottom(1),
    'vortices.scanSlowBottom2': lambda: scan_bottom(2),
    'vortices.scanSlowMiddleShear': lambda: span(scan_slow_seeds().middleShearOverMean, '%.2f'),
    'vortices.scanSlowSeedFactor': lambda: '%.1f' % (scan_slow_seeds().correlationSizeOverD.max() / scan_slow_seeds().correlationSizeOverD.min()),
    'vortices.scanSlowGrowth': lambda: '%.2f' % (scan_slow().correlationSizeOverD / scan_weak().correlationSizeOverD[16000]),
    'vortices.scanStress': lambda: span(scan_runs().normalStressOverTarget, '%.2f'),
    'vortices.scanDegraded': lambda: '%d' % scan_runs().status.str.startswith('degraded').sum(),
    'vortices.scanDegradedBefore': lambda: '%d' % sum(degraded_strain(r) < 1 for r in DEGRADED),
    'vortices.scanLost': lambda: '%d' % lost()[0],
    'vortices.scanLostOf': lambda: spaced(lost()[1]),
    'vortices.scanSeconds': lambda: spaced(scan_runs_table().seconds.sum()),
    'vortices.scanHours': lambda: '%.1f' % (scan_runs_table().seconds.sum() / 2 / 3600),  # two runs at a time
    'vortices.scan16kSeconds': lambda: spaced_span(scan_runs_table().set_index('nParticles').seconds[16000]),
    'vortices.scanCompaction': lambda: spaced_span([c[0] for c in compactions()]),
    'vortices.scanSeed1Steps': lambda: spaced(compaction_state(1)[0]),
    'vortices.scanSeed1Phi': lambda: compaction_state(1)[1],
    'vortices.scanSeed2Steps': lambda: spaced(compaction_state(2)[0]),
    'vortices.scanSeed2Phi': lambda: compaction_state(2)[1],
    'vortices.scanRuns': lambda: '%d' % len(scan_runs_table()),
    'vortices.scanRunCommit': scan_commit,
    'vortices.scanAnalysisCommit': lambda: json_file(os.path.join(SCAN, 'provenance.json'))['commit'][:7],
}
# each degraded run's strain, as its status gives it
NUMBERS.update({'vortices.scanDegradedAt.%s' % run: (lambda run=run: '%.2f' % degraded_strain(run)) for run in DEGRADED})
