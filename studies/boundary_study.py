"""Method-robustness study: tolerance x disorder x method sweep of the boundary walks, scored by the referee.

Run:  python3.11 studies/boundary_study.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
1. sheared states: studies/run_shear_box.py boxes (N = 400, inertial number 1e-2) stopped at strains
   0.2, 0.5 and 1.0 (quick: 0.5), one per seed;
2. the sweep table DIR/runs.table (a yade-batch table; studies/dem/sweep.py runs it, resumable) of
   studies/boundary_sweep.py: scene kinds dense (polydispersity 0, 0.15, 0.3, 0.5), loose (solid fraction
   0.3, 0.4, 0.5), eroded (0.1, 0.3, 0.5), dangling (2, 5, 10 chains), sheared (the states above), seeds 1-5
   (quick: N = 150, seeds 1-2, fewer levels), each scored at 8 tolerances for 4 method settings;
3. aggregation into DIR/boundary-sweep.csv (one row per scene, tolerance and setting) and
   DIR/boundary-summary.csv (per setting and tolerance: runs, failure rate, exact rate, mean missed and
   wrong disks per run, mean order score, failure kinds), printed;
4. figures: failure-rate.png and accuracy.png against tolerance (one line per setting, one panel per scene
   kind), fig3-large-tolerance.png and fig4-dangling.png (the paper's Fig. 3 and 4, drawn from real runs), by
   dem.plots.boundary_study (studies/fig_boundary_study.py).
Full size: about 3.5 min on 2 cores; quick: about 40 s.
"""
import os
import sys

import pandas as pd

from dem import sweep
from dem.plots import boundary_study as plots


def levels(quick):
    if quick:
        return dict(dense=[0.0, 0.3], loose=[0.4], eroded=[0.3], dangling=[5]), [0.5], [1, 2], 150
    return (dict(dense=[0.0, 0.15, 0.3, 0.5], loose=[0.3, 0.4, 0.5], eroded=[0.1, 0.3, 0.5], dangling=[2, 5, 10]),
            [0.2, 0.5, 1.0], [1, 2, 3, 4, 5], 400)


def make_sheared(out, strains, seeds, jobs, backend):
    """Shear-box snapshots at the given strains (a sweep of run_shear_box.py); returns {(strain, seed): folder}."""
    table = os.path.join(out, 'sheared.table')
    with open(table, 'w') as f:
        f.write('description nParticles seed strain inertial records\n')
        for s in strains:
            for seed in seeds:
                f.write('sheared-g%g-s%d 400 %d %g 1e-2 20\n' % (s, seed, seed, s))
    folder = os.path.join(out, 'sheared')
    res = sweep.sweep(table, os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'), folder, jobs=jobs, backend=backend)
    bad = sorted(name for name, (rc, _) in res.items() if rc != 0)
    if bad:
        raise RuntimeError('shear runs failed (%s); see %s/runs.csv\n%s'
                           % (', '.join(bad), folder, '\n'.join(sweep.log_tail(folder, name) for name in bad)))
    return {(s, seed): os.path.join(folder, 'sheared-g%g-s%d' % (s, seed)) for s in strains for seed in seeds}


def write_table(path, scene_levels, sheared, seeds, n):
    with open(path, 'w') as f:
        f.write("description scene disorder source nParticles seed\n")
        for scene, lv in scene_levels.items():
            for d in lv:
                for seed in seeds:
                    f.write("%s-%g-s%d '%s' %g '' %d %d\n" % (scene, d, seed, scene, d, n, seed))
        for (strain, seed), folder in sheared.items():
            f.write("sheared-%g-s%d 'sheared' %g '%s' %d %d\n" % (strain, seed, strain, folder, n, seed))
    return path


def aggregate(out, rows):
    frames = []
    for name, params in rows:
        if sweep.is_done(out, name, params):
            df = pd.read_csv(os.path.join(out, name, 'results.csv'))
            df.insert(0, 'run', name)
            frames.append(df)
    if not frames:
        raise SystemExit('boundary-study: no run finished; see the log.txt files under %s' % out)
    table = pd.concat(frames, ignore_index=True)
    table.to_csv(os.path.join(out, 'boundary-sweep.csv'), index=False)
    g = table.groupby(['setting', 'tolInRadii'])
    summary = pd.DataFrame(dict(
        runs=g.size(), failureRate=1 - g.ok.mean(), exactRate=g.exact.mean(),
        missedPerRun=g.missed.mean(), wrongPerRun=g.wrong.mean(), order=g.order.mean(),
        meanSeconds=g.seconds.mean(),
        failureKinds=g.status.agg(lambda s: ';'.join('%s:%d' % kv for kv in s[s != 'ok'].value_counts().items())))).reset_index()
    summary.to_csv(os.path.join(out, 'boundary-summary.csv'), index=False)
    by_scene = table.groupby(['setting', 'scene']).agg(runs=('ok', 'size'), failureRate=('ok', lambda s: 1 - s.mean()),
                                                       exactRate=('exact', 'mean')).reset_index()
    by_scene.to_csv(os.path.join(out, 'boundary-by-scene.csv'), index=False)
    return table, summary, by_scene


def main(argv=None):
    a = sweep.study_arguments(__doc__, os.path.join('out', 'boundary-study'), argv)
    scene_levels, strains, seeds, n = levels(a.quick)
    sheared = make_sheared(a.out, strains, seeds[:3], a.jobs, a.backend)
    table_path = write_table(os.path.join(a.out, 'runs.table'), scene_levels, sheared, seeds, n)
    res = sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'boundary_sweep.py'), a.out, jobs=a.jobs, backend=a.backend)
    if any(rc != 0 for rc, _ in res.values()):
        print('boundary-study: some runs failed, see %s/runs.csv; aggregating the others' % a.out, flush=True)
    table, summary, by_scene = aggregate(a.out, sweep.read_table(table_path))
    with pd.option_context('display.width', 200, 'display.max_columns', 20):
        print(summary.drop(columns=['failureKinds']).to_string(index=False, float_format=lambda v: '%.3g' % v))
        print(by_scene.to_string(index=False, float_format=lambda v: '%.3g' % v))
    for p in plots.figures(a.out):
        print('wrote', p)
    print('boundary-study: done; tables in %s (boundary-sweep.csv, boundary-summary.csv, boundary-by-scene.csv)' % a.out)
    return 0 if not any(rc != 0 for rc, _ in res.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
