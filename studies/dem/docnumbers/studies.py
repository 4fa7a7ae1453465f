"""docs/studies.md's numbers: the boundary study (tolerance x disorder x method), the stability study (the methods in
a running box) and the speed-accuracy study, each from its committed result files."""
import os
import re

from . import csv, pm, span, text_file

BOUNDARY = os.path.join('studies', 'results', 'boundary-study')
STABILITY = os.path.join('studies', 'results', 'boundary-stability')
SPEED = os.path.join('studies', 'results', 'speed-accuracy')
# the cost benchmark of docs/benchmarks.md's table: CPU cost per strain against the cell, the identifier's share
COST_BENCHMARK = os.path.join('studies', 'benchmarks', 'shear-cost-fraction-2026-12-20.txt')
# the settings in the order the page's table lists them (dem.plots.boundary_study.SETTING_ORDER)
SETTINGS = ['mostRight', 'smallestDeviation', 'mostRight+smallestDeviation', 'smallestDeviation+mostRight']
# the weak box's identification settings whose counts the page quotes
IDENTIFICATIONS = ['weak-default', 'weak-moveTrigger0.1', 'weak-moveTrigger0.3', 'weak-neighbourMove0.3',
                   'weak-neighbourMove1', 'weak-neighbourFraction0.1']


# ---------------------------------------------------------------- boundary study

def summary():
    return csv(os.path.join(BOUNDARY, 'boundary-summary.csv'))


def cases():
    """boundary-sweep.csv: one row per scene, tolerance and setting."""
    return csv(os.path.join(BOUNDARY, 'boundary-sweep.csv'))


def ok_by_case():
    """ok (0/1) per (run, tolerance), one column per setting."""
    return cases().pivot_table(index=['run', 'tolInRadii'], columns='setting', values='ok')


def _scenes():
    return '%d' % cases().run.nunique()


def _cases_per_setting():
    per = cases().groupby('setting').size()
    if per.nunique() != 1:
        raise ValueError('the settings have different numbers of cases: %s' % dict(per))
    return '%d' % per.iloc[0]


def boundary_table():
    """The page's table: failure and exact rates of each setting, over every tolerance and over t <= 0.5 r."""
    s = summary()
    lines = ['| setting | failure rate, all | exact, all | failure rate, t ≤ 0.5 r | exact, t ≤ 0.5 r |',
             '|---|---|---|---|---|']
    for setting in SETTINGS:
        g = s[s.setting == setting]
        small = g[g.tolInRadii <= 0.5]
        lines.append('| %s | %.1f %% | %.1f %% | %.1f %% | %.1f %% |' % (
            setting.replace('+', ' + '), 100 * g.failureRate.mean(), 100 * g.exactRate.mean(),
            100 * small.failureRate.mean(), 100 * small.exactRate.mean()))
    return '\n'.join(lines) + '\n'


def _count_ok(sd, mr):
    ok = ok_by_case()
    return lambda: '%d' % ((ok.smallestDeviation == sd) & (ok.mostRight == mr)).sum()


def _most_right_fails(status):
    mr = cases()[cases().setting == 'mostRight']
    return lambda: '%d' % (mr.status == status).sum()


def _most_right_exact(tol):
    s = summary().set_index(['setting', 'tolInRadii'])
    return lambda: '%d' % round(100 * s.loc[('mostRight', tol), 'exactRate'])


def _most_right_exact_small():
    s = summary()
    return '%.1f' % (100 * s[(s.setting == 'mostRight') & (s.tolInRadii <= 0.5)].exactRate.mean())


def _identify_ms():
    return '%.2f' % (1e3 * cases()[cases().setting == 'mostRight'].seconds.median())


# ---------------------------------------------------------------- stability study

def stability():
    return csv(os.path.join(STABILITY, 'stability.csv')).set_index('run')


def recut():
    """The re-cut of mostRight-t0.3 (every run with contacts has the same one): (strain, to the left, to the right)."""
    e = csv(os.path.join(STABILITY, 'mostRight-t0.3', 'events.csv'))
    r = e[e.event == 'recut'].iloc[0]
    m = re.match(r'recut: (\d+) to the left; (\d+) to the right', r.action)
    return r.strain, int(m.group(1)), int(m.group(2))


def velocity_stale_drop():
    """How much identifying every 6400 steps lowers the velocity coupling's stress ratio (second half) against 100."""
    t = stability()
    return 1 - t.loc['velocity-t0.3-p6400', 'meanStressRatio'] / t.loc['velocity-t0.3-p100', 'meanStressRatio']


# ---------------------------------------------------------------- speed-accuracy study

def speed():
    return csv(os.path.join(SPEED, 'speed-accuracy.csv')).set_index('setting')


def speed_runs():
    return csv(os.path.join(SPEED, 'runs.csv'))


def resolved_stderrs():
    """The standard errors of every completed setting but the walls' (stress ratio and dilatancy), in per cent."""
    r = speed()
    done = r[(r.outcome == 'completed') & ~r.index.str.startswith('walls')]
    return done[['stressRatioErrorStderr', 'dilatancyErrorStderr']].values.ravel()


def _error(setting, part):
    return lambda: pm(*speed().loc[setting, [part + 'ErrorPercent', part + 'ErrorStderr']], digits=0)


def _stiff_boxes(failed):
    runs = speed_runs()
    stiff = runs[runs.name.str.startswith('weakVelocity-stiffness0.2-')]
    return lambda: '%d' % ((stiff.status == 'failed').sum() if failed else len(stiff))


def _cost(setting):
    return lambda: '%.1f ± %.1f' % tuple(speed().loc[setting, ['cpuSecondsPerStrain', 'cpuSpread']])


def _walls_off():
    """The walls' stress-ratio and dilatancy errors, smaller first, each to two significant figures: '26–140'."""
    w = speed().loc['walls-N400', ['stressRatioErrorPercent', 'dilatancyErrorPercent']]
    return '–'.join('%d' % float('%.2g' % v) for v in sorted(w))


def cost_benchmark():
    """The cost benchmark's table at N = 400: {set-up: (ratio to the cell, identifier's share in per cent or None)}."""
    out = {}
    for line in text_file(COST_BENCHMARK).splitlines():
        m = re.match(r'\s*400 (.+?)\s{2,}[\d.]+\s+[\d.]+\s+([\d.]+)x\s+([\d.]+%|-)', line)
        if m:
            out[m.group(1)] = (float(m.group(2)), None if m.group(3) == '-' else float(m.group(3)[:-1]))
    return out


NUMBERS = {
    'studies.boundaryScenes': _scenes,
    'studies.boundaryCasesPerSetting': _cases_per_setting,
    'studies.onlySmallestDeviationFails': _count_ok(0, 1),
    'studies.bothFail': _count_ok(0, 0),
    'studies.mostRightSelfCrossing': _most_right_fails('selfCrossing'),
    'studies.mostRightClockwise': _most_right_fails('clockwise'),
    'studies.mostRightExactAt1': _most_right_exact(1.0),
    'studies.mostRightExactAt1.5': _most_right_exact(1.5),
    'studies.mostRightExactSmall': _most_right_exact_small,
    'studies.identifyMs': _identify_ms,
    'studies.stabilityFailuresAt1.5': lambda: '%d' % stability().loc['mostRight-t1.5', 'primaryFailures'],
    'studies.stabilityIdentifications': lambda: '%d' % stability().loc['mostRight-t1.5', 'identifications'],
    'studies.stalestIdentifications': lambda: '%d' % stability().loc['mostRight-t0.3-p6400', 'identifications'],
    'studies.velocityStaleDrop': lambda: '%d' % round(100 * velocity_stale_drop()),
    'studies.recutStrain': lambda: '%.2f' % recut()[0],
    'studies.recutLeft': lambda: '%d' % recut()[1],
    'studies.recutRight': lambda: '%d' % recut()[2],
    'studies.speedStderrs': lambda: span(resolved_stderrs(), '%.0f'),
    'studies.contactDilatancyN400': _error('weak-default', 'dilatancy'),
    'studies.contactDilatancyN200': _error('weak-N200', 'dilatancy'),
    'studies.velocityDilatancy': _error('weakVelocity-stiffness0.05', 'dilatancy'),
    'studies.softVelocityStressRatio': _error('weakVelocity-stiffness0.01', 'stressRatio'),
    'studies.stiffVelocityFailed': _stiff_boxes(True),
    'studies.stiffVelocityBoxes': _stiff_boxes(False),
    'studies.weakCostN400': _cost('weak-default'),
    'studies.cellCostN400': _cost('cell-N400'),
    'studies.benchWeakVsCell': lambda: '%.2f' % cost_benchmark()['weakPeriodic (contact)'][0],
    'studies.benchIdentifierShare': lambda: '%.2f' % cost_benchmark()['weakPeriodic (contact)'][1],
    'studies.wallsOff': _walls_off,
}
NUMBERS.update({'studies.identifications.%s' % s: (lambda s=s: '%.0f' % speed().loc[s, 'identificationsPerStrain'])
                for s in IDENTIFICATIONS})
TABLES = {(os.path.join('docs', 'studies.md'), 'boundary-study-table'): boundary_table}
