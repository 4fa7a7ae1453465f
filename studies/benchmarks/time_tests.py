"""Measurement (not a test): how long the test command's two tiers take, from the checkout it runs in.

Run:  /usr/bin/python3.11 studies/benchmarks/time_tests.py [--full-only] [--tabulate FAST_S FAST_RC FULL_S FULL_RC]
(--tabulate: write the table from the tiers' logs in out/time-tests/ of an earlier run, with the wall times and
exit codes that run printed.)
Runs `scripts/test --fast`, then `scripts/test` (what CI runs), each to its end, and writes
studies/benchmarks/tests-<YYYY-MM-DD>.txt: a header line (date, commit, machine, the load average before the
runs), then a table (pandas reads it with comment='#', sep=r'\\s+'): per tier its wall time [s], its exit code, and
pytest's closing counts (passed, failed). Run it in a fresh clone to measure what a new user or CI sees (the
first tier then includes the build); the logs go to out/time-tests/.
"""
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # studies/
from benchmarks import stamp  # noqa: E402

ROOT = stamp.ROOT


def tier(args, log):
    start = time.time()
    with open(log, 'w') as f:
        rc = subprocess.run([os.path.join(ROOT, 'scripts', 'test')] + args, stdout=f, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, cwd=ROOT).returncode
    wall = time.time() - start
    return dict(wallSeconds=wall, returncode=rc, **counts(log))


def counts(log):
    """pytest's closing counts in a tier's log: {'passed': n, 'failed': n} from its last '=== ... in Ns ===' line
    (YADE prints lines of its own after it)."""
    closing = [l for l in open(log).read().splitlines() if re.match(r'^=+ .* in [\d.]+s', l)]
    got = {kind: int(n) for n, kind in re.findall(r'(\d+) (passed|failed)', closing[-1] if closing else '')}
    return dict(passed=got.get('passed', 0), failed=got.get('failed', 0))


def main():
    load = os.getloadavg()[0]
    logs = os.path.join(ROOT, 'out', 'time-tests')
    os.makedirs(logs, exist_ok=True)
    rows = []
    tiers = [('full', [])] if '--full-only' in sys.argv else [('fast', ['--fast']), ('full', [])]
    if '--tabulate' in sys.argv:  # the tiers' logs are there already: their wall times [s] and exit codes as arguments
        k = sys.argv.index('--tabulate')
        for (name, _), wall, rc in zip(tiers, sys.argv[k + 1::2], sys.argv[k + 2::2]):
            rows.append(dict(tier=name, wallSeconds=float(wall), returncode=int(rc), **counts(os.path.join(logs, name + '.log'))))
    for name, args in tiers if not rows else []:
        rows.append(dict(tier=name, **tier(args, os.path.join(logs, name + '.log'))))
        print(rows[-1], flush=True)
    head = ('# scripts/test, both tiers, in %s; %s; commit %s; machine: %s; load average before the runs %.2f\n'
            % (ROOT, time.strftime('%Y-%m-%d %H:%M'), stamp.commit(), stamp.machine(), load))
    stamp.write_table('tests', head, rows, digits=0)


main()
