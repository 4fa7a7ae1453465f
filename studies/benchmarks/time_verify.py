"""Measurement (not a test): how long `scripts/reproduce --verify` takes from nothing, study by study.

Run:  /usr/bin/python3.11 studies/benchmarks/time_verify.py
Runs `scripts/reproduce --verify` into a temporary folder (deleted afterwards), so that every study's quick run is
run, not reused, and writes studies/benchmarks/verify-<YYYY-MM-DD>.txt: a header line (date, commit, machine, the
load average before the run, since other processes stretch the wall time), then a table (pandas reads it with
comment='#', sep=r'\\s+'): per study its quick run's wallSeconds (from the provenance.json the quick run writes)
and its fingerprint's state; a last row `total` with the whole command's wall and CPU time.
"""
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # studies/
from benchmarks import stamp  # noqa: E402

ROOT = stamp.ROOT


def main():
    load = os.getloadavg()[0]
    rows = []
    with tempfile.TemporaryDirectory() as out:
        start = time.time()
        proc = subprocess.run([os.path.join(ROOT, 'scripts', 'reproduce'), '--verify', '--out', out],
                              capture_output=True, text=True, stdin=subprocess.DEVNULL)
        wall = time.time() - start
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        states = {l.split()[1]: l.split()[2].rstrip(':') for l in proc.stdout.splitlines() if l.startswith('verify: ')}
        for study in sorted(os.listdir(out)):
            prov = os.path.join(out, study, 'provenance.json')
            if os.path.exists(prov):
                rows.append(dict(stage=study, wallSeconds=json.load(open(prov))['wallSeconds'], cpuSeconds=float('nan'),
                                 fingerprint=states.get(study, '-')))
    rows.append(dict(stage='total', wallSeconds=wall, cpuSeconds=usage.ru_utime + usage.ru_stime,
                     fingerprint='rc=%d' % proc.returncode))
    head = ('# scripts/reproduce --verify from an empty folder; %s; commit %s; machine: %s; load average before the '
            'run %.2f\n' % (time.strftime('%Y-%m-%d %H:%M'), stamp.commit(), stamp.machine(), load))
    stamp.write_table('verify', head, rows, digits=1)
    if proc.returncode:
        print(proc.stdout[-3000:], proc.stderr[-3000:])


main()
