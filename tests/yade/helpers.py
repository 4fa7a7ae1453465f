"""Small scenes built from Python for the engine tests (shared scene builders are in studies/dem/scenes.py)."""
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

