"""Small scenes built from Python for the engine tests."""
import math

from yade import O, utils


def lattice(nx, ny, spacing=2.0, radius=1.0, hexagonal=False):
    """nx*ny disks of `radius` [m] on a square (or hexagonal) lattice; returns ids row by row."""
    ids = []
    for j in range(ny):
        for i in range(nx):
            x = i * spacing + (0.5 * spacing if hexagonal and j % 2 else 0.0)
            y = j * spacing * (math.sqrt(3) / 2 if hexagonal else 1.0)
            b = utils.sphere((x, y, 0), radius)
            b.state.blockedDOFs = 'zXY'
            ids.append(O.bodies.append(b))
    return ids


def overlapping_pairs(ids, slack=1e-12):
    """Pairs of disks whose centre distance is below the sum of their radii (minus slack) [m]."""
    bad = []
    for a in range(len(ids)):
        ba = O.bodies[ids[a]]
        for b in ids[a + 1:]:
            bb = O.bodies[b]
            d = (ba.state.pos - bb.state.pos).norm()
            if d < ba.shape.radius + bb.shape.radius - slack:
                bad.append((ids[a], b))
    return bad


def two_columns(n=10, gap=2.5, width=20.0, radius=1.0, left_vel=1.0, right_vel=-1.0, seed=None):
    """Two columns of n disks [m] with no contacts (centres `gap` apart vertically, columns `width` apart),
    horizontal velocities left_vel and right_vel [m/s]. With `seed`, heights are jittered and radii vary
    by +-30 % so that the sides are not mirror images. Returns (left_ids, right_ids)."""
    import random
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
