"""docs/shear-box.md's numbers: the shear comparison (studies/results/shear-comparison/: summary.csv, each run's
params.json, series.csv and each folder's runs.csv), the localisation (studies/results/localisation/), the main job's
box (studies/results/shear-box/) and the settled packings (studies/results/packings/).

A difference to the cell is printed as the prose says it, '1.4 ± 0.3 %' (its size, the word above or below is the
page's and a claim test checks its sign); ± is one standard error over the seeds, as in summary.csv.
"""
import glob
import os
import re

import numpy as np

from . import ROOT, csv, json_file, pm, span, spaced

COMPARISON = os.path.join('studies', 'results', 'shear-comparison')
SUMMARY = os.path.join(COMPARISON, 'summary.csv')
LOCALISATION = os.path.join('studies', 'results', 'localisation')
BOX = os.path.join('studies', 'results', 'shear-box')
PACKINGS = os.path.join('studies', 'results', 'packings')


# --- the comparison's summary.csv and run folders (also used by the claim tests)

def summary():
    return csv(SUMMARY)


def row(n, i, quantity, setup='weakContact', window=2, packing=None):
    """The one summary.csv row of (N, I, quantity, set-up, window starting at `window`) of the compacted packings,
    or of `packing` (N and I then ignored)."""
    t = summary()
    sel = (t.quantity == quantity) & (t.setup == setup) & np.isclose(t.strainFrom, window)
    sel &= (t.packing == packing) if packing else (t.packing.isna() & (t.nParticles == n) & np.isclose(t.inertial, i))
    x = t[sel]
    if len(x) != 1:
        raise ValueError('summary.csv has %d rows for %s' % (len(x), (n, i, quantity, setup, window, packing)))
    return x.iloc[0]


def combo(n, i):
    return 'N%d-I%g' % (n, i)


def runs(n, i, setup):
    """{folder name: params.json} of a set-up's runs of one (N, I)."""
    return {os.path.basename(os.path.dirname(f)): json_file(os.path.relpath(f, ROOT)) for f in sorted(
        glob.glob(os.path.join(ROOT, COMPARISON, combo(n, i), setup + '-s*', 'params.json')))}


def run(rel):
    """params.json of one run folder under the comparison ('N1600-I0.001/walls-s2', 'packings/bidisperse-walls')."""
    return json_file(os.path.join(COMPARISON, rel, 'params.json'))


def runs_csv(n, i):
    return csv(os.path.join(COMPARISON, combo(n, i), 'runs.csv'))


def series(rel):
    return csv(os.path.join(COMPARISON, rel, 'series.csv'))


def packing_runs():
    """{folder name: params.json} of the packings' runs (packings/<packing>-<setup>)."""
    return {os.path.basename(os.path.dirname(f)): json_file(os.path.relpath(f, ROOT))
            for f in sorted(glob.glob(os.path.join(ROOT, COMPARISON, 'packings', '*', 'params.json')))}


def diff(n, i, quantity, setup='weakContact', window=2, digits=1):
    """'1.4 ± 0.3 %': the size of a set-up's difference to the cell and its standard error."""
    x = row(n, i, quantity, setup, window)
    return pm(abs(x.diffToCellPercent), x.diffStderrPercent, digits)


def sides(n, i):
    """The left and right sides' mean flow per height, apart, in per cent of V."""
    return '%.1f %%' % (100 * row(n, i, 'sideMismatchOverV')['mean'])


def normal_stress_sd(n, setup):
    """Standard deviation of the records' normal stress over strain 2-10 at I = 1e-2, the seeds' records pooled, in
    per cent of the target."""
    folders = sorted(runs(n, 0.01, setup))
    d = np.concatenate([series('%s/%s' % (combo(n, 0.01), f)).query('strain >= 2 and strain <= 10').normalStress.values
                        for f in folders])
    return 100 * np.std(d / run('%s/%s' % (combo(n, 0.01), folders[0]))['pressure'], ddof=1)


def normal_stress_off(setup, n=None):
    """Per cent by which a set-up's mean normal stress over strain 2-10 at I = 1e-2 is off the target: the largest
    size over N, or N's own, signed."""
    offs = {m: 100 * (row(m, 0.01, 'normalStress', setup)['mean'] / 1e5 - 1) for m in (400, 1600)}
    return offs[n] if n else max(abs(v) for v in offs.values())


def cpu_per_strain(n, i):
    return row(n, i, 'cpuSecondsPerStrain')['mean']


def cpu_seconds(n, i, names):
    return [run('%s/%s' % (combo(n, i), name))['cpuSeconds'] for name in names]


def slow_runs():
    """N = 1600, I = 1e-3's runs.csv split: (the velocity coupling's rows, the others')."""
    t = runs_csv(1600, 0.001)
    velocity = t.name.str.startswith('weakVelocity')
    return t[velocity], t[~velocity]


def degraded_dip():
    """The degraded run of N = 400, I = 1e-3's weak box: (seed, strain, normal stress [Pa]) of its statusReason."""
    bad = [p for p in runs(400, 0.001, 'weakContact').values() if p['status'] != 'ok']
    if len(bad) != 1:
        raise ValueError('%d degraded weak boxes at N = 400, I = 1e-3, not one' % len(bad))
    m = re.match(r'stress at strain ([\d.]+): normal stress ([\d.e+]+) Pa over the last 0.2 of strain',
                 bad[0]['statusReason'])
    return bad[0]['seed'], float(m.group(1)), float(m.group(2))


def velocity_runs(i=0.01):
    return list(runs(400, i, 'weakVelocity').values()) + list(runs(1600, i, 'weakVelocity').values())


def contact_boxes(i=0.01):
    return list(runs(400, i, 'weakContact').values()) + list(runs(1600, i, 'weakContact').values())


def lost_disk():
    """The bidisperse weak box's statusReason: (strain, disks lost, disks)."""
    m = re.match(r'lost at strain ([\d.]+): (\d+) of (\d+) disks', run('packings/bidisperse-weakContact')['statusReason'])
    return float(m.group(1)), int(m.group(2)), int(m.group(3))


def consolidation_steps(at_rest):
    """Consolidation steps of the packings' runs (at rest) or of the compacted N = 400, I = 1e-2 runs."""
    if at_rest:
        return [p['consolidation']['steps'] for p in packing_runs().values()]
    return [json_file(os.path.relpath(f, ROOT))['consolidation']['steps']
            for f in sorted(glob.glob(os.path.join(ROOT, COMPARISON, combo(400, 0.01), '*', 'params.json')))]


def servo_periods(i):
    """The automatic servo periods of every run of I, N = 400 and 1600 (a set)."""
    return {json_file(os.path.relpath(f, ROOT))['effectiveServoPeriod']
            for n in (400, 1600) for f in glob.glob(os.path.join(ROOT, COMPARISON, combo(n, i), '*', 'params.json'))}


def _one(values, fmt='%d'):
    values = set(values)
    if len(values) != 1:
        raise ValueError('not one value: %s' % sorted(values))
    return fmt % values.pop()


def steps_range(values):
    values = list(values)
    return '%s–%s' % (spaced(min(values)), spaced(max(values)))


# --- the localisation

def localisation_summary():
    return csv(os.path.join(LOCALISATION, 'localisation-summary.csv')).set_index(['nParticles', 'inertial', 'setup', 'window'])


def localisation_runs(n, i, setup, window):
    t = csv(os.path.join(LOCALISATION, 'localisation.csv'))
    return t[(t.nParticles == n) & np.isclose(t.inertial, i) & (t.setup == setup) & (t.window == window)].sort_values('seed')


def band(n, i, setup, window):
    return localisation_summary().loc[(n, i, setup, window)]


def uniform_width():
    """A uniform shear's band width, as localisation-summary.csv's header states it."""
    with open(os.path.join(ROOT, LOCALISATION, 'localisation-summary.csv')) as f:
        return re.search(r'a uniform shear has width ([\d.]+)', f.readline()).group(1)


# --- the settled packings

def packing_solid_fraction(name, central):
    """A settled packing's solid fraction as load_packing computes it (over its period times the centres' height
    plus a mean diameter; params.json's compaction), or in the central half of its height (chords)."""
    from .. import measure
    compaction = run('packings/%s-weakContact' % name)['compaction']
    if not central:
        return compaction['solidFraction']
    t = csv(os.path.join(PACKINGS, name + '.csv'))
    y, r = t.y.values, t.r.values
    h = y.max() - y.min()
    return measure.band_solid_fraction(y, r, y.min() + 0.25 * h, y.max() - 0.25 * h, compaction['width'])


def _diffs(specs):
    """{name: diff} for (n, i, quantity, setup, window, digits) specs, named shear.<setup>.<quantity>.N<n>-I<i>.<window>."""
    return {'shear.%s.%s.%s.%s' % (setup, quantity, combo(n, i), '2-10' if window == 2 else '0.2-0.6'):
            (lambda a=(n, i, quantity, setup, window, digits): diff(*a)) for n, i, quantity, setup, window, digits in specs}


NUMBERS = {
    # the servo's automatic period
    'shear.servoPeriod.I0.01': lambda: _one(servo_periods(0.01)),
    'shear.servoPeriod.I0.001': lambda: _one(servo_periods(0.001)),
    # the normal stress over strain 2-10 at I = 1e-2
    'shear.normalStressOff.periodicCell': lambda: '%.2f %%' % normal_stress_off('periodicCell'),
    'shear.normalStressOff.weakContact': lambda: '%.1f %%' % normal_stress_off('weakContact'),
    'shear.normalStressLow.weakContact.N1600': lambda: '%.1f %%' % -normal_stress_off('weakContact', 1600),
    # the main job's box
    'shear.boxVorticesPerFrame': lambda: '%.2f' % csv(os.path.join(BOX, 'series.csv')).nVortices.mean(),
    'shear.boxVortexDiameter': lambda: '%.0f' % csv(os.path.join(BOX, 'series.csv')).vortexDiameter.mean(),
    # cost per unit strain and run times
    'shear.cpuPerStrain.N400-I0.01': lambda: '%.1f' % cpu_per_strain(400, 0.01),
    'shear.cpuRatio.N1600': lambda: '%.1f' % (cpu_per_strain(1600, 0.01) / cpu_per_strain(400, 0.01)),
    'shear.cpuRatioSlow.N400': lambda: '%.1f' % (cpu_per_strain(400, 0.001) / cpu_per_strain(400, 0.01)),
    'shear.cpuRatioSlow.N1600': lambda: '%.1f' % (cpu_per_strain(1600, 0.001) / cpu_per_strain(1600, 0.01)),
    'shear.wallSeconds.N1600-I0.001': lambda: steps_range(slow_runs()[1].seconds),
    'shear.cpuSeconds.N1600-I0.001': lambda: steps_range(cpu_seconds(1600, 0.001, slow_runs()[1].name)),
    'shear.wallSecondsVelocity.N1600-I0.001': lambda: steps_range(slow_runs()[0].seconds),
    'shear.runs.N400-I0.001': lambda: '%d' % len(runs_csv(400, 0.001)),
    'shear.wallSecondsSum.N400-I0.001': lambda: spaced(runs_csv(400, 0.001).seconds.sum()),
    'shear.cpuSecondsSum.N400-I0.001': lambda: spaced(sum(cpu_seconds(400, 0.001, runs_csv(400, 0.001).name))),
    'shear.cpuSecondsWeakSeeds12.N1600-I0.001': lambda: steps_range(cpu_seconds(1600, 0.001, ['weakContact-s1', 'weakContact-s2'])),
    'shear.cpuRatioSlowWithoutSeed3.N1600': lambda: '%.1f' % (np.mean(
        [run('%s/weakContact-s%d' % (combo(1600, 0.001), k))['cpuSecondsPerStrain'] for k in (1, 2)]) / cpu_per_strain(1600, 0.01)),
    # the weak box with contacts
    'shear.contactBoxes.I0.01': lambda: '%d' % len(contact_boxes()),
    'shear.recuts.I0.01': lambda: span((p['nRecuts'] for p in contact_boxes()), '%d'),
    'shear.degradedSeed.N400-I0.001': lambda: '%d' % degraded_dip()[0],
    'shear.degradedDipKPa.N400-I0.001': lambda: '%.1f' % (degraded_dip()[2] / 1e3),
    'shear.degradedDipStrain.N400-I0.001': lambda: '%.2f' % degraded_dip()[1],
    'shear.degradedSteadyKPa.N400-I0.001': lambda: '%.1f' % (series('%s/weakContact-s%d' % (combo(400, 0.001), degraded_dip()[0]))
                                                              .query('strain >= 2 and strain <= 10').normalStress.mean() / 1e3),
    # the box never re-cut, the velocity coupling
    'shear.noRecutBoxes.N400-I0.01': lambda: '%d' % len(runs(400, 0.01, 'weakContactNoRecut')),
    'shear.noRecutStopped.N400-I0.01': lambda: span(p['strainReached'] for p in runs(400, 0.01, 'weakContactNoRecut').values()),
    'shear.noRecutReached.N400-I0.01': lambda: '%.1f ± %.1f' % tuple(row(400, 0.01, 'strainReached', 'weakContactNoRecut')[['mean', 'stderr']]),
    'shear.noRecutReached.N400-I0.001': lambda: '%.2f ± %.2f' % tuple(row(400, 0.001, 'strainReached', 'weakContactNoRecut')[['mean', 'stderr']]),
    'shear.velocityStopped.N1600-I0.001': lambda: span(p['strainReached'] for p in runs(1600, 0.001, 'weakVelocity').values()),
    'shear.velocityLow.I0.01': lambda: '%d–%d' % tuple(round(f(-row(n, 0.01, 'stressRatio', 'weakVelocity', 0.2).diffToCellPercent
                                                              for n in (400, 1600))) for f in (min, max)),
    'shear.velocityStoppedFirst.I0.01': lambda: '%.2f' % min(p['strainReached'] for p in velocity_runs()),
    'shear.velocityStoppedLast.I0.01': lambda: '%.2f' % max(p['strainReached'] for p in velocity_runs()),
    # cost against the cell
    'shear.costToCell.N400': lambda: '%.2f ± %.2f' % (1 + row(400, 0.01, 'cpuSecondsPerStrain').diffToCellPercent / 100,
                                                      row(400, 0.01, 'cpuSecondsPerStrain').diffStderrPercent / 100),
    'shear.costToCell.N1600': lambda: '%.2f ± %.2f' % (1 + row(1600, 0.01, 'cpuSecondsPerStrain').diffToCellPercent / 100,
                                                       row(1600, 0.01, 'cpuSecondsPerStrain').diffStderrPercent / 100),
    # the localisation
    'shear.band.weakContact.N1600-I0.001.1-1.5': lambda: pm(*band(1600, 0.001, 'weakContact', '1-1.5')[['width', 'widthSd']], digits=2, unit=''),
    'shear.bandSeeds.weakContact.N1600-I0.001.1-1.5': lambda: '%.2f, %.2f and %.2f' % tuple(
        sorted(localisation_runs(1600, 0.001, 'weakContact', '1-1.5').width)),
    'shear.bandCentres12.weakContact.N1600-I0.001.1-1.5': lambda: '%.2f and %.2f' % tuple(
        localisation_runs(1600, 0.001, 'weakContact', '1-1.5').centroid[:2]),
    'shear.bandCentre3.weakContact.N1600-I0.001.1-1.5': lambda: '%.2f' % localisation_runs(1600, 0.001, 'weakContact', '1-1.5').centroid.iloc[2],
    'shear.band.periodicCell.N1600-I0.001.1-1.5': lambda: pm(*band(1600, 0.001, 'periodicCell', '1-1.5')[['width', 'widthSd']], digits=2, unit=''),
    'shear.bandUniform': uniform_width,
    'shear.band.walls.N1600-I0.001.1-1.5': lambda: '%.2f' % band(1600, 0.001, 'walls', '1-1.5').width,
    'shear.bandPeak.walls.N1600-I0.001.1-1.5': lambda: '%.1f' % band(1600, 0.001, 'walls', '1-1.5').peakOverMean,
    'shear.band.weakContact.N1600-I0.001.2-10': lambda: pm(*band(1600, 0.001, 'weakContact', '2-10')[['width', 'widthSd']], digits=2, unit=''),
    'shear.band.periodicCell.N1600-I0.001.2-10': lambda: pm(*band(1600, 0.001, 'periodicCell', '2-10')[['width', 'widthSd']], digits=3, unit=''),
    'shear.band.weakContact.N400-I0.001.1-1.5': lambda: pm(*band(400, 0.001, 'weakContact', '1-1.5')[['width', 'widthSd']], digits=2, unit=''),
    'shear.bandCentre.weakContact.N400-I0.001.1-1.5': lambda: pm(*band(400, 0.001, 'weakContact', '1-1.5')[['centroid', 'centroidSd']], digits=2, unit=''),
    # the settled packings
    'shear.packingSolidFraction.gravity-settled': lambda: '%.3f' % packing_solid_fraction('gravity-settled', False),
    'shear.packingSolidFraction.bidisperse': lambda: '%.3f' % packing_solid_fraction('bidisperse', False),
    'shear.packingCentralSolidFraction.gravity-settled': lambda: '%.3f' % packing_solid_fraction('gravity-settled', True),
    'shear.packingCentralSolidFraction.bidisperse': lambda: '%.3f' % packing_solid_fraction('bidisperse', True),
    'shear.packingsCentralSolidFraction': lambda: span((packing_solid_fraction(p, True) for p in ('gravity-settled', 'bidisperse')), '%.2f'),
    'shear.lostDiskStrain.bidisperse': lambda: '%.1f' % lost_disk()[0],
    'shear.lostDiskOf.bidisperse': lambda: '%d' % lost_disk()[2],
    'shear.wallsStopped.bidisperse': lambda: '%.1f' % run('packings/bidisperse-walls')['strainReached'],
    'shear.consolidationSteps.atRest': lambda: steps_range(consolidation_steps(True)),
    'shear.consolidationSteps.N400-I0.01': lambda: steps_range(consolidation_steps(False)),
}
for _setup, _n in (('weakContact', 400), ('weakContact', 1600), ('walls', 400), ('walls', 1600), ('periodicCell', 400), ('periodicCell', 1600)):
    NUMBERS['shear.normalStressSd.%s.N%d' % (_setup, _n)] = lambda s=_setup, n=_n: '%.1f %%' % normal_stress_sd(n, s)
for _n, _i in ((400, 0.01), (1600, 0.01), (400, 0.001), (1600, 0.001)):
    NUMBERS['shear.sides.%s' % combo(_n, _i)] = lambda n=_n, i=_i: sides(n, i)
for _packing in ('gravity-settled', 'bidisperse'):
    for _q in ('stressRatio', 'solidFraction'):
        NUMBERS['shear.packing.%s.%s' % (_packing, _q)] = lambda p=_packing, q=_q: '%.1f %%' % abs(
            row(None, None, q, packing=p).diffToCellPercent)
NUMBERS.update(_diffs([
    (400, 0.01, 'stressRatio', 'weakContact', 2, 1), (1600, 0.01, 'stressRatio', 'weakContact', 2, 1),
    (400, 0.01, 'solidFraction', 'weakContact', 2, 1), (1600, 0.01, 'solidFraction', 'weakContact', 2, 1),
    (1600, 0.01, 'dilatancy', 'weakContact', 2, 1),
    (400, 0.001, 'stressRatio', 'weakContact', 2, 1), (400, 0.001, 'solidFraction', 'weakContact', 2, 1),
    (1600, 0.001, 'stressRatio', 'weakContact', 2, 1), (1600, 0.001, 'solidFraction', 'weakContact', 2, 1),
    (1600, 0.001, 'dilatancy', 'weakContact', 2, 1), (1600, 0.001, 'stressRatio', 'walls', 2, 1),
    (400, 0.01, 'stressRatio', 'weakContactNoRecut', 0.2, 1), (400, 0.001, 'stressRatio', 'weakContactNoRecut', 0.2, 1),
    (400, 0.01, 'stressRatio', 'weakContact', 0.2, 1), (400, 0.001, 'stressRatio', 'weakContact', 0.2, 1),
    (400, 0.01, 'shearRateRatio', 'weakContact', 2, 1), (400, 0.001, 'shearRateRatio', 'weakContact', 2, 1),
    (1600, 0.01, 'shearRateRatio', 'weakContact', 2, 1),
]))
# the dilatancy at N = 400, to the per cent
NUMBERS['shear.weakContact.dilatancy.N400-I0.01.2-10'] = lambda: diff(400, 0.01, 'dilatancy', digits=0)
NUMBERS['shear.weakContact.dilatancy.N400-I0.001.2-10'] = lambda: diff(400, 0.001, 'dilatancy', digits=0)
# the CPU seconds of single runs at N = 1600, I = 1e-3 (those crowded three to the two cores, and the walls' seed 1)
for _name in ('walls-s1', 'walls-s2', 'walls-s3', 'weakContact-s3'):
    NUMBERS['shear.cpuSeconds.N1600-I0.001.%s' % _name] = lambda name=_name: spaced(cpu_seconds(1600, 0.001, [name])[0])
# rigid walls: their stress ratio above the cell's in every (N, I, window), and their central shear rate over strain
# 2-10 in per cent of nominal
COMBOS = [(n, i) for n in (400, 1600) for i in (0.01, 0.001)]
NUMBERS['shear.wallsStressRatioAbove'] = lambda: span((row(n, i, 'stressRatio', 'walls', w).diffToCellPercent
                                                       for n, i in COMBOS for w in (0.2, 2)), '%.0f')
NUMBERS['shear.wallsShearRate'] = lambda: span((100 * row(n, i, 'shearRateRatio', 'walls')['mean'] for n, i in COMBOS), '%.0f')

# the held-out packings' measurement (studies/benchmarks/held_out_packings.py): the committed bidisperse weak box
# against the same run with the driven layers that hold
HELD_OUT = 'studies/benchmarks/held-out-packings-2026-12-24.txt'


def _held(code, column, fmt):
    def value():
        t = csv(HELD_OUT, sep=r'\s+')
        r = t[(t.packing == 'bidisperse') & (t.code == code) & (t.setup == 'weakPeriodic')]
        if len(r) != 1:
            raise ValueError('%s: no single bidisperse weak box of code %r' % (HELD_OUT, code))
        return fmt % r.iloc[0][column]
    return value


NUMBERS['shear.heldOut.bidisperse.this.lost'] = _held('this', 'lost', '%d')
NUMBERS['shear.heldOut.bidisperse.this.stressRatio'] = _held('this', 'tauOverSigma', '%.4f')
NUMBERS['shear.heldOut.bidisperse.committed.stressRatio'] = _held('committed', 'tauOverSigma', '%.4f')
NUMBERS['shear.heldOut.bidisperse.this.joined'] = _held('this', 'joined', '%d')
