"""The contact coupling reproduces the periodic layer on a box CI can afford, and its numbers are pinned.

Three seeds of a 200-disk layer (I = 1e-2, strain 1.5) in YADE's periodic cell and in the weak box with
coupling='contact', on the same packings; compared over strain 0.3-1.5 with the errors taken across the
seeds. The bands are wide because the box is small (the stress ratio of one such run fluctuates by about
5 % over this window); the full comparison is studies/shear_comparison.py. The measured means are kept in
reference/contact_coupling.json beside this file (as LAMMPS keeps its YAML references), so a change that
moves them shows; after an intended change, rerun with UPDATE_REFERENCE=1 and commit the new file.
"""
import concurrent.futures as cf
import json
import os
import subprocess

import pytest

from conftest import ROOT

REFERENCE = os.path.join(os.path.dirname(__file__), 'reference', 'contact_coupling.json')
SEEDS = (1, 2, 3)
QUANTITIES = ('stressRatio', 'solidFraction', 'dilatancy', 'normalStress')


def _run(out, setup, seed):
    args = [os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'), out,
            'setup=%s' % setup, 'coupling=contact', 'nParticles=200', 'seed=%d' % seed, 'strain=1.5', 'inertial=1e-2',
            'records=150']
    r = subprocess.run(args, capture_output=True, text=True, timeout=900, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return out


@pytest.fixture(scope='module')
def comparison(tmp_path_factory):
    from dem import comparison
    base = tmp_path_factory.mktemp('science')
    jobs = [(str(base / ('%s-%d' % (setup, seed))), setup, seed) for seed in SEEDS for setup in ('periodicCell', 'weakPeriodic')]
    with cf.ThreadPoolExecutor(2) as pool:
        runs = list(pool.map(lambda j: _run(*j), jobs))
    table, _, _ = comparison.compare(runs, 0.3, 1.5)
    return {(r.quantity, str(r.setup)): r for _, r in table.iterrows()}, runs


def test_contact_coupling_is_within_a_band_of_the_periodic_cell(comparison):
    rows, _ = comparison
    weak = lambda q: rows[(q, 'weakPeriodic')]
    assert weak('stressRatio').runs == len(SEEDS)
    assert abs(weak('stressRatio').diffToCellPercent) < 12, weak('stressRatio')
    assert abs(weak('solidFraction').diffToCellPercent) < 4, weak('solidFraction')
    assert abs(weak('normalStress').diffToCellPercent) < 5, weak('normalStress')
    assert weak('maxLost')['mean'] == 0  # no disk lost
    assert weak('sideMismatchOverV')['mean'] < 0.25  # left and right sides move alike, per height


def test_seam_contacts_are_never_dropped_and_carry_the_lateral_stress(comparison):
    import pandas as pd
    _, runs = comparison
    for run in runs:
        if 'weakPeriodic' not in os.path.basename(run):
            continue
        s = pd.read_csv(os.path.join(run, 'series.csv'), comment='#')
        assert (s.nLostContacts == 0).all(), run
        late = s[s.strain > 0.3]
        assert late.nSeamContacts.min() > 0
        # the right layer's images lie left of the left side and push it to +x with about the lateral stress
        # times the height: sigma_xx ~ p
        sxx = late.seamForceX / (late.height * float(json.load(open(os.path.join(run, 'params.json')))['thickness']))
        assert 0.3e5 < sxx.mean() < 3e5, sxx.mean()


def test_reference_values_are_unchanged(comparison):
    rows, _ = comparison
    got = {'%s/%s' % (setup, q): float(rows[(q, setup)]['mean']) for q in QUANTITIES for setup in ('periodicCell', 'weakPeriodic')}
    if os.environ.get('UPDATE_REFERENCE'):
        os.makedirs(os.path.dirname(REFERENCE), exist_ok=True)
        with open(REFERENCE, 'w') as f:
            json.dump(dict(about='means over strain 0.3-1.5 of seeds %s, N = 200, I = 1e-2, one thread; '
                                 'tests/yade/test_contact_coupling_science.py' % (SEEDS,), values=got), f, indent=1, sort_keys=True)
        pytest.skip('reference rewritten from this run: nothing to compare it with')  # never passes against itself
    ref = json.load(open(REFERENCE))['values']
    assert set(ref) == set(got)
    for key, value in got.items():
        # one thread on one machine kind repeats a run bit for bit; the tolerance leaves room for libm differences
        assert value == pytest.approx(ref[key], rel=1e-3), (key, 'rerun with UPDATE_REFERENCE=1 after an intended change')
