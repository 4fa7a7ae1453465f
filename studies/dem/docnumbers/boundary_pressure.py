"""docs/boundary-pressure.md's numbers: BoundaryPressure's cost, the resume divergence, the biaxial study and the
platen designs, each from its committed table.

  COST      studies/benchmarks/boundary-pressure-2026-12-15.txt  (bench_boundary_pressure.py)
  RESUME    studies/benchmarks/resume-divergence-2026-12-15.txt  (resume_divergence.py)
  PLATENS   studies/benchmarks/biaxial-platens-2026-12-21.txt    (bench_biaxial_platens.py)
  BIAXIAL   studies/results/biaxial/                             (biaxial_study.py)

The readers (cost(), resume(), platens(), biaxial_header(), ...) are also what the claim tests read.
"""
import os
import re

from . import csv, span, text_file

COST = 'studies/benchmarks/boundary-pressure-2026-12-15.txt'
RESUME = 'studies/benchmarks/resume-divergence-2026-12-15.txt'
PLATENS = 'studies/benchmarks/biaxial-platens-2026-12-21.txt'
BIAXIAL = os.path.join('studies', 'results', 'biaxial')
SUMMARY = os.path.join(BIAXIAL, 'summary.csv')
RUNS = os.path.join(BIAXIAL, 'runs-summary.csv')


def _search(pattern, text, what):
    m = re.search(pattern, text)
    if not m:
        raise ValueError('%s: no match for %r' % (what, pattern))
    return m


def _seeds(text):
    """'1,2,3' or '1-3' -> '1–3' (consecutive seeds), else the list as given."""
    if '-' in text:
        lo, hi = text.split('-')
        return '%s–%s' % (lo, hi)
    seeds = [int(s) for s in text.split(',')]
    if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 1:
        return '%d–%d' % (seeds[0], seeds[-1])
    return ', '.join(str(s) for s in seeds)


# ---------------------------------------------------------------- the engine's cost
def cost():
    """{engine: (ms, calls, share of the step %, share of a plain step %)} of the benchmark table."""
    rows = {}
    for line in text_file(COST).splitlines():
        m = re.match(r'(\w+)\s+([\d.]+)\s+(\d+)\s+([\d.]+)%\s+([\d.]+)%$', line.strip())
        if m:
            rows[m.group(1)] = (float(m.group(2)), int(m.group(3)), m.group(4), m.group(5))
    return rows


def cost_header(key):
    text = text_file(COST)
    return {'N': lambda: _search(r'N = (\d+) disks', text, COST).group(1),
            'iterPeriod': lambda: _search(r'identifier every (\d+) steps', text, COST).group(1),
            'target': lambda: float(_search(r'BoundaryPressure under ([\d.]+) %', text, COST).group(1))}[key]()


def _share(engine):
    return lambda: '%s %%' % cost()[engine][3]


# ---------------------------------------------------------------- resuming
def resume():
    """(steps after the resume [int], {scene: [largest position difference, m]}) of the resume-divergence table."""
    lines = [l for l in text_file(RESUME).splitlines() if l.strip() and not l.startswith('#')]
    steps = [int(c.lstrip('+')) for c in lines[0].split()[1:]]
    rows = {}
    for l in lines[1:]:
        scene, values = re.split(r'\s{2,}', l.strip(), maxsplit=1)
        rows[scene] = [float(v) for v in values.split()]
        if len(rows[scene]) != len(steps):
            raise ValueError('%s: row %r has %d values for %d columns' % (RESUME, scene, len(rows[scene]), len(steps)))
    return steps, rows


PRESSURE_SCENE = 'BoundaryIdentifier + BoundaryPressure'
PLAIN_SCENE = 'plain YADE, packing falling on a floor'


def _resumed(scene):
    def value():
        steps, rows = resume()
        return '%.2e' % rows[scene][-1]
    return value


# ---------------------------------------------------------------- the platen designs
def platens():
    """The platen-design table: one row per seed and design."""
    return csv(PLATENS, sep=r'\s+')


def platens_header():
    """{'N', 'seeds', 'strain', ...} of the table's first line."""
    head = text_file(PLATENS).splitlines()[0]
    m = _search(r'N = (\d+), seeds ([\d,-]+), axial strain ([\d.]+)', head, PLATENS)
    return {'N': m.group(1), 'seeds': m.group(2), 'strain': float(m.group(3)), 'line': head}


def _platens(design, column, fmt='%.2f', scale=1):
    def value():
        t = platens()
        values = scale * t[t.design == design][column]
        if len(values) == 0:
            raise ValueError('%s: no design %r' % (PLATENS, design))
        return span(values, fmt)
    return value


def _loaded_strain():
    """The window of lateralLWLoaded: from a third of the final axial strain to the end."""
    strain = platens_header()['strain']
    return '%g–%g' % (strain / 3, strain)


# ---------------------------------------------------------------- the biaxial study
def biaxial_header():
    """{'N', 'seeds', 'strain', 'seconds'} of summary.csv's first line."""
    head = text_file(SUMMARY).splitlines()[0]
    m = _search(r'N = (\d+), seeds ([\d,]+), axial strain ([\d.]+); the runs took (\d+) s in all', head, SUMMARY)
    return {'N': m.group(1), 'seeds': m.group(2), 'strain': m.group(3), 'seconds': int(m.group(4))}


def summary():
    return csv(SUMMARY).set_index('setup')


def runs():
    return csv(RUNS)


def _runs_per_setup():
    n = set(summary().nRuns)
    if len(n) != 1:
        raise ValueError('%s: the set-ups have %s runs, not one number' % (SUMMARY, sorted(n)))
    return '%d' % n.pop()


def above_walls(column):
    """How much the membrane's mean exceeds the walls', in per cent of the walls'."""
    s = summary()
    return 100 * (s.loc['membrane', column] / s.loc['walls', column] - 1)


def _escaped():
    r = runs()
    return span(r[r.setup == 'membrane'].escapedDisks, '%d')


NUMBERS = {
    # cost of the engine
    'bp.costN': lambda: cost_header('N'),
    'bp.costIterPeriod': lambda: cost_header('iterPeriod'),
    'bp.pressureShare': _share('BoundaryPressure'),
    'bp.identifierShare': _share('BoundaryIdentifier'),
    # the biaxial study
    'bp.biaxialN': lambda: biaxial_header()['N'],
    'bp.biaxialSeeds': lambda: _seeds(biaxial_header()['seeds']),
    'bp.biaxialStrain': lambda: biaxial_header()['strain'],
    'bp.biaxialSeconds': lambda: '%d' % biaxial_header()['seconds'],
    'bp.biaxialMinutesTwoAtATime': lambda: '%d' % round(biaxial_header()['seconds'] / 2 / 60),
    'bp.biaxialRuns': _runs_per_setup,
    'bp.peakAboveWalls': lambda: '%.1f %%' % above_walls('peakFriction'),
    'bp.residualAboveWalls': lambda: '%.1f %%' % above_walls('residualFriction'),
    'bp.escapedDisks': _escaped,
    # the platen designs
    'bp.platensN': lambda: platens_header()['N'],
    'bp.platensSeeds': lambda: _seeds(platens_header()['seeds']),
    'bp.platensStrain': lambda: '%g' % platens_header()['strain'],
    'bp.drivenEndTouching': _platens('drivenLayers', 'endTouching', '%.0f', 100),
    'bp.drivenAxial': _platens('drivenLayers', 'axialLW'),
    'bp.cornersAxial': _platens('corners', 'axialLW'),
    'bp.gluedLateral': _platens('gluedDisks', 'lateralLWLoaded'),
    'bp.cornersLateral': _platens('corners', 'lateralLWLoaded'),
    'bp.loadedStrain': _loaded_strain,
    # resuming
    'bp.resumeDisks': lambda: _search(r'(\d+) disks', text_file(RESUME), RESUME).group(1),
    'bp.resumeFirstSteps': lambda: '%d' % resume()[0][0],
    'bp.resumeLastSteps': lambda: '%d' % resume()[0][-1],
    'bp.resumePressure': _resumed(PRESSURE_SCENE),
    'bp.resumePlain': _resumed(PLAIN_SCENE),
}
