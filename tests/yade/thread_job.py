# A job for the thread test: runs both engines on fixed scenes and prints their results as JSON.
# Contact-free, so that the whole result is the engines' (YADE's contact loop sums in thread order).
import json
from yade import utils
from dem.scenes import two_columns
left, right = two_columns(15, seed=7)
for j in range(5):
    for i in range(7):
        b = utils.sphere((100.0 + 2.0 * i + (j % 2), 1.8 * j, 0), 1.0)
        b.state.blockedDOFs = 'zXY'
        O.bodies.append(b)
bi = BoundaryIdentifier(method='smallestDeviation', fallback='mostRight', neighbourTolerance=0.3, iterPeriod=7, initRun=True)
wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, positionStiffness=0.01, vertical=True)
O.engines = [ForceResetter(), bi, wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
O.dt = 1e-4
O.run(300, True)
print('RESULT ' + json.dumps(dict(threads=yade.config.openmp if hasattr(yade.config, 'openmp') else None,
      boundary=list(bi.boundary), status=bi.status, work=wp.work, width=wp.width,
      pos=[list(O.bodies[i].state.pos) for i in left + right], vel=[list(O.bodies[i].state.vel) for i in left + right])))
