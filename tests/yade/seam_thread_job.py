# A job for the thread test of the contact coupling: two columns of 300 disks each, coupled by contacts across the
# seam only (no contact loop, whose sums depend on the thread order), so that the whole result is the engine's and
# its layers are long enough (at least 256 disks) to be read on the OpenMP threads.
import json
from dem.scenes import seam_columns
mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, frictionAngle=0.5, density=2600))
period = 0.05
left, right = seam_columns(300, period, (mat, mat))
ids = left + right
wp = WeakPeriodicEngine(coupling='contact', leftIds=left, rightIds=right, period=period, layerDepth=0)
O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
O.dt = 1e-6
O.step()
first = wp.nSeamContacts  # the columns overlap each other's images at the start, then push apart
O.run(299, True)
print('RESULT ' + json.dumps(dict(contacts=first, layer=len(wp.leftLayer), seamForce=list(wp.seamForce),
      pos=[list(O.bodies[i].state.pos) for i in ids], vel=[list(O.bodies[i].state.vel) for i in ids])))
