"""README.md's own numbers: the main job's measured time and the comparison's headline facts."""
import glob
import json
import math
import os

from . import ROOT, csv

MAIN_JOB = 'studies/benchmarks/main-job-2026-12-21.txt'
COMPARISON = os.path.join('studies', 'results', 'shear-comparison')


def _main_job(column):
    return lambda: '%.0f' % csv(MAIN_JOB, sep=r'\s+').set_index('stage').loc['total', column]


def _velocity_boxes():
    """params.json of every velocity-coupling box of the comparison (its paper's set-up)."""
    return [json.load(open(f)) for f in sorted(glob.glob(os.path.join(ROOT, COMPARISON, 'N*-I*', 'weakVelocity-s*',
                                                                     'params.json')))]


def _seeds():
    t = csv(os.path.join(COMPARISON, 'summary.csv'))
    runs = set(t[t.packing.isna()].runs)
    if len(runs) != 1:
        raise ValueError('the comparison has %s seeds per set-up, not one number' % sorted(runs))
    return '%d' % runs.pop()


NUMBERS = {
    'readme.mainJobWall': _main_job('wallSeconds'),
    'readme.mainJobCpu': _main_job('cpuSeconds'),
    'readme.comparisonSeeds': _seeds,
    # the strain by which every velocity-coupling box was stopped, rounded up to a tenth
    'readme.velocityStoppedBy': lambda: '%.1f' % (math.ceil(10 * max(p['strainReached'] for p in _velocity_boxes())) / 10),
}


def _tier(name):
    """A tier's wall time [min] in the newest studies/benchmarks/tests-<date>.txt (time_tests.py, from a fresh clone)."""
    def value():
        from .rebuild import newest
        return '%.0f' % (csv(newest('tests-*.txt'), sep=r'\s+').set_index('tier').loc[name, 'wallSeconds'] / 60)
    return value


NUMBERS['readme.fastTierMinutes'] = _tier('fast')
NUMBERS['readme.fullTierMinutes'] = _tier('full')
