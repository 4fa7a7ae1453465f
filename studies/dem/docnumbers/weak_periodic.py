"""docs/weak-periodic.md's numbers: the velocity coupling's stability (studies/results/weak-periodic-stability/), its
width drift (studies/results/width-drift/) and the engine's cost (studies/benchmarks/)."""
import re

from . import csv, span, spaced, text_file
from .benchmarks import shear_cost, tables_of

STABILITY = 'studies/results/weak-periodic-stability/weak-periodic-stability.csv'
DRIFT = 'studies/results/width-drift/'
COST = 'weak-periodic-2026-12-12.txt'


def largest_stable():
    """The largest stable stiffness of each column pair (nPerSide, seed)."""
    t = csv(STABILITY)
    return t[t.stable == 1].groupby(['nPerSide', 'seed']).stiffness.max()


def drift(ps):
    """The width-drift rows of one positionStiffness."""
    t = csv(DRIFT + 'width-drift.csv')
    return t[t.positionStiffness == ps]


def unsettled():
    """What the velocity-only run's log says when its consolidation stops: {'steps', 'stress', 'kinetic', 'needed'}."""
    m = re.search(r'did not settle at 1e\+05 Pa within (\d+) steps: normal stress ([0-9.e+-]+) Pa, kinetic energy '
                  r'([0-9.e+-]+) of p x area x thickness \(needed: within 2 % and below ([0-9.e+-]+)\)',
                  text_file(DRIFT + 'ps0/log.txt'))
    return dict(zip(('steps', 'stress', 'kinetic', 'needed'), m.groups()))


def stopped():
    """(strain, lost, free) of the positionStiffness 0.01 run's outcome: 'stopped at strain X: L of F disks lost'."""
    m = re.match(r'stopped at strain ([0-9.]+): (\d+) of (\d+) disks lost', drift(0.01).outcome.iloc[0])
    return float(m.group(1)), int(m.group(2)), int(m.group(3))


def _width(ps, strain):
    return lambda: '%.2f' % drift(ps).set_index(drift(ps).strain.round(2)).widthChangePercent[strain]


def cost_rows():
    """[(n per side, engine us, ns per disk, PyRunner us, PyRunner/engine)] of the benchmark's first table."""
    return [tuple(r.split()) for r in tables_of(COST)[0][1:]]


def _moved(setup, column):
    return lambda: shear_cost('moved')[(400, setup)][column]


NUMBERS = {
    'wp.stabilityLimits': lambda: span(largest_stable(), '%.2f'),
    'wp.stabilityWorst': lambda: '%.2f' % largest_stable().min(),
    'wp.drift.steps': lambda: spaced(int(unsettled()['steps'])),
    'wp.drift.unsettledStress': lambda: unsettled()['stress'],
    'wp.drift.unsettledKinetic': lambda: unsettled()['kinetic'],
    'wp.drift.settledBelow': lambda: unsettled()['needed'],
    'wp.drift.soft.0.15': _width(0.001, 0.15),
    'wp.drift.soft.0.3': _width(0.001, 0.3),
    'wp.drift.soft.0.45': _width(0.001, 0.45),
    'wp.drift.softStress': lambda: span(drift(0.001)[drift(0.001).strain < 0.5].normalStress / 1e5),
    'wp.drift.softEndStress': lambda: '%.0f' % drift(0.001).normalStress.iloc[-1],
    'wp.drift.stiff': lambda: '%.2f, %.2f and %.2f' % tuple(drift(0.01).widthChangePercent.iloc[:3]),
    'wp.drift.stiffStoppedAt': lambda: '%.3f' % stopped()[0],
    'wp.drift.stiffLost': lambda: '%d' % stopped()[1],
    'wp.drift.stiffFree': lambda: '%d' % stopped()[2],
    'wp.costPerDisk': lambda: span([float(r[2]) for r in cost_rows()], '%.0f'),
    'wp.pyRunnerRatios': lambda: ', '.join(r[4].replace('x', '×') for r in cost_rows()[:-1]) + ' and ' +
                                 cost_rows()[-1][4].replace('x', '×'),
    'wp.moved.contact.engine': _moved('contact', 'engine'),
    'wp.moved.contact.identifier': _moved('contact', 'identifier'),
    'wp.moved.velocity.engine': _moved('velocity', 'engine'),
    'wp.moved.velocity.identifier': _moved('velocity', 'identifier'),
}
