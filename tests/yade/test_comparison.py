"""The comparison's run-folder readers: a folder that keeps only the averaged velocity profiles gives the
window values of the per-frame files (no YADE needed)."""
import json
import math
import os
import re
import shutil

import numpy as np
import pandas as pd
import pytest

from dem import comparison


def _run(folder, setup, rng, frames=400, strain=1.0):
    """A weak-box-like run folder with per-frame profile.csv and sides.csv at strains off the averaging grid."""
    os.makedirs(folder)
    g = np.sort(rng.uniform(0, strain, frames))
    g[-1] = strain  # a frame at the run's end
    series = pd.DataFrame(dict(strain=g, stressRatio=0.3 + 0.01 * rng.standard_normal(frames), normalStress=1e5,
                               dilatancy=0.01, solidFraction=0.8, nLost=0, mismatchOverV=0.1, sideDifferenceOverV=0.0))
    series.to_csv(os.path.join(folder, 'series.csv'), index=False)
    y = (np.arange(10) + 0.5) / 10
    prof = pd.DataFrame([dict(iter=k, strain=s, bin=b, yOverH=y[b], vxOverV=(2 * y[b] - 1) * (1 + 0.2 * rng.standard_normal()))
                         for k, s in enumerate(g) for b in range(10)])
    prof.loc[rng.uniform(size=len(prof)) < 0.05, 'vxOverV'] = np.nan  # empty bins in some frames
    prof.to_csv(os.path.join(folder, 'profile.csv'), index=False)
    sides = pd.DataFrame([dict(iter=k, strain=s, bin=b, yOverH=y[b], vLeftOverV=rng.standard_normal(),
                               vRightOverV=rng.standard_normal(), nLeft=3, nRight=3) for k, s in enumerate(g) for b in range(10)])
    sides.loc[rng.uniform(size=len(sides)) < 0.05, 'vLeftOverV'] = np.nan
    sides.to_csv(os.path.join(folder, 'sides.csv'), index=False)
    json.dump(dict(setup=setup, variant=setup, nParticles=400, cpuSecondsPerStrain=1.0), open(os.path.join(folder, 'params.json'), 'w'))
    return folder


def test_averaged_profiles_give_the_per_frame_window_values(tmp_path):
    rng = np.random.default_rng(3)
    full = [_run(str(tmp_path / 'full' / name), setup, rng) for name, setup in
            (('cell-1', 'periodicCell'), ('cell-2', 'periodicCell'), ('weak-1', 'weakContact'), ('weak-2', 'weakContact'))]
    bare = []
    for run in full:
        assert sorted(os.path.basename(p) for p in comparison.keep_means(run)) == ['profile-means.csv', 'sides-means.csv']
        assert comparison.keep_means(run) == []  # up to date: not rewritten
        copy = run.replace(os.sep + 'full' + os.sep, os.sep + 'bare' + os.sep)
        shutil.copytree(run, copy)
        os.remove(os.path.join(copy, 'profile.csv'))
        os.remove(os.path.join(copy, 'sides.csv'))
        bare.append(copy)
    for lo, hi in ((0.2, 0.6), (0.3, 0.9)):  # the last frame lies beyond these windows' ends
        a = comparison.compare(full, lo, hi)[0].set_index(['quantity', 'setup'])
        b = comparison.compare(bare, lo, hi)[0].set_index(['quantity', 'setup'])
        for q in ('shearRateRatio', 'sideMismatchOverV', 'stressRatio'):
            for s in (('periodicCell', 'weakContact') if q != 'sideMismatchOverV' else ('weakContact',)):
                assert b.loc[(q, s), 'mean'] == pytest.approx(a.loc[(q, s), 'mean'], rel=1e-6), (q, s, lo, hi)
                assert np.isfinite(a.loc[(q, s), 'mean'])
    with pytest.raises(ValueError, match='averaged over strain intervals'):
        comparison.compare(bare, 0.25, 0.6)  # off the averaging grid: refused, not approximated


def test_a_run_without_profile_is_named_and_its_shear_rate_not_counted(tmp_path):
    rng = np.random.default_rng(4)
    runs = [_run(str(tmp_path / name), setup, rng) for name, setup in (('cell-1', 'periodicCell'), ('weak-1', 'weakContact'))]
    os.remove(os.path.join(runs[1], 'profile.csv'))
    table, info, _ = comparison.compare(runs, 0.2, 0.6)
    t = table.set_index(['quantity', 'setup'])
    assert ('shearRateRatio', 'weakContact') not in t.index and np.isfinite(t.loc[('shearRateRatio', 'periodicCell'), 'mean'])
    text = comparison.text_table(table, info, 0.2, 0.6)
    assert 'no velocity profile' in text and 'weak-1' in text


def test_the_shear_comparisons_prose_quotes_its_results():
    """Every number of the comparison's 'What this says' bullets in docs/shear-box.md (but the localisation's, which
    test_localisation checks) against summary.csv and the runs' params.json: ± is one standard error over seeds."""
    import glob
    from conftest import ROOT, doc_section
    base = os.path.join(ROOT, 'studies', 'results', 'shear-comparison')
    t = pd.read_csv(os.path.join(base, 'summary.csv'), comment='#')
    t = t[t.packing.isna()]
    text = doc_section(os.path.join('docs', 'shear-box.md'), 'What this says:', '**Packings of one')
    text = text.split('**Where the shear concentrates**')[0] + text.split('**Cost.**')[1]
    readme = ' '.join(open(os.path.join(ROOT, 'README.md')).read().split())
    assert (t.runs == 3).all() and 'with 3 seeds per set-up, every run consolidated' in readme

    def row(n, i, quantity, setup='weakContact', window=2):
        x = t[(t.nParticles == n) & (t.inertial == i) & (t.quantity == quantity) & (t.setup == setup) & (t.strainFrom == window)]
        assert len(x) == 1, (n, i, quantity, setup, window)
        return x.iloc[0]

    def diff(n, i, quantity, setup='weakContact', window=2, digits=1):
        x = row(n, i, quantity, setup, window)
        return '%.*f ± %.*f %%' % (digits, abs(x.diffToCellPercent), digits, x.diffStderrPercent)

    def runs(n, i, setup):
        return [json.load(open(f)) for f in sorted(glob.glob(os.path.join(base, 'N%d-I%g' % (n, i), setup + '-s*', 'params.json')))]

    def span(values):
        values = list(values)
        return '%.1f–%.1f' % (min(values), max(values))

    def sides(n, i):  # the left and right sides' mean flow per height, apart
        return '%.1f %%' % (100 * row(n, i, 'sideMismatchOverV')['mean'])

    assert 'within %s (N = 400) and %s (N = 1600) of the cell\'s stress ratio' % (
        diff(400, 0.01, 'stressRatio'), diff(1600, 0.01, 'stressRatio')) in text
    assert 'within %s and %s of its solid fraction' % (diff(400, 0.01, 'solidFraction'), diff(1600, 0.01, 'solidFraction')) in text
    assert 'at N = 1600 within %s of its dilatancy' % diff(1600, 0.01, 'dilatancy') in text
    box = runs(400, 0.01, 'weakContact') + runs(1600, 0.01, 'weakContact')
    assert 'No disk is lost in any of its %d boxes' % len(box) in text and all(p['status'] == 'ok' for p in box)
    for n in (400, 1600):
        assert row(n, 0.01, 'nLost')['mean'] == 0 and row(n, 0.01, 'failedIdentifications')['mean'] == 0
    assert 'is %s (N = 400) and %s (N = 1600) of V apart' % (sides(400, 0.01), sides(1600, 0.01)) in text
    recuts = [p['nRecuts'] for p in box]
    assert 're-cut %d–%d times' % (min(recuts), max(recuts)) in text
    assert 'it is within %s of the cell\'s stress ratio and %s of its solid fraction' % (
        diff(400, 0.001, 'stressRatio'), diff(400, 0.001, 'solidFraction')) in text
    assert 'the sides %s of V apart; its dilatancy' % sides(400, 0.001) in text
    assert 'its dilatancy is %s above the cell\'s' % diff(400, 0.001, 'dilatancy', digits=0) in text
    for n, i in ((400, 0.01), (1600, 0.01)):  # 'no run is degraded'
        assert row(n, i, 'degraded')['mean'] == 0
    slow = {p['seed']: p for p in runs(400, 0.001, 'weakContact')}
    assert sorted(s for s, p in slow.items() if p['status'] != 'ok') == [3] and slow[3]['status'] == 'degraded'
    m = re.match(r'stress at strain ([\d.]+): normal stress ([\d.e+]+) Pa over the last 0.2 of strain, more than 20 % off '
                 r'the target 1e\+05 Pa$', slow[3]['statusReason'])
    series = pd.read_csv(os.path.join(base, 'N400-I0.001', 'weakContact-s3', 'series.csv'), comment='#')
    steady = series[(series.strain >= 2) & (series.strain <= 10)].normalStress.mean()
    assert 'One of its runs (seed 3) is flagged degraded' in text
    assert 'its normal stress averaged %.1f kPa over the 0.2 of strain before strain %.2f, more than 20 %% below the ' \
           'target, and came back; its mean over strain 2–10 is %.1f kPa' % (
               float(m.group(2)) / 1e3, float(m.group(1)), steady / 1e3) in text
    assert float(m.group(2)) < 0.8e5 and abs(steady / 1e5 - 1) < 0.05  # below the target then; near it over the window
    after = series[(series.strain > float(m.group(1))) & (series.strain <= float(m.group(1)) + 0.3)].normalStress.mean()
    assert after > 0.95e5  # 'came back': in the 0.3 of strain that follow
    assert row(400, 0.001, 'dilatancy').diffToCellPercent > 0 and row(400, 0.01, 'dilatancy').diffToCellPercent > 0  # above
    assert 'the re-cut box is within %s of the cell\'s stress ratio, %s of its solid fraction and %s of its dilatancy' % (
        diff(1600, 0.001, 'stressRatio'), diff(1600, 0.001, 'solidFraction'), diff(1600, 0.001, 'dilatancy')) in text
    assert 'the sides %s of V apart; the walls' % sides(1600, 0.001) in text
    assert 'the walls are %s above' % diff(1600, 0.001, 'stressRatio', 'walls') in text
    assert row(1600, 0.001, 'stressRatio', 'walls').diffToCellPercent > 0
    assert 'broke down by strain %s' % span(p['strainReached'] for p in runs(1600, 0.001, 'weakVelocity')) in text
    # the box never re-cut
    never = runs(400, 0.01, 'weakContactNoRecut')
    reached = row(400, 0.01, 'strainReached', 'weakContactNoRecut')
    assert 'each of its %d boxes lost more than 1 %% of its disks' % len(never) in text
    assert 'at strain %s (%.1f ± %.1f)' % (span(p['strainReached'] for p in never), reached['mean'], reached.stderr) in text
    reached = row(400, 0.001, 'strainReached', 'weakContactNoRecut')
    assert 'at I = 1e-3 at %.2f ± %.2f' % (reached['mean'], reached.stderr) in text
    r2, n2, r3, n3 = (row(400, i, 'stressRatio', setup, 0.2) for i in (0.01, 0.001)
                      for setup in ('weakContact', 'weakContactNoRecut'))
    assert n2.diffToCellPercent < 0 and n3.diffToCellPercent < 0 and r2.diffToCellPercent > 0 and r3.diffToCellPercent < 0
    assert "Over strain 0.2–0.6 its stress ratio is %s below the cell's at I = 1e-2 and %s below at 1e-3, where the " \
           "re-cut box's is %s above and %s below" % tuple(diff(400, i, 'stressRatio', setup, 0.2) for setup, i in (
               ('weakContactNoRecut', 0.01), ('weakContactNoRecut', 0.001), ('weakContact', 0.01), ('weakContact', 0.001))) in text
    assert 'At N = 400 the shear rate at the centre (`shearRateRatio`) is higher than in the cell by about as much, ' \
           '%s at I = 1e-2 and %s at 1e-3' % (diff(400, 0.01, 'shearRateRatio'), diff(400, 0.001, 'shearRateRatio')) in text
    assert 'At N = 1600 (I = 1e-2) it is %s higher' % diff(1600, 0.01, 'shearRateRatio') in text
    assert all(row(n, i, 'shearRateRatio').diffToCellPercent > 0 for n, i in ((400, 0.01), (400, 0.001), (1600, 0.01)))
    # 'by about as much' as the dilatancy: within twice the standard errors
    for i in (0.01, 0.001):
        a, b = row(400, i, 'shearRateRatio'), row(400, i, 'dilatancy')
        assert abs(a.diffToCellPercent - b.diffToCellPercent) < 2 * (a.diffStderrPercent + b.diffStderrPercent)
    # where it falls short
    assert 'The dilatancy at N = 400 is %s above' % diff(400, 0.01, 'dilatancy', digits=0) in text
    assert 'the excess falls to %s' % diff(1600, 0.01, 'dilatancy') in text
    # the cost, per unit strain against the cell
    cost = [row(n, 0.01, 'cpuSecondsPerStrain') for n in (400, 1600)]
    assert 'the weak box costs %.2f ± %.2f × the cell at N = 400 and %.2f ± %.2f × at N = 1600' % (
        1 + cost[0].diffToCellPercent / 100, cost[0].diffStderrPercent / 100,
        1 + cost[1].diffToCellPercent / 100, cost[1].diffStderrPercent / 100) in text
    # the velocity coupling
    low = [-row(n, 0.01, 'stressRatio', 'weakVelocity', 0.2).diffToCellPercent for n in (400, 1600)]
    assert 'At I = 1e-2 its stress ratio is %d–%d %% low in the transient (strain 0.2–0.6)' % (round(min(low)), round(max(low))) in text
    velocity = runs(400, 0.01, 'weakVelocity') + runs(1600, 0.01, 'weakVelocity')
    assert all(p['status'] == 'failed' for p in velocity)
    reached = [p['strainReached'] for p in velocity]
    assert 'stopped between strain %.2f and %.2f' % (min(reached), max(reached)) in text
    every = [p for f in sorted(glob.glob(os.path.join(base, 'N*-I*', 'weakVelocity-s*', 'params.json')))
             for p in [json.load(open(f))]]
    assert len(every) == 12 and all(p['status'] == 'failed' for p in every)
    assert 'every such box lost its disks and was stopped by strain %.1f.' % (
        math.ceil(10 * max(p['strainReached'] for p in every)) / 10) in readme


def test_the_servos_normal_stress_in_the_docs_is_the_comparisons():
    from conftest import ROOT, doc_section
    t = pd.read_csv(os.path.join(ROOT, 'studies', 'results', 'shear-comparison', 'summary.csv'), comment='#')
    t = t[t.packing.isna() & (t.quantity == 'normalStress') & (t.strainFrom == 2) & (t.inertial == 0.01)]
    off = lambda setup: 100 * (t[t.setup == setup]['mean'] / 1e5 - 1)  # per cent of the target, 100 kPa
    text = doc_section(os.path.join('docs', 'shear-box.md'), '- **Normal stress**', '- **weakPeriodic**')
    assert len(off('periodicCell')) == 2 and len(off('weakContact')) == 2  # N = 400 and 1600
    assert 'within %.1f %% of the target in the cell' % max(0.1, off('periodicCell').abs().max()) in text
    box = t[t.setup == 'weakContact'].set_index('nParticles')['mean']
    assert 'within %.1f %% in the weak box with contacts, whose N = 1600 runs hold it %.1f %% low' % (
        off('weakContact').abs().max(), 100 * (1 - box[1600] / 1e5)) in text
    assert box[1600] < 1e5 and off('periodicCell').abs().max() <= 0.1
    base = os.path.join(ROOT, 'studies', 'results', 'shear-comparison')

    def spread(n, setup):  # standard deviation of the records' normal stress over strain 2-10, 3 seeds pooled
        d = pd.concat([pd.read_csv(os.path.join(base, 'N%d-I0.01' % n, '%s-s%d' % (setup, s), 'series.csv'), comment='#')
                       for s in (1, 2, 3)])
        return 100 * (d[(d.strain >= 2) & (d.strain <= 10)].normalStress / 1e5).std()
    assert spread(1600, 'weakContact') > spread(1600, 'periodicCell') and spread(400, 'weakContact') > spread(400, 'periodicCell')
    assert 'is %s of the target at N = 400 and %s at N = 1600 in the weak box and %s and %s between walls, ' \
           'against %s and %s for the cell' % tuple('%.1f %%' % spread(n, setup) for setup in ('weakContact', 'walls', 'periodicCell')
                                                   for n in (400, 1600)) in text


def test_the_packings_prose_quotes_its_results():
    """The paragraph on packings of one's own in docs/shear-box.md against summary.csv and the runs' params.json."""
    import glob
    from conftest import ROOT, doc_section, spaced
    base = os.path.join(ROOT, 'studies', 'results', 'shear-comparison')
    t = pd.read_csv(os.path.join(base, 'summary.csv'), comment='#')
    text = doc_section(os.path.join('docs', 'shear-box.md'), '<!-- /packing-table -->', '![')

    def diff(packing, quantity):
        x = t[(t.packing == packing) & (t.quantity == quantity) & (t.setup == 'weakContact') & (t.strainFrom == 2)]
        assert len(x) == 1
        return abs(x.iloc[0].diffToCellPercent)

    assert "The gravity-settled packing's steady stress ratio is %.1f %% below the compacted cell's and its solid " \
           "fraction %.1f %% below" % (diff('gravity-settled', 'stressRatio'), diff('gravity-settled', 'solidFraction')) in text
    assert "the bidisperse one's %.1f %% above and %.1f %% below" % (diff('bidisperse', 'stressRatio'),
                                                                   diff('bidisperse', 'solidFraction')) in text
    signs = {(p, q): t[(t.packing == p) & (t.quantity == q) & (t.setup == 'weakContact') & (t.strainFrom == 2)].iloc[0].diffToCellPercent
             for p in ('gravity-settled', 'bidisperse') for q in ('stressRatio', 'solidFraction')}
    assert [k for k, v in signs.items() if v > 0] == [('bidisperse', 'stressRatio')]  # above; the other three below
    params = {os.path.basename(os.path.dirname(f)): json.load(open(f)) for f in glob.glob(os.path.join(base, 'packings', '*', 'params.json'))}
    walls = params['bidisperse-walls']
    assert walls['status'] == 'failed' and 'by strain %.1f and was stopped' % walls['strainReached'] in text
    lossy = params['bidisperse-weakContact']  # one disk lost: flagged degraded, and said so
    assert lossy['status'] == 'degraded' and lossy['strainReached'] >= 10 and lossy['statusReason'].startswith('lost at strain 5.5: 1 of 340')
    assert 'the bidisperse one lost one of its 340 disks at strain 5.5 and is flagged degraded' in text
    assert all(p['status'] == 'ok' and p['strainReached'] >= 10 for name, p in params.items() if name not in ('bidisperse-walls', 'bidisperse-weakContact'))

    def span(steps):
        return '%s–%s' % (spaced(min(steps)), spaced(max(steps)))
    compacted = [json.load(open(f))['consolidation']['steps'] for f in glob.glob(os.path.join(base, 'N400-I0.01', '*', 'params.json'))]
    assert 'Consolidation took %s steps for these packings at rest, against %s for the compacted ones' % (
        span([p['consolidation']['steps'] for p in params.values()]), span(compacted)) in text


def test_the_shear_comparisons_costs_and_run_times_are_its_files():
    """docs/shear-box.md's CPU time per unit strain and run times of the comparison against summary.csv, the runs'
    params.json and runs.csv."""
    from conftest import ROOT, doc_section, spaced
    base = os.path.join(ROOT, 'studies', 'results', 'shear-comparison')
    text = doc_section(os.path.join('docs', 'shear-box.md'), 'A weak box of N = 400 at I = 1e-2', 'The table is generated')
    t = pd.read_csv(os.path.join(base, 'summary.csv'), comment='#')
    cpu = {(n, i): t[t.packing.isna() & (t.quantity == 'cpuSecondsPerStrain') & (t.setup == 'weakContact') & (t.strainFrom == 2)
                     & (t.nParticles == n) & (t.inertial == i)].iloc[0]['mean'] for n in (400, 1600) for i in (0.01, 0.001)}
    assert 'takes %.1f CPU s per unit strain, one of N = 1600 %.1f times as much' % (
        cpu[(400, 0.01)], cpu[(1600, 0.01)] / cpu[(400, 0.01)]) in text
    assert '%.1f (N = 400) and %.1f (N = 1600) times the CPU time per unit strain' % (
        cpu[(400, 0.001)] / cpu[(400, 0.01)], cpu[(1600, 0.001)] / cpu[(1600, 0.01)]) in text
    for n in (400, 1600):
        steps = [json.load(open(os.path.join(base, 'N%d-I%g' % (n, i), 'weakContact-s1', 'params.json')))['steps'] for i in (0.01, 0.001)]
        assert round(steps[1] / steps[0]) == 10 and 'ten times as many steps' in text
    runs = pd.read_csv(os.path.join(base, 'N1600-I0.001', 'runs.csv'))
    assert (runs.groupby(runs.name.str.split('-').str[0]).size() == 3).all() and len(runs) == 12  # 4 set-ups, 3 seeds
    velocity = runs[runs.name.str.startswith('weakVelocity')]
    others = runs[~runs.name.str.startswith('weakVelocity')]
    assert (velocity.status == 'failed').all() and (others.status == 'done').all()
    def cpu_seconds(combo, names):
        return [json.load(open(os.path.join(base, combo, name, 'params.json')))['cpuSeconds'] for name in names]
    cpu = cpu_seconds('N1600-I0.001', others.name)
    assert 'a run took %s–%s s of wall time (`runs.csv`, two at a time) and %s–%s s of CPU (`cpuSeconds` in its ' \
           '`params.json`), the velocity coupling %s–%s s of wall time' % (
               spaced(others.seconds.min()), spaced(others.seconds.max()), spaced(min(cpu)), spaced(max(cpu)),
               spaced(velocity.seconds.min()), spaced(velocity.seconds.max())) in text
    small = pd.read_csv(os.path.join(base, 'N400-I0.001', 'runs.csv'))
    assert 'at N = 400 and I = 1e-3 the %d runs took %s s of wall time and %s s of CPU in all' % (
        len(small), spaced(small.seconds.sum()), spaced(sum(cpu_seconds('N400-I0.001', small.name)))) in text
    assert max(cpu) <= others.seconds.max() and sum(cpu_seconds('N400-I0.001', small.name)) <= small.seconds.sum()
    # the runs crowded three to the two cores: their CPU seconds, and the cost ratio without the crowded weak box
    crowd = cpu_seconds('N1600-I0.001', ['walls-s2', 'walls-s3', 'weakContact-s3', 'walls-s1', 'weakContact-s1', 'weakContact-s2'])
    assert 'took %s, %s and %s s of CPU, against %s s for the walls\' seed 1 and %s–%s s for the weak box\'s seeds 1 and 2' % (
        tuple(spaced(c) for c in crowd[:4]) + (spaced(min(crowd[4:])), spaced(max(crowd[4:])))) in text
    per_strain = [json.load(open(os.path.join(base, 'N1600-I0.001', 'weakContact-s%d' % k, 'params.json')))['cpuSecondsPerStrain'] for k in (1, 2)]
    fast = t[t.packing.isna() & (t.quantity == 'cpuSecondsPerStrain') & (t.setup == 'weakContact') & (t.strainFrom == 2)
             & (t.nParticles == 1600) & (t.inertial == 0.01)].iloc[0]['mean']
    assert 'about %.1f without seed 3' % (np.mean(per_strain) / fast) in text
