"""The biaxial study: its analysis on fields of known answer, and the study at its quick size."""
import os

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, assert_header_counts_every_run, assert_saved_as_drawn
from dem import biaxial_study


def grid(n=30, spacing=2e-3):
    x, y = np.meshgrid(np.arange(n) * spacing, np.arange(n) * spacing)
    return x.ravel(), y.ravel()


def test_local_shear_strain_of_affine_fields():
    x, y = grid()
    gamma = 0.04
    # simple shear ux = gamma y: exy = gamma / 2, exx = eyy = 0 -> largest shear strain gamma / 2
    s = biaxial_study.local_shear_strain(x, y, gamma * y, 0 * y, 5e-3)
    assert np.allclose(s[np.isfinite(s)], gamma / 2, rtol=1e-9)
    # pure shear exx = -eyy = e: (exx - eyy)/2 = e; a rigid rotation and a translation add nothing
    e, w = 0.01, 0.3
    s = biaxial_study.local_shear_strain(x, y, e * x - w * y + 1.0, -e * y + w * x - 2.0, 5e-3)
    assert np.allclose(s[np.isfinite(s)], e, rtol=1e-9)
    # isotropic compression has no shear
    s = biaxial_study.local_shear_strain(x, y, -0.02 * x, -0.02 * y, 5e-3)
    assert np.nanmax(s) < 1e-12


def test_localisation_index_of_uniform_and_banded_fields():
    assert biaxial_study.localisation_index(np.ones(1000)) == pytest.approx(0.2)
    band = np.zeros(1000)
    band[:100] = 1.0  # a tenth of the disks carry all the strain
    assert biaxial_study.localisation_index(band) == pytest.approx(1.0)
    assert np.isnan(biaxial_study.localisation_index(np.zeros(10)))


def test_summary_error_is_the_standard_error_across_seeds():
    runs = pd.DataFrame(dict(setup=['membrane'] * 3 + ['walls'] * 2, peakFriction=[0.3, 0.4, 0.5, 0.2, 0.2],
                             strainAtPeak=1.0, residualFriction=0.1, finalVolumetricStrain=0.0, localisation=0.2,
                             sideStraightness=0.1))
    t = biaxial_study.summarise(runs).set_index('setup')
    assert t.loc['membrane', 'peakFriction'] == pytest.approx(0.4)
    assert t.loc['membrane', 'peakFrictionErr'] == pytest.approx(0.1 / np.sqrt(3))
    assert t.loc['walls', 'peakFrictionErr'] == 0 and t.loc['walls', 'nRuns'] == 2


def test_biaxial_study_quick(tmp_path, drawn):
    out = str(tmp_path)
    biaxial_study.run(out, quick=True)
    biaxial_study.run(out, quick=True)  # every run done: analysed again, none rerun
    assert_header_counts_every_run(os.path.join(out, 'summary.csv'), out)
    s = pd.read_csv(os.path.join(out, 'summary.csv'), comment='#').set_index('setup')
    assert list(s.index) == ['membrane', 'walls'] and (s.nRuns == 2).all()
    # a dense packing: a peak, then softening; sin(phi) of frictional disks (mu 0.5) lies well inside (0.2, 0.6)
    assert ((s.peakFriction > 0.2) & (s.peakFriction < 0.6)).all()
    assert (s.residualFriction <= s.peakFriction).all()
    for name in ('membrane-s1', 'walls-s1'):
        series = pd.read_csv(os.path.join(out, name, 'series.csv'))
        # the lateral boundary holds the confining pressure (about 1e5 Pa), and the material carries it: with
        # frictionless platens nothing else acts laterally, so the contacts' lateral stress matches it
        assert series.lateralStress.iloc[1:].mean() == pytest.approx(1e5, rel=0.05), name
        assert series.loveWeberXX.iloc[1:].mean() == pytest.approx(series.lateralStress.iloc[1:].mean(), rel=0.05), name
        assert (series.boundaryStatus == 'ok').all()
        assert series.axialStrain.iloc[-1] == pytest.approx(0.06, abs=0.005)
    for f in ('biaxial-curves.png', 'biaxial-localisation.png'):
        assert_saved_as_drawn(os.path.join(out, f), drawn[f])
    # the curves: every run's mobilised friction and volumetric strain against axial strain, from its series.csv
    runs = pd.read_csv(os.path.join(out, 'runs-summary.csv'))
    strength, volume = drawn['biaxial-curves.png'].axes
    assert len(strength.get_lines()) == len(volume.get_lines()) == len(runs) == 4
    for name, f, v in zip(runs['name'], strength.get_lines(), volume.get_lines()):
        series = pd.read_csv(os.path.join(out, name, 'series.csv'))
        assert np.array_equal(f.get_xdata(), series.axialStrain) and np.array_equal(f.get_ydata(), series.mobilisedFriction)
        assert np.array_equal(v.get_ydata(), series.volumetricStrain), name
    # the localisation maps: seed 1 of each set-up, every disk of its local-strain.csv coloured by its strain
    first = runs[runs.seed == runs.seed.min()]
    maps = [ax for ax in drawn['biaxial-localisation.png'].axes if ax.get_title()]  # not the colour bar
    assert len(maps) == len(first) == 2
    for ax, (_, r) in zip(maps, first.iterrows()):
        d = pd.read_csv(os.path.join(out, r['name'], 'local-strain.csv'))
        disks = ax.collections[0]
        assert len(disks.get_paths()) == len(d) and np.allclose(disks.get_array(), np.nan_to_num(d.localShearStrain))
        assert ax.get_title().endswith('localisation %.2f' % r.localisation)
    table = biaxial_study.markdown(os.path.join(out, 'summary.csv'))
    assert table.count('\n') == 4 and '| membrane | 2 |' in table


def test_the_docs_biaxial_table_is_generated_from_the_committed_results():
    doc = open(os.path.join(ROOT, 'docs', 'boundary-pressure.md')).read()
    block = doc.split('<!-- biaxial-table -->\n')[1].split('<!-- /biaxial-table -->')[0]
    folder = os.path.join(ROOT, 'studies', 'results', 'biaxial')
    summary = os.path.join(folder, 'summary.csv')
    assert block == biaxial_study.markdown(summary)
    # the run time the page quotes (a span) is the header's, and the header sums every run of the sweep's index
    assert_header_counts_every_run(summary, folder)


def test_escaped_disks_are_those_far_from_every_other():
    x, y = grid(10)  # spacing 2e-3 = d
    x = np.append(x, [1.0, 0.05])  # one far away, one 16 d beyond the grid's last column (x 0.018)
    y = np.append(y, [1.0, 0.0])
    assert biaxial_study.escaped(x, y, 2e-3) == 2
    assert biaxial_study.escaped(x[:-2], y[:-2], 2e-3) == 0
