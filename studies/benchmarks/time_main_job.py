"""Measurement (not a test): how long scripts/main-job takes.

Run:  /usr/bin/python3.11 studies/benchmarks/time_main_job.py
Runs scripts/main-job into a temporary folder (deleted afterwards) and writes
studies/benchmarks/main-job-<YYYY-MM-DD>.txt: a header line (date, commit, machine, the load average before the
run, since other processes on the machine stretch the wall time), then a one-row table (pandas reads it with
comment='#', sep=r'\\s+'): wallSeconds and cpuSeconds (user + system time of all the job's processes).
"""
import os
import resource
import subprocess
import sys
import tempfile
import time

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # studies/
from benchmarks import stamp  # noqa: E402

ROOT = stamp.ROOT


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    load = os.getloadavg()[0]
    rows, t0 = [], time.time()
    with tempfile.TemporaryDirectory() as out:
        start = time.time()
        proc = subprocess.Popen([os.path.join(ROOT, 'scripts', 'main-job'), out], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        log = []
        for line in proc.stdout:
            log.append(line)
            sys.stdout.write(line)
        rc = proc.wait()
        wall = time.time() - start
        if rc:
            raise SystemExit('main-job failed (rc %d)' % rc)
    rows.append(dict(stage='total', wallSeconds=wall, cpuSeconds=cpu_children()))
    head = ('# scripts/main-job, the main job on the default scenes; %s; commit %s; machine: %s; '
            'load average before the run %.2f; OMP_NUM_THREADS %s\n'
            % (time.strftime('%Y-%m-%d %H:%M'), stamp.commit(), stamp.machine(), load,
               os.environ.get('OMP_NUM_THREADS', '1 (main-job default)')))
    table = pd.DataFrame(rows).to_string(index=False, float_format=lambda v: '%.1f' % v)
    path = os.path.join(ROOT, 'studies', 'benchmarks', 'main-job-%s.txt' % time.strftime('%Y-%m-%d'))
    with open(path, 'w') as f:
        f.write(head + table + '\n')
    print(head + table)
    print('wrote', path, '(%.0f s)' % (time.time() - t0))


main()
