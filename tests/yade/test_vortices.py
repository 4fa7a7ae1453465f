"""The vortex census (studies/dem/vortices.py, scripts/vortices) on planted Lamb-Oseen vortices of known core radius."""
import io
import os
import subprocess

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
from dem import vortices

D = 1e-3  # particle diameter [m]
L, H, N = 100 * D, 60 * D, 6000
PLANTED = [(25 * D, 20 * D, 4 * D, +1), (60 * D, 40 * D, 6 * D, -1), (80 * D, 15 * D, 3 * D, +1)]  # x, y, rc, sign


def lamb_oseen(x, y, x0, y0, rc, peak):
    """Velocity of a Lamb-Oseen vortex whose azimuthal velocity peaks at `peak` (at r = 1.1209 rc)."""
    gamma = 2 * np.pi * rc * peak / 0.6382
    dx, dy = x - x0, y - y0
    r = np.hypot(dx, dy) + 1e-30
    ut = gamma / (2 * np.pi * r) * (1 - np.exp(-(r / rc) ** 2))
    return -ut * dy / r, ut * dx / r


def field(seed, vortices_on=True, noise=0.05, shear=2.0):
    """N points uniform in L x H with a simple shear of amplitude `shear`, the planted vortices (peak 0.3 m/s)
    and Gaussian noise of `noise` [m/s] on each component."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, L, N), rng.uniform(0, H, N)
    ux, uy = shear * (y - H / 2) / H, np.zeros(N)
    if vortices_on:
        for x0, y0, rc, sign in PLANTED:
            a, b = lamb_oseen(x, y, x0, y0, rc, sign * 0.3)
            ux, uy = ux + a, uy + b
    return x, y, ux + rng.normal(0, noise, N), uy + rng.normal(0, noise, N)


@pytest.mark.parametrize('seed', [1, 2, 3, 4, 5])
def test_planted_vortices_are_found_with_their_centres_signs_and_sizes(seed):
    found, _ = vortices.census(*field(seed))
    assert len(found) == len(PLANTED), found
    for (x0, y0, rc, sign), v in zip(sorted(PLANTED), found):  # both sorted by x
        assert np.hypot(v['x'] - x0, v['y'] - y0) < 1.0 * D, (v, x0, y0)
        assert v['sign'] == sign
        # the azimuthal velocity of a Lamb-Oseen vortex peaks at 1.12 rc: diameter 2.24 rc, within the
        # broadening of a kernel one diameter wide
        assert v['diameter'] == pytest.approx(2.2418 * rc, rel=0.3), (v['diameter'] / D, rc / D)
        assert np.sign(v['circulation']) == sign
    sizes = [v['diameter'] for v in found]
    assert sizes[1] > sizes[0] > sizes[2]  # 6, 4 and 3 diameters: the order is right


def test_shear_and_noise_alone_give_no_vortex():
    for seed in range(1, 6):
        found, f = vortices.census(*field(seed, vortices_on=False))
        assert found == [] and f['noise'] > 0


def test_a_vortex_in_displacements_is_found_as_in_velocities():
    x, y, ux, uy = field(1)
    dt = 1e-3  # displacements over dt: the same field scaled
    a, _ = vortices.census(x, y, ux, uy)
    b, _ = vortices.census(x, y, ux * dt, uy * dt)
    assert len(a) == len(b) == 3
    for u, v in zip(a, b):
        assert (u['x'], u['y'], u['diameter'], u['sign']) == pytest.approx((v['x'], v['y'], v['diameter'], v['sign']), rel=1e-12)


def test_bad_input_raises():
    with pytest.raises(ValueError, match='same length'):
        vortices.census([0, 1], [0], [0, 1], [0, 1])
    with pytest.raises(ValueError, match='at least 10'):
        vortices.census(*(np.zeros(5),) * 4)
    x, y, ux, uy = field(1)
    ux[3] = np.nan
    with pytest.raises(ValueError, match='finite'):
        vortices.census(x, y, ux, uy)


def test_command_line_writes_the_census_as_csv(tmp_path):
    x, y, ux, uy = field(2)
    path = tmp_path / 'field.csv'
    pd.DataFrame(dict(x=x, y=y, ux=ux, uy=uy)).to_csv(path, index=False)
    tool = os.path.join(ROOT, 'scripts', 'vortices')
    r = subprocess.run([tool, str(path), '--diameter', str(D)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[0].startswith('x,y,diameter,sign')
    t = pd.read_csv(io.StringIO(r.stdout))
    assert len(t) == 3 and list(t.sign) == [1, -1, 1]
    bad = tmp_path / 'bad.csv'
    bad.write_text('x,y,vx\n0,0,0\n')
    r = subprocess.run([tool, str(bad)], capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and 'no column ux, uy' in r.stderr


@pytest.mark.parametrize('side', [4, 6, 10])
def test_correlation_size_of_a_vortex_lattice_in_noise_and_shear(side):
    # counter-rotating square cells of side a (Taylor-Green): the flow reverses one cell away
    rng = np.random.default_rng(side)
    x, y = rng.uniform(0, 120 * D, 7200), rng.uniform(0, 60 * D, 7200)
    k = np.pi / (side * D)
    ux = np.sin(k * x) * np.cos(k * y) + 2 * (y - 30 * D) / (60 * D) + rng.normal(0, 0.3, len(x))
    uy = -np.cos(k * x) * np.sin(k * y) + rng.normal(0, 0.3, len(x))
    size, r, c = vortices.correlation_size(x, y, ux, uy, diameter=D)
    assert size == pytest.approx(side * D, abs=max(1.01 * D, 0.2 * side * D))  # a bin of the coarse grid, or 20 %
    assert c[0] == 1 and np.nanmin(c) < -0.2


def test_noise_alone_has_no_marked_anticorrelation():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 60 * D, 3000), rng.uniform(0, 60 * D, 3000)
    _, _, c = vortices.correlation_size(x, y, rng.normal(0, 1, 3000), rng.normal(0, 1, 3000), diameter=D)
    assert np.nanmin(c) > -0.1  # against below -0.2 for the vortex lattices


def test_vortex_study_quick(tmp_path):
    import vortex_study
    out = str(tmp_path)
    assert vortex_study.main(['--quick', '--out', out]) == 0
    s = pd.read_csv(os.path.join(out, 'summary.csv'), comment='#')
    assert set(s.setup) == {'weakContact', 'periodicCell'} and set(s.inertial) == {1e-2, 3e-3}
    assert set(s.dgamma) == set(vortex_study.DGAMMAS)
    # a 400-disk box is about 20 diameters across: the correlation size is capped by it (what the study says)
    c = s[s.dgamma == 0.01].correlationSizeOverD
    assert c.notna().all() and ((c > 3) & (c < 12)).all(), c
    corr = pd.read_csv(os.path.join(out, 'correlation.csv'))
    assert len(corr) == s.increments.sum()
    for f in ('vortex-sizes.png', 'vortex-scaling.png', 'fig6b-vortices.png'):
        assert os.path.getsize(os.path.join(out, f)) > 20000, f


def test_the_docs_vortex_table_is_generated_from_the_committed_results():
    import re
    import vortex_study
    doc = open(os.path.join(ROOT, 'docs', 'vortices.md')).read()
    block = doc.split('<!-- vortex-table -->\n')[1].split('<!-- /vortex-table -->')[0]
    summary = os.path.join(ROOT, 'studies', 'results', 'vortex-study', 'summary.csv')
    assert block == vortex_study.markdown(summary)
    seconds = doc.split('<!-- vortex-seconds -->')[1].split('<!-- /vortex-seconds -->')[0]
    assert 'the runs took %s s in all' % seconds in open(summary).readline()
    assert re.search(r'not run', open(summary).readline()) is None
