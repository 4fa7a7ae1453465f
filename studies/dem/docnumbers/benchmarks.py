"""docs/benchmarks.md's numbers, each from its dated timing table in studies/benchmarks/ (the file's first line
names its date, commit and machine), and the readers of those tables, which docs/weak-periodic.md's numbers use too.

A timing is printed as its table prints it (a share '0.94%' as '0.94'), so that the docs quote the file; what the
docs compute from a table (a difference, a ratio, a time per step) is computed here.
"""
import re

from . import csv, span, text_file

BENCH = 'studies/benchmarks/'
SPEED_ACCURACY = 'studies/results/speed-accuracy/speed-accuracy.csv'


def tables_of(name):
    """The tables of a benchmark file: each a list of its lines (the header line first), a table ending at a
    comment or a blank line."""
    out, cur = [], []
    for line in text_file(BENCH + name).splitlines():
        if line.strip() and not line.startswith('#'):
            cur.append(line)
        elif cur:
            out.append(cur)
            cur = []
    return out + ([cur] if cur else [])


def _bare(s):
    """'0.94%' -> '0.94', '0.35x' -> '0.35', as the docs print them."""
    return s.rstrip('%x')


# studies/benchmarks/boundary-*.txt (scripts/bench-boundary): the core alone against CGAL's alpha shape

BOUNDARY = 'boundary-2026-12-12.txt'


def boundary():
    """{N: {column: text}} of the boundary benchmark's first table (its own column names)."""
    head, *rows = tables_of(BOUNDARY)[0]
    names = head.split()
    return {int(r.split()[0]): dict(zip(names, r.split())) for r in rows}


def _boundary_table():
    lines = ['| N | mostRight [ms] | CGAL alpha shape [ms] | ratio | mostRight [ns per disk] |', '|---|---|---|---|---|']
    for n, r in sorted(boundary().items()):
        lines.append('| %s | %.3g | %.3g | %.1f | %.0f |' % (format(n, ',').replace(',', ' '), float(r['t_mR[ms]']),
                                                          float(r['t_alpha']), float(r['alph/mR']), float(r['mR[ns/p]'])))
    return '\n'.join(lines) + '\n'


def boundary_slope():
    return re.search(r'log-log slope over all N \(1 = linear\): t_mostRight ([\d.]+)', text_file(BENCH + BOUNDARY)).group(1)


# engine-share-*.txt: the identifier's share of a plain 1000-disk step

ENGINE_SHARE = 'engine-share-2026-12-12.txt'


def engine_share():
    """{engine: {'ms', 'calls', 'share'}} of the engine-share table."""
    return {r.split()[0]: dict(zip(('ms', 'calls', 'share'), r.split()[1:])) for r in tables_of(ENGINE_SHARE)[0][1:]}


# bench_shear_cost.py tables: {(N, set-up): {column: text}}

SETUPS = {'periodicCell': 'cell', 'weakPeriodic (contact)': 'contact', 'weakPeriodic (contact moved)': 'moved',
          'weakPeriodic (velocity)': 'velocity', 'walls': 'walls'}
SHEAR_COST = {'fraction': 'shear-cost-fraction-2026-12-20.txt', 'alone': 'shear-cost-2026-12-20.txt',
              'threads': 'shear-cost-threads-2026-12-20.txt', 'moved': 'shear-cost-moved-2026-12-20.txt',
              'ring': 'shear-cost-2026-12-15.txt'}
_ROW = re.compile(r'\s*(\d+) (\S+(?: \([a-z ]+\))?)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+x)\s+(\S+)\s+(\S+)\s*$')


def shear_cost(tag):
    """{(N, set-up): {'us', 'cpu', 'vs', 'identifier', 'engine'}} of SHEAR_COST[tag], set-ups as in SETUPS' values,
    each value as printed without its '%' or 'x' ('-' where the set-up has no such engine)."""
    out = {}
    for line in tables_of(SHEAR_COST[tag])[0][1:]:
        m = _ROW.match(line)
        out[(int(m.group(1)), SETUPS[m.group(2)])] = dict(zip(('us', 'cpu', 'vs', 'identifier', 'engine'),
                                                               map(_bare, m.group(3, 4, 5, 6, 7))))
    return out


def _sc(tag, n, setup, column):
    return lambda: shear_cost(tag)[(n, setup)][column]


def slower():
    """{(N, set-up): the fraction table's time per step over the alone table's} for the set-ups both have."""
    fr, alone = shear_cost('fraction'), shear_cost('alone')
    return {k: float(fr[k]['us']) / float(alone[k]['us']) for k in alone}


def _over(value, goal):
    """How far a share is over its goal, in points: '0.07'."""
    return lambda: '%.2f' % (float(value()) - goal)


# identify-cold-*.txt (bench_identify_cold.py): {(N, calls): {'us', 'vs', 'faults'}}

COLD = 'identify-cold-2026-12-20.txt'


def cold():
    out, n = {}, None
    for line in text_file(BENCH + COLD).splitlines():
        m = re.match(r'# BoundaryIdentifier.identify\(\) in the weak box, N = (\d+)', line)
        if m:
            n = int(m.group(1))
        elif line.strip() and not line.startswith(('#', 'calls')):
            name, us, vs, faults = re.match(r'(.+?)\s{2,}([\d.]+)\s+([\d.]+)x\s+([\d.]+)$', line).groups()
            out[(n, name)] = dict(us=float(us), vs=float(vs), faults=float(faults))
    return out


def _cold(n, name):
    return lambda: '%.0f' % cold()[(n, name)]['us']


def _cold_diff(n, a, b):
    """What call a costs more than call b, µs."""
    return lambda: '%.0f' % (cold()[(n, a)]['us'] - cold()[(n, b)]['us'])


def identifications(setting):
    """Identifications per unit strain of a speed-accuracy setting."""
    return csv(SPEED_ACCURACY).set_index('setting').loc[setting, 'identificationsPerStrain']


FIXED, ON_DEFORMATION = 'weak-default', 'weak-neighbourFraction0.1'


# bench_scale.py tables: one per thread count, {N: {column: text}}

SCALE = {'scale': 'scale-2026-12-20.txt', 'scaleRing': 'scale-2026-12-15.txt', 'scaleMoved': 'scale-moved-2026-12-20.txt',
         'scaleFraction': 'scale-fraction-2026-12-20.txt', 'scaleThreads': 'scale-fraction-threads-2026-12-20.txt'}
SCALE_COLUMNS = ('N', 'weak', 'cell', 'ratio', 'identifier', 'engine', 'pressure', 'layer', 'identified')


def scale(tag):
    """{threads: {N: {column: text}}} of SCALE[tag] (SCALE_COLUMNS, 'identified' the count of '11/3000' and 'steps'
    its steps); threads as its tables' headers say."""
    heads = re.findall(r'; (\d+) thread\(s\) \(YADE -j\)', text_file(BENCH + SCALE[tag]))
    out = {}
    for threads, table in zip(heads, tables_of(SCALE[tag])):
        rows = {}
        for line in table[1:]:
            r = dict(zip(SCALE_COLUMNS, map(_bare, line.split())))
            if 'identified' in r:
                r['identified'], r['steps'] = r['identified'].split('/')
            rows[int(r['N'])] = r
        out[int(threads)] = rows
    return out


def _s(tag, threads, n, column):
    return lambda: scale(tag)[threads][n][column]


def _listed(values, unit=''):
    """'1.63 %, 0.96 % and 0.34 %'."""
    values = ['%s%s' % (v, unit) for v in values]
    return ', '.join(values[:-1]) + ' and ' + values[-1]


def _s_list(tag, threads, column, sizes=None, unit=' %'):
    return lambda: _listed([r[column] for n, r in sorted(scale(tag)[threads].items()) if sizes is None or n in sizes], unit)


def _scale_table():
    return '```\n' + ''.join('\n'.join(t) + '\n' for t in tables_of(SCALE['scale'])) + '```\n'


def us_of_share(threads, column):
    """An engine's time per step at N = 2000 in the scale table: the step's wall time times the engine's share, µs."""
    r = scale('scale')[threads][2000]
    return float(r['weak']) * float(r[column]) / 100


SMALL, LARGE = (2000, 8000, 18000), 50000

NUMBERS = {
    # the core against CGAL
    'bench.boundarySlope': boundary_slope,
    'bench.engineShareIdentifier': lambda: _bare(engine_share()['BoundaryIdentifier']['share']),
    'bench.engineShareCallUs': lambda: '%.0f' % (1000 * float(engine_share()['BoundaryIdentifier']['ms']) /
                                                 float(engine_share()['BoundaryIdentifier']['calls'])),
    'bench.coreUs1000': lambda: '%.0f' % (1000 * float(boundary()[1000]['t_mR[ms]'])),
    # the shear set-ups against the cell, one thread, a sweep on the other core
    'bench.ring.400.contact.engine': _sc('ring', 400, 'contact', 'engine'),
    'bench.slowerMin': lambda: '%.1f' % min(slower().values()),
    'bench.slowerMax': lambda: '%.1f' % max(slower().values()),
    'bench.identificationsFactor': lambda: '%.0f' % (identifications(FIXED) / identifications(ON_DEFORMATION)),
    'bench.identifierShareFactor': lambda: '%.1f' % (float(shear_cost('fraction')[(400, 'contact')]['identifier']) /
                                                     float(shear_cost('fraction')[(400, 'moved')]['identifier'])),
    # two threads at N = 400
    'bench.threads.400.contact.overBudget': _over(_sc('threads', 400, 'contact', 'engine'), 5),
    'bench.threads.400.moved.overBudget': _over(_sc('threads', 400, 'moved', 'engine'), 5),
    # where an identification's time goes
    'bench.coldFaultsMax': lambda: '%.2f' % max(r['faults'] for r in cold().values()),
    # at scale
    'bench.scale.1.identifierRange': lambda: span([float(r['identifier']) for r in scale('scale')[1].values()], '%.2f'),
    'bench.scale.1.pressureRange': lambda: span([float(r['pressure']) for r in scale('scale')[1].values()], '%.2f'),
    'bench.scale.2.2000.identifierOverGoal': _over(_s('scale', 2, 2000, 'identifier'), 1),
    'bench.scale.2.18000.engineOverGoal': _over(_s('scale', 2, 18000, 'engine'), 1),
    'bench.scaleIdentifierUs': lambda: '%.1f' % ((us_of_share(1, 'identifier') + us_of_share(2, 'identifier')) / 2),
    'bench.scaleEngineUs.1': lambda: '%.0f' % us_of_share(1, 'engine'),
    'bench.scaleEngineUs.2': lambda: '%.0f' % us_of_share(2, 'engine'),
    'bench.scale.1.engine': _s_list('scale', 1, 'engine'),
    'bench.scale.2.engine': _s_list('scale', 2, 'engine'),
    'bench.scaleRatioLarge': lambda: span([float(r['ratio']) for t in scale('scale').values() for n, r in t.items()
                                           if n >= 8000]),
    'bench.scaleMovedEvery': lambda: '%.0f' % (int(scale('scaleMoved')[2][18000]['steps']) /
                                               int(scale('scaleMoved')[2][18000]['identified'])),
    # identifications of a fixed period of 100 steps in the same steps
    'bench.scaleMovedFixedCount': lambda: '%d' % (int(scale('scaleMoved')[2][18000]['steps']) // 100),
    'bench.scaleMoved.2.identifier': _s_list('scaleMoved', 2, 'identifier'),
    'bench.scaleMoved.1.identifier': _s_list('scaleMoved', 1, 'identifier'),
    'bench.scaleFraction.2.identified': _s_list('scaleFraction', 2, 'identified', unit=''),
    'bench.scaleFraction.1.identified': _s_list('scaleFraction', 1, 'identified', unit=''),
    'bench.scaleFraction.2.identifier': _s_list('scaleFraction', 2, 'identifier'),
    'bench.scaleFraction.1.identifier': _s_list('scaleFraction', 1, 'identifier'),
    'bench.scaleFraction.2.engine': _s_list('scaleFraction', 2, 'engine'),
    'bench.scaleFraction.1.engine': _s_list('scaleFraction', 1, 'engine'),
    'bench.scaleFraction.2.18000.engineOverGoal': _over(_s('scaleFraction', 2, 18000, 'engine'), 1),
    'bench.scaleThreads.engine': _s_list('scaleThreads', 2, 'engine', SMALL),
    'bench.scaleThreads.layer': _s_list('scaleThreads', 2, 'layer', SMALL, unit=''),
}
# single values of the shear-cost tables: bench.<table>.<N>.<set-up>.<column>
NUMBERS.update({'bench.%s.%d.%s.%s' % k: _sc(*k) for k in [
    ('fraction', n, s, c) for n in (400, 2000) for s in ('contact', 'moved') for c in ('engine', 'vs', 'identifier')] + [
    ('fraction', n, 'velocity', 'engine') for n in (400, 2000)] + [
    ('fraction', 400, 'cell', 'us'), ('alone', 400, 'contact', 'identifier'), ('alone', 2000, 'contact', 'identifier'),
    ('alone', 2000, 'cell', 'us')] + [
    ('threads', 400, s, c) for s in ('contact', 'moved') for c in ('engine', 'vs', 'identifier')] + [
    ('threads', 400, 'cell', 'us')]})
# identify() calls: bench.cold.<N>.<calls> (µs), and what new positions and the steps add
NUMBERS.update({'bench.cold.%d.%s' % (n, name.replace(' ', '-')): _cold(n, name)
                for n in (400, 2000) for name in ('after steps', 'repeated', 'after a sweep', 'perturbed')})
NUMBERS.update({'bench.cold.%d.newPositions' % n: _cold_diff(n, 'perturbed', 'repeated') for n in (400, 2000)})
NUMBERS.update({'bench.cold.%d.steps' % n: _cold_diff(n, 'after steps', 'perturbed') for n in (400, 2000)})
# single values of the scale tables: bench.<table>.<threads>.<N>.<column>
NUMBERS.update({'bench.%s.%d.%d.%s' % k: _s(*k) for k in [
    ('scale', 1, 2000, 'weak'), ('scale', 1, 2000, 'identifier'), ('scale', 1, 2000, 'engine'), ('scale', 1, 2000, 'layer'),
    ('scale', 1, 2000, 'ratio'), ('scale', 1, 2000, 'cell'), ('scale', 1, LARGE, 'layer'),
    ('scale', 2, 2000, 'weak'), ('scale', 2, 2000, 'identifier'), ('scale', 2, 2000, 'engine'), ('scale', 2, 2000, 'pressure'),
    ('scale', 2, 2000, 'ratio'), ('scale', 2, 18000, 'engine'),
    ('scaleRing', 1, 2000, 'layer'), ('scaleRing', 1, 2000, 'engine'), ('scaleRing', 1, LARGE, 'layer'),
    ('scaleMoved', 2, 2000, 'identified'), ('scaleMoved', 2, 8000, 'identified'), ('scaleMoved', 2, 18000, 'identified'),
    ('scaleMoved', 2, 18000, 'engine'),
    ('scaleThreads', 2, 18000, 'identifier'), ('scaleThreads', 2, LARGE, 'engine'), ('scaleThreads', 2, LARGE, 'identifier'),
    ('scaleThreads', 2, LARGE, 'identified')]})

TABLES = {
    ('docs/benchmarks.md', 'boundary-table'): _boundary_table,
    ('docs/benchmarks.md', 'scale-table'): _scale_table,
}
