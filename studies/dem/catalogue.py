"""The catalogue of studies that scripts/reproduce rebuilds: each study's command, quick arguments, run time at full
size on 2 cores, outputs, and the code its results depend on. Read by studies/reproduce.py and by dem.docnumbers (the
docs' run times); no YADE, no study imported."""
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
PY = '/usr/bin/python3.11'
YADE = os.path.join(ROOT, 'scripts', 'yade-ext')
RESULTS = os.path.join(ROOT, 'studies', 'results')
UNIT_SECONDS = {'s': 1, 'min': 60, 'h': 3600}


def _py(script):
    return [PY, os.path.join(ROOT, 'studies', script)]


def _yade(script):
    return [YADE, '-n', '-x', os.path.join(ROOT, 'studies', script)]


# name: (command with OUT for the folder, quick extra arguments, run time of the full size on 2 cores, outputs)
STUDIES = {
    'boundary-study': (_py('boundary_study.py') + ['--out', 'OUT'], ['--quick'], '7 min',
                       ['failure-rate.png', 'accuracy.png', 'fig3-large-tolerance.png', 'fig4-dangling.png',
                        'boundary-summary.csv', 'boundary-sweep.csv', 'boundary-by-scene.csv']),
    'boundary-stability': (_py('boundary_stability.py') + ['--out', 'OUT'], ['--quick'], '11 min',
                           ['stability.png', 'stability.csv']),
    'weak-periodic-stability': (_yade('weak_periodic_stability.py') + ['OUT/weak-periodic-stability.csv'], None, '1 min',
                                ['weak-periodic-stability.csv']),
    'width-drift': (_yade('width_drift.py') + ['OUT'], ['0.2', '0.2'], '16 min', ['width-drift.csv']),
    'shear-box': (_yade('run_shear_box.py') + ['OUT', 'strain=0.6'], ['strain=0.3'], '0.5 min',
                  ['fig6a.png', 'fig6b.png', 'series.png', 'vortices.png', 'profile.png', 'series.csv']),
    'speed-accuracy': (_py('speed_accuracy.py') + ['--out', 'OUT'], ['--quick'], '23 min',
                       ['speed-accuracy.png', 'speed-accuracy.csv']),
    'biaxial': (_py('biaxial_study.py') + ['--out', 'OUT'], ['--quick'], '15 min',
                ['biaxial-curves.png', 'biaxial-localisation.png', 'summary.csv', 'runs-summary.csv']),
    'vortex-study': (_py('vortex_study.py') + ['--out', 'OUT'], ['--quick'], '1.8 h',
                     ['vortex-sizes.png', 'vortex-scaling.png', 'fig6b-vortices.png', 'summary.csv', 'census.csv',
                      'correlation.csv', 'fig6b-field.csv', 'fig6b-vortices.csv']),
    'vortex-scan': (_py('vortex_scan.py') + ['--out', 'OUT'], ['--quick'], '3.6 h',
                    ['vortex-scan.png', 'fig6b-vortices.png', 'scan.csv', 'scan-runs.csv', 'census.csv', 'correlation.csv',
                     'fig6b-field.csv', 'fig6b-vortices.csv']),
    'shear-comparison': (_py('shear_comparison.py') + ['--out', 'OUT'], ['--quick'], '7.8 h',
                         ['summary.csv', 'N*-I*/window-*/comparison.txt', 'N*-I*/window-*/compare-series.png',
                          'N*-I*/window-*/compare-profile.png', 'packings/*/window-*/compare-series.png',
                          'packings/*/window-*/compare-profile.png']),
    'localisation': (_py('localisation.py') + ['--from', 'OUT/../shear-comparison', '--out', 'OUT'],
                     ['--windows', '0.2-0.6,0.6-1.2'], '3 s', ['localisation.csv', 'localisation-summary.csv', 'localisation.png']),
}
# after a study: figure steps that read only its CSV
FIGURES = {'shear-box': [PY, os.path.join(ROOT, 'studies', 'fig_shear_box.py'), 'OUT']}
# the studies whose command takes --jobs (they run tables of runs through studies/dem/sweep.py)
TAKES_JOBS = {'boundary-study', 'boundary-stability', 'speed-accuracy', 'biaxial', 'vortex-study', 'vortex-scan', 'shear-comparison'}
# studies whose quick run reads another's quick output (in the same root): that one runs first
NEEDS = {'localisation': ['shear-comparison']}
# the code a study's results depend on, besides the engines and the library (COMMON): its driver and run scripts
COMMON = ['yade_ext', 'studies/dem']
DEPENDS = {
    'boundary-study': ['studies/boundary_study.py', 'studies/boundary_sweep.py', 'studies/run_shear_box.py'],
    'boundary-stability': ['studies/boundary_stability.py', 'studies/run_shear_box.py'],
    'weak-periodic-stability': ['studies/weak_periodic_stability.py'],
    'width-drift': ['studies/width_drift.py'],
    'shear-box': ['studies/run_shear_box.py', 'studies/fig_shear_box.py'],
    'speed-accuracy': ['studies/speed_accuracy.py', 'studies/run_shear_box.py'],
    'biaxial': ['studies/biaxial_study.py', 'studies/run_biaxial.py'],
    'vortex-study': ['studies/vortex_study.py', 'studies/run_shear_box.py'],
    'vortex-scan': ['studies/vortex_scan.py', 'studies/run_shear_box.py'],
    'shear-comparison': ['studies/shear_comparison.py', 'studies/run_shear_box.py', 'studies/make_packings.py'],
    'localisation': ['studies/localisation.py', 'studies/shear_comparison.py', 'studies/run_shear_box.py'],
}


def listed_seconds(name):
    """A study's run time at full size as --list gives it ('7 min'), in seconds."""
    value, unit = STUDIES[name][2].split()
    return float(value) * UNIT_SECONDS[unit]


def full_rebuild_hours():
    """The sum of every study's listed run time [h]: the full rebuild on 2 cores."""
    return sum(listed_seconds(n) for n in STUDIES) / 3600
