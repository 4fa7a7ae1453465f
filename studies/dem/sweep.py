"""Run a yade-batch parameter table as independent, resumable runs; locally, on Dask, or as a SLURM array.

    python3.11 studies/dem/sweep.py TABLE SCRIPT --out DIR [--jobs 2] [--backend local|dask|slurm]
                               [--scheduler ADDRESS] [--timeout SECONDS] [--only INDEX] [--launcher PATH]

TABLE is a yade-batch table (the same file runs under scripts/yade-ext-batch): a header line of parameter
names, one line per run, values as Python literals (strings quoted), '#' comments, an optional
`description` column naming the run. SCRIPT is a YADE script that takes `OUT_DIR KEY=VALUE ...` on its
command line (studies/run_shear_box.py, studies/boundary_sweep.py) and reads its defaults with
readParamsFromTable. Each run writes into DIR/<name>/ and gets a DONE marker when it exits with 0.
Each run is started as `LAUNCHER -n -x SCRIPT DIR/<name> KEY=VALUE ...`; LAUNCHER is --launcher, else the
environment variable YADE_EXT_LAUNCHER, else this repository's scripts/yade-ext.

Resuming: a run whose DONE marker holds the same parameters is never repeated. A run that was killed with these
parameters after its script had saved a checkpoint (a file checkpoint-* in its folder, as studies/run_shear_box.py
writes) is started again in its folder, and the script goes on from its checkpoint; its seconds then add the
killed attempt's time up to its last checkpoint. Killed means stopped from outside: by a signal (Ctrl-C, kill,
a cluster's time limit) or --timeout; a run that exited with an error is not resumed. A run that failed as its
result (below) is not run again. Any other folder of that name (killed before a checkpoint, failed otherwise, or
done or failed with other parameters, e.g. at the --quick size) is wiped and run again.
A failed run leaves a FAILED marker. DIR/runs.csv (one row per table line: name, parameters, status,
seconds, returncode, reason) is rebuilt from the markers after every finished run, so rows are never lost or
doubled, whatever was killed. Ctrl-C stops the running YADE processes and starts no queued run.

Failures that are a run's result. A script whose run can end in a failure that is the outcome of its parameters
(studies/run_shear_box.py: a shear stopped by its health check, dem.health.RunStopped, or whose scene blew up; a
consolidation that cannot settle or whose coupling cannot start, dem.shear_box.NotSettled) says so by writing the marker file STOPPED into its
output folder before it exits with a non-zero code: JSON {"reason": "<one line>"}, through mark_stopped(folder,
reason). Such a run is finished, as a done one is: its FAILED marker keeps the reason, runs.csv lists it with
status `failed` and the reason, and a resumed sweep does not run it again (its return code and seconds are returned
again, so a study sees the same failures as the first time). A run that failed without the marker (a crash, a bug,
a mistake in its parameters) has an empty reason and is run again by the next sweep. A STOPPED marker left in a
folder by an earlier attempt is removed before an attempt starts there, and is ignored when the run exits with 0.

Backends: local (a process pool of --jobs YADE processes, one thread each), dask (distributed: a
LocalCluster of --jobs single-threaded worker processes, or the scheduler at --scheduler), slurm (writes
DIR/slurm-array.sh, an sbatch job array with one task per table line, each calling this script with
--only $SLURM_ARRAY_TASK_ID; submit it with sbatch; --time is requested only with --timeout). Progress
with the time left goes to stdout.
"""
import argparse
import ast
import concurrent.futures as cf
import csv
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))  # the repository: its studies' scripts
STOPPED = 'STOPPED'  # a run script's marker in its folder: its failure is the run's result (module docstring)


def launcher(path=None):
    """The command that starts YADE with the extension loaded: `path` if given, else the environment variable
    YADE_EXT_LAUNCHER, else this repository's scripts/yade-ext. It takes yade's arguments (-n -x SCRIPT ...).
    FileNotFoundError if it is not an executable file."""
    exe = path or os.environ.get('YADE_EXT_LAUNCHER') or os.path.join(ROOT, 'scripts', 'yade-ext')
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        raise FileNotFoundError('YADE launcher %r is not an executable file (set YADE_EXT_LAUNCHER, or --launcher)' % exe)
    return exe


def _cells(raw):
    """Whitespace-separated cells of one table line, quotes kept, '#' outside quotes starting a comment."""
    lex = shlex.shlex(raw, posix=False)
    lex.whitespace_split = True
    lex.commenters = '#'
    return list(lex)


def read_table(path):
    """Rows of a yade-batch table as a list of (name, {param: value}); values parsed as Python literals."""
    lines = []
    with open(path) as f:
        for number, raw in enumerate(f, 1):
            cells = _cells(raw)
            if cells:
                lines.append((number, cells))
    if not lines:
        raise ValueError('%s: empty table' % path)
    head = lines[0][1]
    rows, names = [], set()
    for number, cells in lines[1:]:
        if len(cells) != len(head):
            raise ValueError('%s: line %d has %d values for %d columns: %s' % (path, number, len(cells), len(head), ' '.join(cells)))
        params = {}
        for key, cell in zip(head, cells):
            if key == 'description':  # yade-batch takes the run's name as it is written
                params[key] = cell.strip('\'"')
                continue
            try:
                params[key] = ast.literal_eval(cell)
            except (ValueError, SyntaxError):
                raise ValueError('%s: line %d: %s=%s is not a Python literal (quote strings)' % (path, number, key, cell))
            if not isinstance(params[key], (int, float, str, bool)):
                raise ValueError('%s: line %d: %s=%s: only numbers and strings are parameters' % (path, number, key, cell))
        name = str(params.pop('description', '')) or '_'.join('%s=%s' % kv for kv in params.items())
        name = ''.join(c if c.isalnum() or c in '._=-+' else '_' for c in name)
        if name in names:
            raise ValueError('%s: two runs are named %r; add a description column' % (path, name))
        names.add(name)
        rows.append((name, params))
    return rows


def _marker(folder, kind):
    path = os.path.join(folder, kind)
    if not os.path.exists(path):
        return None
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None


def is_done(out, name, params):
    """True when DIR/name finished with exactly these parameters (a DONE marker from another table
    line of the same name, e.g. a --quick size, does not count)."""
    m = _marker(os.path.join(out, name), 'DONE')
    return m is not None and m.get('params') == params


def final_failure(out, name, params):
    """The FAILED marker of DIR/name when that run failed with exactly these parameters in a way that is its result
    (a STOPPED marker's reason kept as 'stopped'), else None: such a run is not run again."""
    m = _marker(os.path.join(out, name), 'FAILED')
    return m if m is not None and m.get('params') == params and m.get('stopped') else None


def mark_stopped(folder, reason):
    """For a run script: this run's failure is its result (`reason`, one line), written as the marker STOPPED in
    its output folder `folder` (see the module docstring); exit non-zero after it."""
    _write_marker(folder, STOPPED, dict(reason=' '.join(str(reason).split())))


def stop_reason(folder):
    """The reason of the STOPPED marker in `folder`, or None without one."""
    m = _marker(folder, STOPPED)
    if not isinstance(m, dict):
        return None
    return str(m.get('reason', '')) or 'stopped'


def _write_marker(folder, kind, data):
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=kind + '.', suffix='.tmp')
    with os.fdopen(fd, 'w') as f:
        json.dump(data, f)
    os.replace(tmp, os.path.join(folder, kind))  # atomic: a run is done (or failed) or it is not


def _resumable(folder, params):
    """The seconds of work a killed attempt of this run with these parameters kept (up to its script's last
    checkpoint, checkpoint-* in its folder), or None when the folder holds no such attempt."""
    started, failed = _marker(folder, 'STARTED'), _marker(folder, 'FAILED')
    if not started or started.get('params') != params or _marker(folder, 'DONE'):
        return None
    if failed and failed.get('returncode', 1) >= 0:  # it ended by itself and failed: not resumed (killed: < 0)
        return None
    saved = [os.path.getmtime(os.path.join(folder, f)) for f in os.listdir(folder) if f.startswith('checkpoint-')]
    if not saved:
        return None
    return started.get('keptSeconds', 0.0) + max(0.0, max(saved) - started['started'])


def run_one(script, out, name, params, timeout=None, yade=None):
    """Run one table line (a YADE process, one OpenMP thread); returns (name, returncode, seconds).
    A run done with these parameters is not repeated, nor one that failed as its result (final_failure(): its
    return code and seconds are returned); one killed after a checkpoint is started again in its folder (the script
    resumes); any other folder of that name (killed, failed otherwise, other parameters) is wiped first. DONE is
    written only on success, FAILED (with the return code, and a STOPPED marker's reason as 'stopped') otherwise.
    yade: the launcher (see launcher())."""
    folder = os.path.join(out, name)
    if is_done(out, name, params):
        return name, 0, _marker(folder, 'DONE')['seconds']
    final = final_failure(out, name, params)
    if final is not None:
        return name, final['returncode'], final['seconds']
    kept = _resumable(folder, params) if os.path.isdir(folder) else None
    if kept is None:
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
    else:
        for kind in ('FAILED', STOPPED):  # killed (a signal, a timeout): this attempt goes on from its checkpoint
            if os.path.exists(os.path.join(folder, kind)):
                os.remove(os.path.join(folder, kind))
    args = [launcher(yade), '-n', '-x', script, folder] + ['%s=%r' % kv for kv in params.items()]
    env = dict(os.environ, OMP_NUM_THREADS='1')
    t0 = time.time()
    _write_marker(folder, 'STARTED', dict(params=params, started=t0, keptSeconds=kept or 0.0))
    with open(os.path.join(folder, 'log.txt'), 'a' if kept is not None else 'w') as log:
        try:
            rc = subprocess.run(args, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env,
                                timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            rc = -9
    seconds = time.time() - t0 + (kept or 0.0)
    marker = dict(seconds=seconds, params=params, returncode=rc)
    reason = stop_reason(folder) if rc != 0 else None
    if reason:
        marker['stopped'] = reason  # the failure is the run's result: not run again
    _write_marker(folder, 'DONE' if rc == 0 else 'FAILED', marker)
    return name, rc, seconds


def log_tail(out, name, lines=12):
    """The last `lines` lines of DIR/name/log.txt, indented, headed by the file's path (for failure reports)."""
    path = os.path.join(out, name, 'log.txt')
    try:
        with open(path, errors='replace') as f:
            tail = f.read().splitlines()[-lines:]
    except OSError as e:
        return '  (no log: %s)' % e
    return '  last lines of %s:\n' % path + '\n'.join('  | ' + t for t in tail)


def write_index(out, rows):
    """DIR/runs.csv rebuilt from the DONE and FAILED markers (never appended; safe when several
    processes, e.g. SLURM tasks, rebuild it at once). Its columns: name, the parameters, status (done, failed or
    pending), seconds [s], returncode, reason (a failure that is the run's result: its STOPPED marker's reason;
    else empty)."""
    keys = sorted({k for _, p in rows for k in p})
    fd, tmp = tempfile.mkstemp(dir=out, prefix='runs.csv.', suffix='.tmp')
    with os.fdopen(fd, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['name'] + keys + ['status', 'seconds', 'returncode', 'reason'])
        for name, params in rows:
            folder = os.path.join(out, name)
            done, failed = _marker(folder, 'DONE'), _marker(folder, 'FAILED')
            reason = ''
            if done is not None and done.get('params') == params:
                status, seconds, rc = 'done', done['seconds'], 0
            elif failed is not None and failed.get('params') == params:
                status, seconds, rc, reason = 'failed', failed['seconds'], failed['returncode'], failed.get('stopped', '')
            else:
                status, seconds, rc = 'pending', float('nan'), ''
            w.writerow([name] + [params.get(k, '') for k in keys] + [status, '%.3f' % seconds, rc, reason])
    os.replace(tmp, os.path.join(out, 'runs.csv'))


def slurm_script(table, script, out, n, timeout, yade):
    """DIR/slurm-array.sh: one array task per table line. Without `timeout` no --time is requested (the
    partition's default limit applies); with it, --time is the timeout plus a minute."""
    path = os.path.join(out, 'slurm-array.sh')
    args = [shlex.quote(os.path.abspath(p)) for p in (__file__, table, script, out)]
    with open(path, 'w') as f:
        f.write('#!/bin/bash\n#SBATCH --job-name=yade-sweep\n#SBATCH --array=0-%d\n#SBATCH --cpus-per-task=1\n' % (n - 1))
        if timeout:
            f.write('#SBATCH --time=%d\n' % (int(timeout / 60) + 1))
        f.write('#SBATCH --output=%s\n' % shlex.quote(os.path.join(os.path.abspath(out), 'slurm-%a.log')))
        f.write('# one task per line of %s; resumable: finished lines are skipped\n' % table)
        f.write('exec %s %s %s %s --out %s --launcher %s --only "${SLURM_ARRAY_TASK_ID:?not in a SLURM array}"%s\n'
                % tuple([shlex.quote(sys.executable)] + args + [shlex.quote(yade), ' --timeout %g' % timeout if timeout else '']))
    os.chmod(path, 0o755)
    return path


def sweep(table, script, out, jobs=2, backend='local', scheduler=None, timeout=None, only=None, verbose=True, yade=None):
    """Run every line of `table` not yet done nor failed as its result (final_failure()); returns {name: (returncode,
    seconds)} of this call's runs and of the runs that failed as their result before (their marker's), so that a
    resumed sweep reports the failures the first one did.
    yade: the YADE launcher (default: launcher(), the environment's YADE_EXT_LAUNCHER or scripts/yade-ext)."""
    yade = launcher(yade)  # a missing launcher stops here, before any run
    rows = read_table(table)
    os.makedirs(out, exist_ok=True)
    script = os.path.abspath(script)
    if backend == 'slurm':
        path = slurm_script(table, script, out, len(rows), timeout, yade)
        write_index(out, rows)
        if verbose:
            print('sweep: wrote %s (%d tasks); submit it with: sbatch %s' % (path, len(rows), path), flush=True)
        return {}
    earlier = {}  # the runs that failed as their result in an earlier sweep: their FAILED markers
    if only is not None:
        if not 0 <= only < len(rows):
            raise ValueError('--only %d: the table has %d lines' % (only, len(rows)))
        rows_to_run = [rows[only]]
    else:
        earlier = {n: m for n, p in rows for m in [final_failure(out, n, p)] if m is not None}
        rows_to_run = [(n, p) for n, p in rows if n not in earlier and not is_done(out, n, p)]
    skipped = len(rows) - len(rows_to_run) - len(earlier) if only is None else 0
    if verbose:
        print('sweep: %d runs in %s, %d already done, %s%d to run (%s, %d jobs)'
              % (len(rows), table, skipped, '%d failed as their result before (not run again), ' % len(earlier) if earlier else '',
                 len(rows_to_run), backend, jobs), flush=True)
        for n, m in sorted(earlier.items()):
            print('sweep: %s failed as its result before (%s); see %s' % (n, m['stopped'], os.path.join(out, n, 'log.txt')),
                  flush=True)
    results, failed = {}, {}
    t0 = time.time()

    def finished(name, rc, seconds):
        results[name] = (rc, seconds)
        if rc != 0:
            failed[name] = (rc, seconds)
        write_index(out, rows)
        if verbose:
            k = len(results)
            el = time.time() - t0
            print('sweep: %s %s in %.0f s; %d of %d, %d failed, %.0f s elapsed, about %.0f s left'
                  % (name, 'done' if rc == 0 else 'FAILED (rc %s, see %s)' % (rc, os.path.join(out, name, 'log.txt')),
                     seconds, k, len(rows_to_run), len(failed), el, el / k * (len(rows_to_run) - k)), flush=True)
            if rc != 0:  # the reason, where a batch log (CI's, a cluster's) shows it
                print(log_tail(out, name), flush=True)

    if backend == 'local':
        pool = cf.ThreadPoolExecutor(max_workers=jobs)  # threads only wait on YADE processes
        try:
            futures = [pool.submit(run_one, script, out, n, p, timeout, yade) for n, p in rows_to_run]
            for fut in cf.as_completed(futures):
                finished(*fut.result())
        finally:  # on Ctrl-C, queued runs are dropped instead of started
            pool.shutdown(wait=True, cancel_futures=True)
    elif backend == 'dask':
        from distributed import Client, LocalCluster, as_completed
        cluster = None if scheduler else LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                                      dashboard_address=None)
        try:
            with Client(scheduler or cluster) as client:
                futures = [client.submit(run_one, script, out, n, p, timeout, yade, key='run-' + n, pure=False)
                           for n, p in rows_to_run]
                try:
                    for fut in as_completed(futures):
                        finished(*fut.result())
                finally:
                    client.cancel([f for f in futures if not f.done()])
        finally:
            if cluster is not None:
                cluster.close()
    else:
        raise ValueError("backend must be 'local', 'dask' or 'slurm', got %r" % backend)
    write_index(out, rows)
    results.update({n: (m['returncode'], m['seconds']) for n, m in earlier.items()})
    return results


def run_seconds(out, names):
    """Wall time of the finished runs `names` in DIR `out`, summed from their DONE markers [s] (one thread each)."""
    return sum((_marker(os.path.join(out, name), 'DONE') or {}).get('seconds', 0) for name in names)


def study_runs(table, out, jobs=2, backend='local', no_run=False, study='study'):
    """The shear runs of a study's table (studies/run_shear_box.py): run through sweep() (finished runs are
    skipped), or with no_run only looked up. Returns ({name: (returncode, seconds)}, sorted failed names); when
    running, a failed run is a SystemExit that names it."""
    if no_run:
        res = {name: (0 if is_done(out, name, params) else -1, 0) for name, params in read_table(table)}
    else:
        res = sweep(table, os.path.join(ROOT, 'studies', 'run_shear_box.py'), out, jobs=jobs, backend=backend)
    failed = sorted(k for k, (rc, _) in res.items() if rc != 0)
    if failed and not no_run:
        raise SystemExit('%s: failed runs (see %s/runs.csv): %s' % (study, out, ', '.join(failed)))
    return res, failed


def table_option(argv, study, markdown):
    """A study's `--table [SUMMARY_CSV]`: print markdown(SUMMARY_CSV), by default of the committed
    studies/results/<study>/summary.csv, and return True; False when argv does not ask for it."""
    if argv[:1] != ['--table']:
        return False
    print(markdown(argv[1] if len(argv) > 1 else os.path.join(ROOT, 'studies', 'results', study, 'summary.csv')), end='')
    return True


def study_arguments(doc, default_out, argv=None):
    """The command line every study driver shares: --quick, --out, --jobs, --backend (local or dask)."""
    ap = argparse.ArgumentParser(description=doc.split('\n')[0])
    ap.add_argument('--quick', action='store_true', help='the small size that CI runs')
    ap.add_argument('--out', default=default_out, help='output folder (default %(default)s)')
    ap.add_argument('--jobs', type=int, default=2, help='runs at a time (default 2)')
    ap.add_argument('--backend', default='local', choices=['local', 'dask'])
    a = ap.parse_args(argv)
    if a.jobs < 1:
        raise SystemExit('--jobs must be >= 1')
    os.makedirs(a.out, exist_ok=True)
    return a


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('table')
    ap.add_argument('script')
    ap.add_argument('--out', required=True)
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--backend', default='local', choices=['local', 'dask', 'slurm'])
    ap.add_argument('--scheduler', default=None, help='address of a running Dask scheduler (dask backend)')
    ap.add_argument('--timeout', type=float, default=None, help='seconds per run')
    ap.add_argument('--only', type=int, default=None, help='run only this table line (0-based; SLURM tasks)')
    ap.add_argument('--launcher', default=None, help='the command that starts YADE with the extension (default: '
                    '$YADE_EXT_LAUNCHER, else scripts/yade-ext of this repository)')
    a = ap.parse_args(argv)
    if a.jobs < 1:
        raise SystemExit('--jobs must be >= 1')
    res = sweep(a.table, a.script, a.out, a.jobs, a.backend, a.scheduler, a.timeout, a.only, yade=a.launcher)
    return 1 if any(rc != 0 for rc, _ in res.values()) else 0


if __name__ == '__main__':
    sys.exit(main())
