"""Scene builders shared by the studies and the tests (run under YADE: scripts/yade-ext, or Debian's
python3.11 after ``import yade``).

Units are SI: lengths in metres, densities in kg/m^3, stiffness (Young's modulus) in Pa, time in s.
Masses are those of spheres (YADE's convention), not of disks.
"""
import math
import random

from yade import O, utils
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Box_Aabb,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ig2_Box_Sphere_ScGeom,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator, FrictMat)


def _check_positive(**kw):
    for name, value in kw.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError("%s must be a finite number > 0, got %r" % (name, value))


def settled_packing(n=400, radius=1e-3, polydispersity=0.2, width_in_radii=None, seed=1,
                    young=5e6, density=2600.0, friction=0.5, damping=0.4, max_iter=100000,
                    unbalanced=0.05, settle_speed_factor=0.02, verbose=False):
    """Deposit ``n`` disks under gravity in a box open at the top, in the x-y plane, and let them settle.

    radius          mean radius [m]; radii uniform in radius*(1 +- polydispersity) [-]
    width_in_radii  inner width of the box in mean radii (default: about square packing)
    young, density, friction   FrictMat parameters [Pa], [kg/m^3], [-] (friction angle = atan(friction))
    damping         NewtonIntegrator damping [-]
    unbalanced, settle_speed_factor   settled when the unbalanced force is below ``unbalanced`` [-] and
                    every disk is slower than settle_speed_factor*sqrt(g*radius) [m/s]; or after max_iter steps
    Returns (sphere_ids, wall_ids). O is reset; O.engines hold the plain DEM loop.
    Motion is 2D: blockedDOFs 'zXY' on every disk. Reproducible from ``seed`` (one thread).
    """
    _check_positive(n=n, radius=radius, young=young, density=density, max_iter=max_iter)
    if not 0 <= polydispersity < 1:
        raise ValueError("polydispersity must be in [0, 1), got %r" % polydispersity)
    rng = random.Random(seed)
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density,
                                      frictionAngle=math.atan(friction)))
    cols = int(width_in_radii / 2.2) if width_in_radii else max(2, int(round(math.sqrt(n))))
    spacing = 2.2 * radius * (1 + polydispersity)
    width = cols * spacing
    rows = int(math.ceil(n / cols))
    height = rows * spacing
    thick = radius
    walls = [
        O.bodies.append(utils.box((width / 2, -thick, 0), (width / 2 + 2 * thick, thick, 2 * radius), fixed=True, material=mat)),
        O.bodies.append(utils.box((-thick, height, 0), (thick, height + thick, 2 * radius), fixed=True, material=mat)),
        O.bodies.append(utils.box((width + thick, height, 0), (thick, height + thick, 2 * radius), fixed=True, material=mat)),
    ]
    ids = []
    for k in range(n):
        i, j = k % cols, k // cols
        r = radius * (1 + polydispersity * (2 * rng.random() - 1))
        # staggered rows plus jitter, so that falling disks interlock instead of stacking in columns
        x = (i + 0.5 + 0.5 * (j % 2)) * spacing * cols / (cols + 0.5) + 0.2 * radius * (2 * rng.random() - 1)
        y = (j + 0.5) * spacing
        b = utils.sphere((x, y, 0), r, material=mat)
        b.state.blockedDOFs = 'zXY'
        ids.append(O.bodies.append(b))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(gravity=(0, -9.81, 0), damping=damping, label='newton'),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    chunk = 2000
    while O.iter < max_iter:
        O.run(chunk, True)
        ub = utils.unbalancedForce()
        vmax = max(O.bodies[i].state.vel.norm() for i in ids)
        if verbose:
            print("settling: iter %d, unbalanced force %.3g, max speed %.3g m/s" % (O.iter, ub, vmax), flush=True)
        # free fall has a small unbalanced force too: also require the disks to be nearly at rest
        if ub < unbalanced and vmax < settle_speed_factor * math.sqrt(9.81 * radius):
            break
    return ids, walls


def mean_radius(ids):
    return sum(O.bodies[i].shape.radius for i in ids) / len(ids)


def two_columns(n=10, gap=2.5, width=20.0, radius=1.0, left_vel=1.0, right_vel=-1.0, seed=None):
    """Two columns of n disks [m] with no contacts (centres `gap` apart vertically, columns `width` apart),
    horizontal velocities left_vel and right_vel [m/s]. With `seed`, heights are jittered and radii vary
    by +-30 % so that the sides are not mirror images. Returns (left_ids, right_ids)."""
    rng = random.Random(seed)
    left, right = [], []
    for side, x, v, ids in ((0, 0.0, left_vel, left), (1, width, right_vel, right)):
        for k in range(n):
            y = k * gap + (rng.uniform(-0.4, 0.4) if seed is not None else 0.0) + (0.5 * gap * side if seed is not None else 0.0)
            r = radius * (rng.uniform(0.7, 1.0) if seed is not None else 1.0)
            b = utils.sphere((x, y, 0), r)
            b.state.blockedDOFs = 'zXY'
            b.state.vel = (v, 0, 0)
            ids.append(O.bodies.append(b))
    return left, right


def seam_columns(n, period, materials):
    """Two interleaved columns of n disks of 1 mm radius, 2.1 mm apart vertically, the right one at x = period +
    1.8 mm, so that each overlaps the other's images across a seam of that period [m]; small varied velocities
    [m/s], no contact between them directly. materials: (left, right) material ids or objects. Returns (left_ids,
    right_ids)."""
    ids = []
    for k in range(n):
        for x, mat in ((0.0, materials[0]), (period + 1.8e-3, materials[1])):
            b = utils.sphere((x + 1e-4 * (k % 3), 2.1e-3 * k, 0), 1e-3, material=mat)
            b.state.blockedDOFs = 'zXY'
            b.state.vel = (0.01 * (k % 2), 0.02 * (k % 3 - 1), 0)
            ids.append(O.bodies.append(b))
    return ids[0::2], ids[1::2]
