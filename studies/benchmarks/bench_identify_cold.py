"""Benchmark (not a test): what one BoundaryIdentifier.identify() costs in the shear box's loop and out of it.

Run:  scripts/yade-ext -n -x studies/benchmarks/bench_identify_cold.py [N]   (default N = 400)
Builds the weak box (contacts, I = 1e-2) on a compacted packing of N disks (seed 1), shears it 1000 steps, then
times identify() (process CPU time, mean over the calls) in four ways:
  after steps      each call after 100 steps of the box, as in the engine loop at iterPeriod = 100
  repeated         the same call again and again on unchanged positions
  after a sweep    each call after writing one byte per page of a 64 MiB buffer (the data caches flushed)
  perturbed        each call after every position is moved by up to 1e-5 m, with no steps between calls
and the minor page faults per call after steps. Prints a table, asserts nothing.
"""
import math
import random
import resource
import sys
import time

from yade import O, utils, Vector3
import yade.config

from dem import packing, shear_box

CALLS = 200


def faults():
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def timed(b, before, calls=CALLS):
    """Mean CPU time of b.identify() [s] with before() run ahead of each call, and the page faults per call."""
    cpu, flt = 0.0, 0
    for _ in range(calls):
        before()
        f0, t0 = faults(), time.process_time()
        b.identify()
        cpu += time.process_time() - t0
        flt += faults() - f0
    return cpu / calls, flt / calls


def main(n):
    comp = packing.compact_periodic(n, seed=1, verbose=False)
    gd = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    O.dt = 0.5 * utils.PWaveTimeStep()
    shear_box.build('weakPeriodic', comp['ids'], comp, gd, normal_stress=1e5, coupling='contact', vertical=False)
    O.run(1000, True)
    b = [e for e in O.engines if e.label == 'boundary'][0]
    b.iterPeriod = 10 ** 9  # identified here only
    buf = bytearray(64 << 20)

    def sweep():
        for i in range(0, len(buf), 4096):
            buf[i] = 1
    ids = [i for i in comp['ids'] if O.bodies[i]]
    orig = {i: Vector3(O.bodies[i].state.pos) for i in ids}

    def perturb():
        for i in ids:
            O.bodies[i].state.pos = orig[i] + Vector3(random.uniform(-1e-5, 1e-5), random.uniform(-1e-5, 1e-5), 0)
    rows = [('after steps',) + timed(b, lambda: O.run(100, True))]
    orig.update({i: Vector3(O.bodies[i].state.pos) for i in ids})
    rows.append(('repeated',) + timed(b, lambda: None, 5 * CALLS))
    rows.append(('after a sweep',) + timed(b, sweep))
    rows.append(('perturbed',) + timed(b, perturb))
    for i in ids:
        O.bodies[i].state.pos = orig[i]
    print('# BoundaryIdentifier.identify() in the weak box, N = %d, %d contour disks; %s; YADE %s; one thread; '
          'process CPU time, mean over %d calls (repeated: %d)' % (n, len(b.boundary), time.strftime('%Y-%m-%d %H:%M'),
                                                                 yade.config.version, CALLS, 5 * CALLS))
    print('%-16s %12s %14s %16s' % ('calls', 'us per call', 'vs repeated', 'page faults/call'))
    rep = rows[1][1]
    for name, cpu, flt in rows:
        print('%-16s %12.1f %13.2fx %16.2f' % (name, 1e6 * cpu, cpu / rep, flt))
    print('# fallbacks %d, excluded disks %d over the %d identifications' % (b.nFallback, len(b.excluded), b.nIdentify))


main(int(sys.argv[1]) if len(sys.argv) > 1 else 400)
