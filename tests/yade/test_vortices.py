"""The vortex census (studies/dem/vortices.py, scripts/vortices) on planted Lamb-Oseen vortices of known core radius,
and its per-frame use in the shear runs (vortices.frame_census)."""
import glob
import io
import os
import re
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
    import vortex_study
    out = str(tmp_path)
    assert vortex_study.main(['--quick', '--out', out]) == 0
    assert vortex_study.main(['--quick', '--out', out]) == 0  # every run done: analysed again, none rerun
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
    import vortex_study
    doc = open(os.path.join(ROOT, 'docs', 'vortices.md')).read()
    block = doc.split('<!-- vortex-table -->\n')[1].split('<!-- /vortex-table -->')[0]
    summary = os.path.join(ROOT, 'studies', 'results', 'vortex-study', 'summary.csv')
    assert block == vortex_study.markdown(summary)
    seconds = doc.split('<!-- vortex-seconds -->')[1].split('<!-- /vortex-seconds -->')[0]
    assert 'the runs took %s s in all' % seconds in open(summary).readline()
    assert re.search(r'not run', open(summary).readline()) is None


def test_the_vortex_study_prose_quotes_its_summary():
    """The numbers of 'What it shows' in docs/vortices.md, recomputed from the committed summary.csv at Δγ = 0.05,
    and where the history is at hand, the earlier build's numbers from its summary.csv (git show)."""
    from conftest import doc_section
    text = doc_section(os.path.join('docs', 'vortices.md'), 'What it shows:', '## The size scan')
    path = os.path.join(ROOT, 'studies', 'results', 'vortex-study', 'summary.csv')
    every = pd.read_csv(path, comment='#')
    t = every[np.isclose(every.dgamma, 0.05)].set_index(['setup', 'inertial'])
    size, cell = t.correlationSizeOverD, t.loc['periodicCell'].correlationSizeOverD
    low, high = int(np.floor(size.min() / 5) * 5), int(np.ceil(size.max() / 5) * 5)
    assert 'lies between %d and %d diameters in every run' % (low, high) in text
    change = cell[0.001] / cell[0.01] - 1
    assert 'In the periodic cell it %s by %d %% from I = 1e-2 to 1e-3' % ('falls' if change < 0 else 'grows',
                                                                         round(abs(change) * 100)) in text
    prefactor = cell[0.01] * 0.01 ** 0.5  # the cell's size at I = 1e-2 in units of d·I^(-1/2)
    assert 'about %.1f d·I^(−1/2)' % prefactor in text
    wide = round(prefactor * 1e-3 ** -0.5, -1)
    assert 'I = 1e-3 would be about %d diameters across' % wide in text and wide > 63
    per = t.perAreaTimesD2 * 1000
    assert '(%.2f–%.1f per 1000 d², in the table)' % (per.min(), per.max()) in text
    weak = t.loc['weakContact']
    assert 'In the weak box they are %.1f–%.1f diameters across' % (weak.meanDiameterOverD.min(), weak.meanDiameterOverD.max()) in text
    assert 'The cell has %d or %d cores per run' % (t.loc['periodicCell'].vortices.min(), t.loc['periodicCell'].vortices.max()) in text
    ratio = weak.perAreaTimesD2 / t.loc['periodicCell'].perAreaTimesD2
    assert 'has %d to %d times the cell\'s census vortices per area' % (np.floor(ratio.min()), round(ratio.max())) in text
    spread = every.groupby(['setup', 'inertial']).correlationSizeOverD.apply(lambda s: (s - s.mean()).abs().max() / s.mean())
    assert "each run's correlation size stays within %d %% of its mean" % round(spread.max() * 100) in text
    runs = pd.read_csv(os.path.join(ROOT, 'studies', 'results', 'vortex-study', 'runs.csv'))
    assert 'about %.1f h with two at a time' % (runs.seconds.sum() / 2 / 3600) in doc_section(
        os.path.join('docs', 'vortices.md'), 'Results (`studies/results/vortex-study/`)', 'What it shows:')
    old = subprocess.run(['git', 'show', 'f0d6614:studies/results/vortex-study/summary.csv'], capture_output=True,
                         text=True, cwd=ROOT)
    if old.returncode == 0:  # not in a shallow clone
        o = pd.read_csv(io.StringIO(old.stdout), comment='#')
        o = o[np.isclose(o.dgamma, 0.05)].set_index(['setup', 'inertial']).correlationSizeOverD
        assert 'gave the cell %.1f, %.1f and %.1f d at I = 1e-2, 3e-3 and 1e-3' % tuple(
            o.loc['periodicCell'][[0.01, 0.003, 0.001]]) in text
        moved = (o - size).abs()
        at = moved.idxmax()
        assert at == ('weakContact', 0.001) and 'moves by up to %.1f d (the weak box at I = 1e-3: %.1f against %.1f d)' % (
            moved.max(), o[at], size[at]) in text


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
    import vortex_scan
    out = str(tmp_path)
    with pytest.raises(SystemExit, match='unknown part'):
        vortex_scan.main(['--quick', '--out', out, '--parts', 'colour'])
    assert vortex_scan.main(['--quick', '--out', out, '--jobs', '1']) == 0
    assert vortex_scan.main(['--quick', '--out', out, '--jobs', '1']) == 0  # every run done: analysed again, none rerun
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
    assert vortex_scan.main(['--quick', '--out', out, '--no-run']) == 0
    assert open(os.path.join(out, 'scan-runs.csv')).read() == before
    # a scan committed without its large fields (only the runs' kept analysis) is analysed to the same files
    kept = {f: open(os.path.join(out, f)).read() for f in ('scan-runs.csv', 'fig6b-field.csv', 'fig6b-vortices.csv')}
    for f in glob.glob(os.path.join(out, '*', 'fields.csv')) + glob.glob(os.path.join(out, '*', 'profile.csv')):
        os.remove(f)
    assert vortex_scan.main(['--quick', '--out', out, '--no-run']) == 0
    assert {f: open(os.path.join(out, f)).read() for f in kept} == kept
    os.remove(os.path.join(out, 'weakContact-N200-I0.01-s1', 'scan-census.csv'))
    with pytest.raises(SystemExit, match='weakContact-N200-I0.01-s1 has neither fields.csv'):
        vortex_scan.main(['--quick', '--out', out, '--no-run'])


def test_the_vortex_scan_prose_quotes_its_results():
    """The numbers of 'What the scan shows' in docs/vortices.md, recomputed from the committed scan.csv,
    scan-runs.csv and the runs' scan-profile.csv."""
    from conftest import doc_section
    text = doc_section(os.path.join('docs', 'vortices.md'), 'What the scan shows', 'Run time:')
    base = os.path.join(ROOT, 'studies', 'results', 'vortex-scan')
    scan = pd.read_csv(os.path.join(base, 'scan.csv'), comment='#').set_index(['setup', 'nParticles', 'inertial'])
    runs = pd.read_csv(os.path.join(base, 'scan-runs.csv'))
    weak = scan.loc['weakContact'].xs(0.01, level='inertial')
    over = weak.correlationSizeOverD / weak.boxOverD
    cell = scan.loc[('periodicCell', 16000, 0.01)]
    assert 'It is %.2f, %.2f and %.2f of the box width at L/d = %d, %d and %d in the weak box' % (
        tuple(over[[1000, 4000, 16000]]) + tuple(round(b) for b in weak.boxOverD[[1000, 4000, 16000]])) in text
    assert 'and %.2f in the periodic cell at L/d = %d' % (cell.correlationSizeOverD / cell.boxOverD,
                                                          round(cell.boxOverD)) in text
    assert '(middle shear %.2f of the mean)' % cell.middleShearOverMean in text and cell.middleShearOverMean > 0.9
    assert 'correlation size is about %d d·I^(−1/2)' % round(weak.correlationSizeOverD[16000] / 10) in text
    assert 'Their mean diameter is %.1f–%.1f d in the weak box at every size' % (
        weak.censusDiameterOverD.min(), weak.censusDiameterOverD.max()) in text
    r = runs.set_index(['setup', 'nParticles', 'inertial', 'seed']).sort_index()
    c = r.loc[('periodicCell', 16000, 0.01)]
    w = r.loc[('weakContact', 16000, 0.01)].sort_index()
    assert 'the census finds %d cores in %d increments, the weak box %d and %d' % (
        c.vortices.sum(), c.increments.sum(), w.vortices[1], w.vortices[2]) in text
    assert "The middle half's shear is %.2f and %.2f of the mean at N = 1000 and 4000, and %.2f at N = 16 000" % tuple(
        weak.middleShearOverMean[[1000, 4000, 16000]]) in text
    slow = scan.loc[('weakContact', 16000, 0.003)]
    seeds = r.loc[('weakContact', 16000, 0.003)].sort_index()
    assert slow.seeds == 2
    assert 'is %.1f ± %.1f d (± the standard deviation over the two seeds: %.1f and %.1f d), %.2f of the box' % (
        slow.correlationSizeOverD, slow.correlationSizeSd, seeds.correlationSizeOverD[1], seeds.correlationSizeOverD[2],
        slow.correlationSizeOverD / slow.boxOverD) in text
    assert 'against %.1f d at I = 1e-2' % weak.correlationSizeOverD[16000] in text
    assert 'd·I^(−1/2) is %.1f times larger (%d d)' % (slow.inertialScaleOverD / 10, round(slow.inertialScaleOverD)) in text
    followed = weak.correlationSizeOverD[16000] * slow.inertialScaleOverD / 10
    assert 'it would be %d d, %.1f times the seeds\' standard deviation above their mean' % (
        round(followed), (followed - slow.correlationSizeOverD) / slow.correlationSizeSd) in text
    bottom = []
    for seed in (1, 2):
        prof = pd.read_csv(os.path.join(base, 'weakContact-N16000-I0.003-s%d' % seed, 'scan-profile.csv'))
        low = prof[prof.yOverH < 0.8].vxOverV
        bottom.append('%.2f to %.2f V in seed %d' % (low.min(), low.max(), seed))
    assert '(%s and %s' % tuple(b.replace('-', '−') for b in bottom) in text
    assert '(middle shear %.2f of the mean in both)' % seeds.middleShearOverMean.max() in text
    assert round(seeds.middleShearOverMean.min(), 2) == round(seeds.middleShearOverMean.max(), 2)
    assert 'differ in size by a factor %.1f' % (seeds.correlationSizeOverD.max() / seeds.correlationSizeOverD.min()) in text
    assert 'a factor %.2f, where d·I^(−1/2) gives %.1f' % (slow.correlationSizeOverD / weak.correlationSizeOverD[16000],
                                                          slow.inertialScaleOverD / 10) in text
    stress = runs.normalStressOverTarget
    assert '%.2f–%.2f of the target in every run' % (stress.min(), stress.max()) in text
    degraded = runs[runs.status.str.startswith('degraded')]
    assert '%s runs are `degraded`' % ['No', 'One', 'Two', 'Three', 'Four', 'Five'][len(degraded)] in text
    for _, d in degraded.iterrows():
        at = float(re.search(r'at strain ([0-9.]+)', d.status).group(1))
        assert 'at strain %.2f' % at in text


def test_the_vortex_scan_run_times_are_those_of_its_runs():
    """The scan's 'Run time' paragraph in docs/vortices.md against runs.csv and the runs' log.txt and params.json."""
    import json
    from conftest import doc_section, spaced
    text = doc_section(os.path.join('docs', 'vortices.md'), 'Run time: the scan', '`--quick` (N = 200')
    base = os.path.join(ROOT, 'studies', 'results', 'vortex-scan')
    t = pd.read_csv(os.path.join(base, 'runs.csv'))
    assert (t.status == 'done').all()
    assert "'s runs took %s s in all" % spaced(t.seconds.sum()) in text
    assert 'about %.1f h two at a time' % (t.seconds.sum() / 2 / 3600) in text
    big = t[t.nParticles == 16000]
    assert 'each N = 16 000 run %s–%s s' % (spaced(big.seconds.min()), spaced(big.seconds.max())) in text
    compaction, state, commit = [], {}, {}
    for name in big.name:
        log = open(os.path.join(base, name, 'log.txt')).read()
        m = re.search(r'compacted in ([0-9.]+) s: p = \S+ Pa, solid fraction ([0-9.]+), ([0-9]+) steps', log)
        compaction.append(float(m.group(1)))
        state.setdefault(name[-2:], set()).add((int(m.group(3)), m.group(2)))
    assert '%s–%s s of it the compaction' % (spaced(min(compaction)), spaced(max(compaction))) in text
    assert len(state['s1']) == 1 and len(state['s2']) == 1  # the same packing for the same seed
    (steps1, phi1), = state['s1']
    (steps2, phi2), = state['s2']
    assert '(%s steps, solid fraction %s)' % (spaced(steps1), phi1) in text
    assert '(%s steps, %s)' % (spaced(steps2), phi2) in text
    for name in t.name:
        commit[name] = json.load(open(os.path.join(base, name, 'params.json')))['commit'][:7]
    run_commit, = set(commit.values())  # one commit for every run
    assert 'All nine runs ran at %s' % run_commit in text and len(commit) == 9
    provenance = json.load(open(os.path.join(base, 'provenance.json')))
    assert provenance['invocation'].startswith('scripts/reproduce') and not provenance['uncommittedChanges']
    assert '`scripts/reproduce` analysed them at %s' % provenance['commit'][:7] in text
