"""2D biaxial test of a disk packing: axial compression by rigid platens, lateral stress sigma3 held either by
a flexible membrane (BoundaryPressure on the identified left and right sides) or by rigid side walls.

Both set-ups start from the same packing (isotropic compaction in YADE's periodic cell at sigma3, cut to a
rectangle) and share everything but the lateral boundary:
  membrane   BoundaryPressure(pressure=sigma3, segments=['left', 'right']) on the contour of a
             BoundaryIdentifier split by its corners (segmentMode 'corners', see below): the membrane follows
             every bulge and lets a shear band cross the side.
  walls      two frictionless rigid walls, each a piston free in x, pushed by the force that puts sigma3 on the
             sample (sigma3 t A / (wall gap - d), A the contour area, updated every 10 steps): the sides stay
             straight and vertical.
Platens: two frictionless rigid walls moved towards each other at the axial strain rate set by the inertial number
I = rate * d * sqrt(rho / sigma3) (d the mean diameter). The identifier splits the contour by its corners
(segmentMode 'corners'): the whole end surfaces, touching the platen or in a hollow under it, are the top and
bottom segments, and the membrane acts on the left and right ones only. (Splitting by contact with the platens,
segmentMode 'drivenLayers', fails here: a flat wall touches a cut packing's rough end at a few disks only, the rest
of the end surface falls into the sides, and the membrane there adds 20-50 % of sigma3 to the axial stress of a
400-disk sample. Platens made of the end disks, glued, restrain the rest laterally with their bumps: the Love-Weber
lateral stress under load is 27-60 % above sigma3. Both measured by
studies/benchmarks/bench_biaxial_platens.py, table biaxial-platens-2026-12-21.txt.)
Stresses, compression positive: sigma1 and sigma3 are the principal values of the Love-Weber average of the
disk-disk contacts over the contour's area times t (t = d, the thickness), the stress the material carries,
measured the same way in both set-ups. Recorded too: platenStress (the platens' mean force over the sample's
width times t, what a laboratory reads; with the membrane it is below the Love-Weber axial stress by the
membrane's share at the rounded corners, where its pressure has a vertical component) and lateralStress (the
membrane's pressure, or the walls' force over the height times t). The volumetric strain is -(A - A0) / A0 of the contour area A, the same measure in
both set-ups.

Functions: build(...) makes the scene and returns a Test; Test.record() one row of the series; Test.snapshot()
the disks' state. run_biaxial.py is the command-line driver.
"""
import math

import numpy as np
from yade import O, utils
from yade import Vector3
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, BoundaryIdentifier, BoundaryPressure, ForceResetter,
                          FrictMat, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, InsertionSortCollider,
                          InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator, PyRunner)

from dem import shear_box

from dem import packing
from dem import runners

SETUPS = ('membrane', 'walls')


class Test:
    """A built biaxial test: ids, walls, engines and the measurement functions."""

    def __init__(self, setup, ids, thickness, sigma3, rate, walls, identifier, membrane):
        self.setup, self.ids, self.t, self.sigma3, self.rate = setup, ids, thickness, sigma3, rate
        self.walls, self.bi, self.membrane = walls, identifier, membrane
        self.area0 = self.height0 = None
        self.mean_r = float(np.mean([O.bodies[i].shape.radius for i in ids]))
        self.ref = None  # reference positions for the displacement field

    def platen_gap(self):
        """Distance between the two platens [m]."""
        return O.bodies[self.walls['top']].state.pos[1] - O.bodies[self.walls['bottom']].state.pos[1]

    def wall_force(self, name):
        """Magnitude of the contact forces on wall `name` [N] (summed from its interactions)."""
        f = Vector3.Zero
        for i in O.bodies[self.walls[name]].intrs():
            if i.isReal:
                f = f + i.phys.normalForce + i.phys.shearForce
        return f.norm()

    def platen_stress(self):
        """sigma1: the two platens' mean contact force over the sample's width times t [Pa], compression > 0;
        width = the contour's area over its height (platen gap less d: the contour runs through centres)."""
        return 0.5 * (self.wall_force('top') + self.wall_force('bottom')) / (self.centre_width() * self.t)

    def lateral_stress(self):
        """sigma3 as the boundary applies it [Pa]: the membrane's pressure, or the mean of the two walls' contact
        forces over the height of the centre polygon (its area over the wall gap less d) times t."""
        if self.setup == 'membrane':
            return self.sigma3
        gap = O.bodies[self.walls['right']].state.pos[0] - O.bodies[self.walls['left']].state.pos[0] - 2 * self.mean_r
        return 0.5 * (self.wall_force('left') + self.wall_force('right')) / (self.t * self.bi.area / gap)

    def centre_width(self):
        """Mean width of the polygon of the disks' centres [m]: its area over its height (platen gap less d)."""
        return self.bi.area / max(self.platen_gap() - 2 * self.mean_r, 1e-300)

    def set_platens(self, rate):
        """Platens approach each other at the axial strain rate `rate` [1/s] (negative: apart)."""
        h = self.platen_gap()
        O.bodies[self.walls['top']].state.vel = (0, -0.5 * rate * h, 0)
        O.bodies[self.walls['bottom']].state.vel = (0, 0.5 * rate * h, 0)

    def consolidate(self, tolerance=0.02, checks=5, chunk=50, max_steps=200000, verbose=True):
        """Servo the platens until their stress (platen_stress) is within `tolerance` of sigma3 for
        `checks` chunks of `chunk` steps in a row (the cut packing's rough ends and sides need to settle against the
        platens, membrane or walls); then stops the platens. Raises RuntimeError if it does not settle within max_steps."""
        done, start = 0, O.iter
        while done < checks:
            if O.iter - start > max_steps:
                raise RuntimeError('biaxial consolidation did not settle within %d steps (platen stress %.4g Pa, '
                                   'target %.4g)' % (max_steps, self.platen_stress(), self.sigma3))
            self.bi.identify()
            err = self.platen_stress() / self.sigma3 - 1
            done = done + 1 if abs(err) < tolerance and utils.unbalancedForce() < 0.05 else 0
            # strain rate proportional to the deficit, at most the test's
            self.set_platens(max(-1.0, min(1.0, -2 * err)) * self.rate)
            shear_box.run_to_stop(chunk)
        self.set_platens(0.0)
        if verbose:
            s = self.stress()
            print('biaxial [%s]: consolidated in %d steps: sigma_yy %.4g Pa, sigma_xx %.4g Pa, platens %.4g Pa'
                  % (self.setup, O.iter - start, s[1, 1], s[0, 0], self.platen_stress()), flush=True)

    def stress(self):
        """Love-Weber stress of the disk-disk contacts over the contour area times t [Pa], compression > 0."""
        s = np.zeros((2, 2))
        for i in O.interactions:
            if not i.isReal or i.id1 not in self.idset or i.id2 not in self.idset:
                continue
            f = i.phys.normalForce + i.phys.shearForce
            b = O.bodies[i.id2].state.pos - O.bodies[i.id1].state.pos
            s += np.outer((f[0], f[1]), (b[0], b[1]))
        return s / (self.bi.area * self.t)

    @property
    def idset(self):
        if not hasattr(self, '_idset'):
            self._idset = set(self.ids)
        return self._idset

    def record(self):
        """One row of series.csv at the current state (identifies the contour first)."""
        self.bi.identify()
        if self.area0 is None:
            self.area0, self.height0 = self.bi.area, self.platen_gap()
        s = self.stress()
        h = self.platen_gap()
        s3, s1 = np.linalg.eigvalsh(0.5 * (s + s.T))  # principal stresses, ascending
        width = self.centre_width()
        return dict(axialStrain=1 - h / self.height0, volumetricStrain=-(self.bi.area - self.area0) / self.area0,
                    sigma1=s1, sigma3=s3,
                    mobilisedFriction=(s1 - s3) / (s1 + s3) if s1 + s3 > 0 else float('nan'),
                    stressRatio=s1 / s3 if s3 > 0 else float('nan'),
                    loveWeberXX=s[0, 0], loveWeberYY=s[1, 1], loveWeberXY=s[0, 1],
                    platenStress=self.platen_stress(), lateralStress=self.lateral_stress(),
                    width=width, height=h, area=self.bi.area,
                    boundaryStatus=self.bi.status, nBoundary=len(self.bi.boundary), nDetached=len(self.bi.detached),
                    unbalancedForce=utils.unbalancedForce(), iter=O.iter)

    def snapshot(self):
        """Per-disk rows: id, x, y, r, rotation [rad] about z, displacement since the reference [m]."""
        rows = []
        for i in self.ids:
            st = O.bodies[i].state
            axis, angle = st.ori.toAxisAngle()
            rot = angle * axis[2]  # disks turn about z only
            x0, y0 = self.ref[i] if self.ref else (st.pos[0], st.pos[1])
            rows.append(dict(id=i, x=st.pos[0], y=st.pos[1], r=O.bodies[i].shape.radius, rotation=rot,
                             ux=st.pos[0] - x0, uy=st.pos[1] - y0))
        return rows

    def set_reference(self):
        self.ref = {i: (O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]) for i in self.ids}


def build(setup, comp, inertial=1e-3, friction=0.5, damping=0.2, iter_period=20, tolerance_in_radii=0.3):
    """The biaxial test on the packing of packing.compact_periodic (`comp`), left in the periodic cell.

    setup: 'membrane' or 'walls'; inertial: I of the axial compression [-]; friction: disks' friction
    coefficient [-] (platens and side walls are frictionless); damping: NewtonIntegrator's local damping [-];
    iter_period: steps between identifications [-]; tolerance_in_radii: the identifier's relativeTolerance [-].
    """
    if setup not in SETUPS:
        raise ValueError('setup must be one of %s, got %r' % (', '.join(SETUPS), setup))
    if not inertial > 0:
        raise ValueError('inertial must be > 0, got %r' % inertial)
    sigma3, t = comp['pressure'], comp['thickness']
    ids = comp['ids']
    shear_box.to_box(ids)
    grains = O.bodies[ids[0]].material
    grains.frictionAngle = math.atan(friction)
    smooth = O.materials.append(FrictMat(young=grains.young, poisson=grains.poisson, density=grains.density,
                                         frictionAngle=0.0, label='smooth'))
    xs = [O.bodies[i].state.pos[0] for i in ids]
    ys = [O.bodies[i].state.pos[1] for i in ids]
    rs = [O.bodies[i].shape.radius for i in ids]
    d = 2 * float(np.mean(rs))
    walls = {}
    for name, pos, axis in (('bottom', min(y - r for y, r in zip(ys, rs)), 1), ('top', max(y + r for y, r in zip(ys, rs)), 1)):
        walls[name] = O.bodies.append(utils.wall(pos, axis=axis, material=smooth))
    if setup == 'walls':
        col_mass = sum(O.bodies[i].state.mass for i in ids) / math.sqrt(len(ids))
        for name, x in (('left', min(a - r for a, r in zip(xs, rs))), ('right', max(a + r for a, r in zip(xs, rs)))):
            b = utils.wall(x, axis=0, material=smooth)
            b.state.blockedDOFs = 'yzXYZ'  # a piston free in x; the platens slide along it
            b.state.mass = col_mass
            b.state.inertia = (1, 1, 1)
            b.dynamic = True
            walls[name] = O.bodies.append(b)
    rate = inertial / d * math.sqrt(sigma3 / grains.density)
    bi = BoundaryIdentifier(relativeTolerance=tolerance_in_radii, method='mostRight', fallback='smallestDeviation',
                            segmentMode='corners', iterPeriod=iter_period, initRun=True, label='identifier')
    membrane = None
    middle = [bi]
    if setup == 'membrane':
        membrane = BoundaryPressure(identifier=bi, pressure=sigma3, thickness=t, segments=['left', 'right'],
                                    label='membrane')
        middle.append(membrane)
    O.engines = [ForceResetter(),
                 InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])] \
        + middle + [NewtonIntegrator(damping=damping, gravity=(0, 0, 0), label='newton')]
    test = Test(setup, ids, t, sigma3, rate, walls, bi, membrane)
    if setup == 'walls':
        # the pistons' force follows the sample's height: the force whose Love-Weber share over the contour area is sigma3: sigma3 t A / (wall gap - d)
        def pistons():
            gap = O.bodies[walls['right']].state.pos[0] - O.bodies[walls['left']].state.pos[0] - 2 * test.mean_r
            f = sigma3 * t * test.bi.area / gap
            O.forces.setPermF(walls['left'], (f, 0, 0))
            O.forces.setPermF(walls['right'], (-f, 0, 0))
        # from the first step on (the force container holds the new walls only once a step has run)
        O.engines = O.engines + [PyRunner(command=runners.command(pistons), iterPeriod=10, initRun=True)]
    bi.identify()
    return test
