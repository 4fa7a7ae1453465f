"""YADE tests run under Debian's python3.11 with the overlay prefix (scripts/test sets
YADE_PREFIX and PYTHONPATH); ``import yade`` boots YADE with the yade_ext plugin loaded.

Two tiers: the tests named in STUDY_TESTS carry the marker ``study`` (registered in pytest.ini); they run
whole studies, long shear runs, runs killed and resumed, the cluster launchers (Dask, yade-batch) or
scripts/reproduce, ten seconds to minutes each on 2 cores.
``scripts/test --fast`` deselects them (``-m "not study"``); ``scripts/test`` runs both tiers."""
import os
import struct
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))

sys.path.insert(0, os.path.join(ROOT, 'studies'))

import yade  # noqa: E402,F401
from yade import O  # noqa: E402

if not hasattr(yade.wrapper, 'BoundaryIdentifier'):
    raise RuntimeError('yade_ext is not loaded: run the tests through scripts/test (YADE_PREFIX=%s)'
                       % os.environ.get('YADE_PREFIX'))

# file in tests/yade -> its tests in the study tier (None: every test of the file)
STUDY_TESTS = {
    'test_studies.py': ['test_boundary_study_quick', 'test_stability_study_quick', 'test_speed_accuracy_quick',
                        'test_shear_comparison_quick', 'test_reproduce_quick_rebuilds_a_study_from_an_empty_folder',
                        'test_killed_sweep_resumes_without_repeats_or_lost_rows', 'test_sweep_on_a_local_dask_cluster',
                        'test_a_sweep_table_also_runs_under_yade_batch'],
    'test_shear_box.py': ['test_a_killed_run_resumes_from_its_checkpoint'],
    'test_packing_checks.py': ['test_make_packings_quick_writes_packings_that_pass'],
    'test_boundary_pressure.py': ['test_the_docs_weight_share_of_a_settled_packing'],
    'test_biaxial.py': ['test_biaxial_study_quick'],
    'test_vortices.py': ['test_vortex_study_quick', 'test_vortex_scan_quick'],
    'test_recut.py': ['test_small_box_to_strain_ten_keeps_its_material_and_sides'],
    # its module fixture runs six 200-disk layers to strain 1.5, which all three tests read
    'test_contact_coupling_science.py': None,
    # the shear box's quick run three times; scripts/reproduce --verify over every study
    'test_fingerprint.py': ['test_a_quick_shear_run_repeats_its_fingerprint_and_a_changed_friction_moves_it'],
    'test_reproduce.py': ['test_verify_passes_at_head'],
}


def spaced(x):
    """A number rounded to an integer with its thousands spaced, as the docs print it: 26115.3 -> '26 115'."""
    return format(round(x), ',').replace(',', ' ')


def run_shear_box_scripts(argvs, timeout=300):
    """`scripts/yade-ext -n -x studies/run_shear_box.py ARGS` for each list ARGS of argvs, all started at once (each
    boots YADE, about 2 s, so refusal tests need not wait for one another); give each its own output folder.
    Returns one subprocess.CompletedProcess per argv, in order; a run past `timeout` [s] kills them all."""
    script = [os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py')]
    procs, done = [], []
    try:
        for argv in argvs:
            procs.append(subprocess.Popen(script + [str(a) for a in argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                          text=True, stdin=subprocess.DEVNULL))
        for p in procs:
            out, err = p.communicate(timeout=timeout)
            done.append(subprocess.CompletedProcess(p.args, p.returncode, out, err))
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
    return done


def assert_header_counts_every_run(header_file, out):
    """A study's header line 'the runs took S s in all' sums every finished run of runs.csv, those done by an
    earlier call of the driver too (each run's DONE seconds, one thread each)."""
    import re
    import pandas as pd
    runs = pd.read_csv(os.path.join(out, 'runs.csv'))
    took = re.search(r'the runs took (\d+) s in all', open(header_file).readline())
    assert took and int(took.group(1)) == round(runs[runs.status == 'done'].seconds.sum()) > 0


def pytest_collection_modifyitems(config, items):
    for item in items:
        file = os.path.basename(str(item.fspath))
        if file in STUDY_TESTS and (STUDY_TESTS[file] is None or item.originalname in STUDY_TESTS[file]):
            item.add_marker(pytest.mark.study)


@pytest.fixture(autouse=True)
def fresh_scene():
    O.reset()
    yield
    O.reset()


class Drawn(dict):
    """Saved figures by absolute path; a bare file name finds the one figure saved under that name."""

    def __missing__(self, name):
        hits = [fig for path, fig in self.items() if os.path.basename(path) == name]
        assert len(hits) == 1, '%d figures saved as %s (of %s)' % (len(hits), name, sorted(self))
        return hits[0]


@pytest.fixture
def drawn(monkeypatch):
    """The figures saved during the test: {absolute path: matplotlib Figure}, also found by file name alone.
    The figure scripts close each figure after saving it; the Figure keeps its axes and what was drawn on them."""
    import matplotlib.figure
    figures = Drawn()
    save = matplotlib.figure.Figure.savefig

    def record(fig, fname, *args, **kwargs):
        figures[os.path.abspath(str(fname))] = fig
        fig.saved_dpi = kwargs.get('dpi', fig.dpi)
        return save(fig, fname, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, 'savefig', record)
    return figures


def png_size(path):
    """(width, height) in pixels from a PNG file's header; raises AssertionError if it is not a PNG."""
    with open(path, 'rb') as f:
        head = f.read(24)
    assert head[:8] == b'\x89PNG\r\n\x1a\n' and head[12:16] == b'IHDR', path
    return struct.unpack('>II', head[16:24])


def assert_saved_as_drawn(path, fig):
    """The PNG at `path` is `fig` (recorded by the fixture `drawn`) at the dpi it was saved with: the figure
    scripts save without bbox_inches, so its size in pixels is the figure's size in inches times that dpi."""
    w, h = png_size(path)
    assert (w, h) == pytest.approx((fig.get_figwidth() * fig.saved_dpi, fig.get_figheight() * fig.saved_dpi), abs=1), path
