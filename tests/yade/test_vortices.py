"""The vortex census (studies/dem/vortices.py, scripts/vortices) on planted Lamb-Oseen vortices of known core radius,
its per-frame use in the shear runs (vortices.frame_census), the vortex study's and scan's pipelines, and the docs'
tables generated from their committed results (what docs/vortices.md concludes from them: test_vortex_claims.py)."""
import glob
import io
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, assert_header_counts_every_run, assert_saved_as_drawn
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


def field(seed, vortices_on=True, noise=0.05, shear=2.0, band=None):
    """N points uniform in L x H with a simple shear of amplitude `shear` [m/s] (band: None, linear in y; a width
    [m]: a shear band at 3/4 of the height, ux = shear / 2 tanh((y - 3H/4) / band)), the planted vortices (peak
    0.3 m/s) and Gaussian noise of `noise` [m/s] on each component."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, L, N), rng.uniform(0, H, N)
    ux = shear * (y - H / 2) / H if band is None else 0.5 * shear * np.tanh((y - 0.75 * H) / band)
    uy = np.zeros(N)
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


@pytest.mark.parametrize('threshold', [0, -1, 0.0, float('nan')])
def test_a_threshold_not_above_zero_is_refused(threshold):
    with pytest.raises(ValueError, match=r'threshold must be > 0 .*got %s' % threshold):
        vortices.census(*field(1), threshold=threshold)


@pytest.mark.parametrize('threshold', ['0', '-1'])
def test_command_line_refuses_a_threshold_not_above_zero(tmp_path, threshold):
    x, y, ux, uy = field(2)
    path = tmp_path / 'field.csv'
    pd.DataFrame(dict(x=x, y=y, ux=ux, uy=uy)).to_csv(path, index=False)
    r = subprocess.run([sys.executable, os.path.join(ROOT, 'studies', 'dem', 'vortices.py'), str(path),
                        '--threshold', threshold], capture_output=True, text=True, timeout=120, env=os.environ.copy())
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stdout == '' and 'Traceback' not in r.stderr
    errors = [line for line in r.stderr.splitlines() if line.startswith('vortices: error:')]
    assert errors == ['vortices: error: --threshold must be > 0 (a multiple of the RMS vorticity), got %g'
                      % float(threshold)], r.stderr
    assert r.stderr.splitlines()[-1] == errors[0]  # argparse's usage line, then this one line


@pytest.mark.parametrize('n', [0, 1, 2, vortices.MIN_POINTS - 1])
def test_a_frame_with_too_few_disks_has_no_vortex(n):
    rng = np.random.default_rng(n)
    x, y, vx, vy = rng.uniform(0, 10 * D, (4, n))
    found, grid = vortices.frame_census(x, y, vx, vy, D, (0, 10 * D, 0, 10 * D))
    assert found == [] and grid is None
    with pytest.raises(vortices.TooFewPoints):  # census itself refuses them: frame_census turns that into no vortex
        vortices.census(x, y, vx, vy, diameter=D)


def test_a_window_that_holds_too_few_disks_has_no_vortex_and_other_bad_input_still_raises():
    x, y, ux, uy = field(1)
    assert vortices.frame_census(x, y, ux, uy, D, (0, 2 * D, 0, 2 * D)) == ([], None)  # about 4 disks in it
    assert len(vortices.frame_census(x, y, ux, uy, D)[0]) == 3  # and all of them: the planted vortices
    ux[7] = np.nan
    with pytest.raises(ValueError, match='finite'):
        vortices.frame_census(x, y, ux, uy, D, (0, L, 0, H))
    with pytest.raises(ValueError, match='same length'):
        vortices.frame_census(x[:-1], y, ux, uy, D)
    with pytest.raises(ValueError, match='dmean'):
        vortices.frame_census(x, y, np.nan_to_num(ux), uy, 0.0)


def planted_hits(found, tolerance):
    """How many planted vortices have a found one of their sign within `tolerance` [m] of their centre."""
    return sum(any(v['sign'] == sign and np.hypot(v['x'] - x0, v['y'] - y0) < tolerance for v in found)
               for x0, y0, rc, sign in PLANTED)


@pytest.mark.parametrize('seed', [1, 2, 3, 4, 5])
def test_the_per_frame_census_finds_planted_vortices_in_a_shear_band(seed):
    # a localised profile, as in the weak box at N = 400: a shear band 3 diameters wide at 3/4 of the height
    x, y, ux, uy = field(seed, band=3 * D)
    found, grid = vortices.frame_census(x, y, ux, uy, D, (0, L, 0, H))
    assert len(found) == len(PLANTED) and planted_hits(found, 1.5 * D) == len(PLANTED), found
    for (x0, y0, rc, sign), v in zip(sorted(PLANTED), found):
        assert v['diameter'] == pytest.approx(2.2418 * rc, rel=0.3) and v['diameterOverD'] == v['diameter'] / D
        assert set(v) == set(vortices.FRAME_COLUMNS)  # the columns of vortices.csv
    assert grid['labels'].max() >= len(PLANTED)
    # the same census after a linear fit only: the band's curvature stays in the field, raises the RMS vorticity
    # the threshold is measured against, and hides some of them
    plain, _ = vortices.census(x, y, ux, uy, diameter=D, cell=2 * D)
    assert planted_hits(plain, 1.5 * D) < len(PLANTED)


def test_the_per_frame_census_finds_no_vortex_in_shear_and_noise_alone():
    found = sum(len(vortices.frame_census(*field(seed, vortices_on=False), D)[0]) for seed in range(1, 11))
    assert found <= 2  # in 10 fields; with the planted vortices, 3 in every field


def test_remove_profile_takes_out_any_profile_in_y():
    rng = np.random.default_rng(4)
    y = rng.uniform(0, H, 4000)
    ux, uy = np.tanh((y - H / 2) / (3 * D)), 1e3 * y  # a shear band and a dilation
    a, b = vortices.remove_profile(y, ux, uy, 2 * D)
    # what is left is the profile's change within one band 2 D high: at most 2 D / (3 D) for the band, 2 m/s for uy
    assert np.abs(a).max() < 0.67 and np.abs(b).max() < 0.6 * 2 * D * 1e3
    assert np.sqrt(np.mean(a ** 2)) < 0.1 * np.sqrt(np.mean(ux ** 2))
    assert np.sqrt(np.mean(b ** 2)) < 0.1 * np.sqrt(np.mean((uy - uy.mean()) ** 2))
    with pytest.raises(ValueError, match='band'):
        vortices.remove_profile(y, ux, uy, 0)


def test_the_shear_run_writes_the_per_frame_census(tmp_path):
    """A short 200-disk weak box: vortices.csv has frame_census's columns and one row per vortex counted in series.csv."""
    out = str(tmp_path / 'run')
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'),
                        out, 'nParticles=200', 'strain=0.02', 'records=10'],
                       capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    v = pd.read_csv(os.path.join(out, 'vortices.csv'), comment='#')
    s = pd.read_csv(os.path.join(out, 'series.csv'), comment='#')
    assert list(v.columns) == ['iter', 'strain', 'vortex'] + vortices.FRAME_COLUMNS
    counts = v.groupby('iter').size()
    assert [int(counts.get(i, 0)) for i in s.iter] == list(s.nVortices)
    assert s.vortexDiameter.isna().tolist() == (s.nVortices == 0).tolist()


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


def test_vortex_study_quick(tmp_path, drawn):
    from dem import vortex_study
    out = str(tmp_path)
    assert vortex_study.run(out, quick=True) == 0
    assert vortex_study.run(out, quick=True) == 0  # every run done: analysed again, none rerun
    assert_header_counts_every_run(os.path.join(out, 'summary.csv'), out)
    s = pd.read_csv(os.path.join(out, 'summary.csv'), comment='#')
    assert set(s.setup) == {'weakContact', 'periodicCell'} and set(s.inertial) == {1e-2, 3e-3}
    assert set(s.dgamma) == set(vortex_study.DGAMMAS)
    # a 400-disk box is about 20 diameters across: the correlation size is capped by it (what the study says)
    c = s[s.dgamma == 0.01].correlationSizeOverD
    assert c.notna().all() and ((c > 3) & (c < 12)).all(), c
    corr = pd.read_csv(os.path.join(out, 'correlation.csv'))
    assert len(corr) == s.increments.sum()
    for f in ('vortex-sizes.png', 'vortex-scaling.png', 'fig6b-vortices.png'):
        assert_saved_as_drawn(os.path.join(out, f), drawn[f])
    # the scaling figure's first panel: each set-up's correlation size against I, as in summary.csv
    size = drawn['vortex-scaling.png'].axes[0]
    ref = s[np.isclose(s.dgamma, 0.05)]
    lines = {ln.get_label(): ln for ln in size.get_lines()}
    for setup, label in (('weakContact', 'weak box (contacts)'), ('periodicCell', 'periodic cell')):
        g = ref[ref.setup == setup].sort_values('inertial')
        shown = [ln for ln in size.containers if ln.get_label().startswith(label + ': correlation')][0].lines[0]
        f64 = lambda a: np.asarray(a, dtype=float)  # noqa: E731  (pandas-backed line data)
        assert np.allclose(f64(shown.get_xdata()), f64(g.inertial))
        assert np.allclose(f64(shown.get_ydata()), f64(g.correlationSizeOverD), equal_nan=True)
        census_line = lines[label + ': census diameter']
        assert np.allclose(f64(census_line.get_ydata()), f64(g.meanDiameterOverD), equal_nan=True)
    # Fig. 6b redrawn: one circle per vortex of fig6b-vortices.csv, at its centre
    v = pd.read_csv(os.path.join(out, 'fig6b-vortices.csv')) if os.path.getsize(os.path.join(out, 'fig6b-vortices.csv')) > 1 else pd.DataFrame()
    circles = drawn['fig6b-vortices.png'].axes[0].patches
    assert len(circles) == len(v)
    for c, (_, r) in zip(circles, v.iterrows()):
        assert np.allclose(c.center, (r.x, r.y)) and np.isclose(c.radius, r.diameter / 2)


def test_the_docs_vortex_table_is_generated_from_the_committed_results():
    from dem import vortex_study
    doc = open(os.path.join(ROOT, 'docs', 'vortices.md')).read()
    block = doc.split('<!-- vortex-table -->\n')[1].split('<!-- /vortex-table -->')[0]
    summary = os.path.join(ROOT, 'studies', 'results', 'vortex-study', 'summary.csv')
    assert block == vortex_study.markdown(summary)


def test_the_docs_scan_table_is_generated_from_the_committed_scan():
    from dem import tables
    doc = open(os.path.join(ROOT, 'docs', 'vortices.md')).read()
    block = doc.split('<!-- vortex-scan-table -->\n')[1].split('<!-- /vortex-scan-table -->')[0]
    scan = os.path.join(ROOT, 'studies', 'results', 'vortex-scan', 'scan.csv')
    assert block == tables.scan_table(scan)
    # every committed run is in the table: N = 1000, 4000 and 16 000 of the weak box at I = 1e-2, the cell at 16 000
    t = pd.read_csv(scan, comment='#')
    weak = t[(t.setup == 'weakContact') & np.isclose(t.inertial, 1e-2)]
    assert sorted(weak.nParticles) == [1000, 4000, 16000] and (weak.seeds == 2).all()
    assert ((t.setup == 'periodicCell') & (t.nParticles == 16000)).any()


def test_vortex_scan_quick(tmp_path, drawn):
    """The size scan's pipeline on its quick plan: per-run sizes, their spread over seeds, the figure drawn from
    scan.csv, Fig. 6b of the largest weak box, and a --no-run analysis of the same runs giving the same tables."""
    from dem import vortex_scan
    out = str(tmp_path)
    with pytest.raises(SystemExit, match='unknown part'):
        vortex_scan.run(out, quick=True, parts=['colour'])
    assert vortex_scan.run(out, quick=True, jobs=1) == 0
    assert vortex_scan.run(out, quick=True, jobs=1) == 0  # every run done: analysed again, none rerun
    assert_header_counts_every_run(os.path.join(out, 'scan.csv'), out)
    runs = pd.read_csv(os.path.join(out, 'scan-runs.csv'))
    assert sorted(zip(runs.setup, runs.nParticles, runs.seed)) == [
        ('periodicCell', 400, 1), ('weakContact', 200, 1), ('weakContact', 200, 2), ('weakContact', 400, 1), ('weakContact', 400, 2)]
    table = pd.read_csv(os.path.join(out, 'runs.csv'))
    assert set(table.status) == {'done'} and {'setup', 'nParticles', 'inertial', 'seed', 'seconds'} <= set(table.columns)
    weak = runs[runs.setup == 'weakContact'].groupby('nParticles').boxOverD.mean()
    assert weak[400] / weak[200] == pytest.approx(2 ** 0.5, rel=0.05)  # a square box: L grows as sqrt(N)
    assert (runs.increments > 0).all() and runs.correlationSizeOverD.notna().all()
    # each run's state: its status, the normal stress it held over the fields' window, its middle half's shear
    assert runs.status.str.match(r'^(ok|degraded: .+)$').all()
    assert runs.normalStressOverTarget.between(0.5, 1.5).all() and runs.middleShearOverMean.between(-1, 3).all()
    scan = pd.read_csv(os.path.join(out, 'scan.csv'), comment='#')
    for _, r in scan.iterrows():
        g = runs[(runs.setup == r.setup) & (runs.nParticles == r.nParticles)]
        assert r.seeds == len(g) and r.correlationSizeOverD == pytest.approx(g.correlationSizeOverD.mean())
        if len(g) > 1:
            assert r.correlationSizeSd == pytest.approx(g.correlationSizeOverD.std(ddof=1))
        else:
            assert np.isnan(r.correlationSizeSd)
    # the figure's first panel: the weak box's correlation sizes against L/d, as in scan.csv
    fig = drawn['vortex-scan.png']
    shown = [c for c in fig.axes[0].containers if c.get_label().startswith('weak box')][0].lines[0]
    w = scan[scan.setup == 'weakContact'].sort_values('boxOverD')
    assert np.allclose(np.asarray(shown.get_xdata(), float), w.boxOverD)
    assert np.allclose(np.asarray(shown.get_ydata(), float), w.correlationSizeOverD)
    v = os.path.join(out, 'fig6b-vortices.csv')
    v = pd.read_csv(v) if os.path.getsize(v) > 1 else pd.DataFrame()
    assert len(drawn['fig6b-vortices.png'].axes[0].patches) == len(v)
    assert len(pd.read_csv(os.path.join(out, 'fig6b-field.csv'))) > 200  # the 400-disk box's free disks, not the 200's
    before = open(os.path.join(out, 'scan-runs.csv')).read()
    assert vortex_scan.run(out, quick=True, no_run=True) == 0
    assert open(os.path.join(out, 'scan-runs.csv')).read() == before
    # a scan committed without its large fields (only the runs' kept analysis) is analysed to the same files
    kept = {f: open(os.path.join(out, f)).read() for f in ('scan-runs.csv', 'fig6b-field.csv', 'fig6b-vortices.csv')}
    for f in glob.glob(os.path.join(out, '*', 'fields.csv')) + glob.glob(os.path.join(out, '*', 'profile.csv')):
        os.remove(f)
    assert vortex_scan.run(out, quick=True, no_run=True) == 0
    assert {f: open(os.path.join(out, f)).read() for f in kept} == kept
    os.remove(os.path.join(out, 'weakContact-N200-I0.01-s1', 'scan-census.csv'))
    with pytest.raises(SystemExit, match='weakContact-N200-I0.01-s1 has neither fields.csv'):
        vortex_scan.run(out, quick=True, no_run=True)
