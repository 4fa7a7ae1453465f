"""Benchmark (not a test): the BoundaryIdentifier's share of a plain YADE step at iterPeriod=100.

Run:  scripts/yade-ext -n -x studies/benchmarks/bench_engine_share.py [N]
Settles N disks (default 1000), then runs the same steps with YADE's engine timing on and prints each
engine's share of the step. Measured in one run; prints a table, asserts nothing.
"""
import sys
import time

from yade import O
import yade.config
from dem import scenes

n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
steps = 5000
ids, walls = scenes.settled_packing(n, seed=5)
bi = BoundaryIdentifier(method='mostRight', fallback='smallestDeviation',
                        neighbourTolerance=0.3 * scenes.mean_radius(ids), iterPeriod=100, label='boundary')
O.engines = O.engines[:-1] + [bi] + O.engines[-1:]
O.run(200, True)  # warm up
O.timingEnabled = True
for e in O.engines:
    e.execTime, e.execCount = 0, 0
t0 = time.time()
O.run(steps, True)
wall = time.time() - t0
total = sum(e.execTime for e in O.engines)
print('# engine share of a plain 2D DEM step; %s; YADE %s; N = %d disks, %d steps, one thread'
      % (time.strftime('%Y-%m-%d %H:%M'), yade.config.version, n, steps))
print('# wall time per step %.1f us; boundary identifications: %d, status %s, boundary %d disks'
      % (1e6 * wall / steps, bi.execCount, bi.status, len(bi.boundary)))
print('%-36s %12s %10s %8s' % ('engine', 'time [ms]', 'calls', 'share'))
for e in O.engines:
    print('%-36s %12.2f %10d %7.2f%%' % (e.__class__.__name__, e.execTime / 1e6, e.execCount, 100.0 * e.execTime / total))
print('# target: BoundaryIdentifier under 1 %% of the step cost at iterPeriod=100: %s'
      % ('met' if bi.execTime < 0.01 * total else 'NOT met'))
