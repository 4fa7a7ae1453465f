"""The method-robustness study (studies/boundary_study.py is its command line, whose --help says what it writes):
the sheared states, the sweep table of studies/boundary_sweep.py over scene kinds, disorder, seeds, tolerances and
method settings, and its aggregation by setting and tolerance and by setting and scene. No YADE: the runs are YADE
processes of the sweep runner."""
import os

import pandas as pd

from dem import sweep
from dem.plots import boundary_study as plots


def levels(quick):
    """(disorder levels per scene kind, the sheared states' strains, seeds, N) of the full size or the quick one."""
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
    """The sweep table at `path` of studies/boundary_sweep.py: each scene kind at each level and seed, and each
    sheared state (`sheared`: {(strain, seed): folder}). Returns path."""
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
    """boundary-sweep.csv, boundary-summary.csv and boundary-by-scene.csv from the finished runs among `rows`
    ((name, params) of the table) under `out`; returns the three tables. No run finished is a SystemExit."""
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


def run(out, quick=False, jobs=2, backend='local'):
    """The study into the folder `out` (created): the sheared states, the sweep (finished runs are not repeated),
    boundary-sweep.csv, boundary-summary.csv, boundary-by-scene.csv and the figures. Returns 0, or 1 when some runs
    failed (the others are aggregated)."""
    os.makedirs(out, exist_ok=True)
    scene_levels, strains, seeds, n = levels(quick)
    sheared = make_sheared(out, strains, seeds[:3], jobs, backend)
    table_path = write_table(os.path.join(out, 'runs.table'), scene_levels, sheared, seeds, n)
    res = sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'boundary_sweep.py'), out, jobs=jobs, backend=backend)
    if any(rc != 0 for rc, _ in res.values()):
        print('boundary-study: some runs failed, see %s/runs.csv; aggregating the others' % out, flush=True)
    table, summary, by_scene = aggregate(out, sweep.read_table(table_path))
    with pd.option_context('display.width', 200, 'display.max_columns', 20):
        print(summary.drop(columns=['failureKinds']).to_string(index=False, float_format=lambda v: '%.3g' % v))
        print(by_scene.to_string(index=False, float_format=lambda v: '%.3g' % v))
    for p in plots.figures(out):
        print('wrote', p)
    print('boundary-study: done; tables in %s (boundary-sweep.csv, boundary-summary.csv, boundary-by-scene.csv)' % out)
    return 0 if not any(rc != 0 for rc, _ in res.values()) else 1
