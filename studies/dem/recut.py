"""Re-cut of the weak-periodic box: the material's counterpart of the periodic cell's flip.

The box's material is one period of a layer that repeats along x with the period P of
WeakPeriodicEngine (the images of its sides). Under shear its top drifts one way and its bottom the
other, so the seam (its left and right sides) tilts with the layer; without a re-cut the box thins
across the seam like L/sqrt(1 + strain^2) and falls apart. A re-cut picks another representative of
the same periodic material: when a disk of the box lies beyond the vertical lines xc +- P/2 by more
than `overhang` (a corner overhangs the seam), every free disk beyond those lines moves by -+P to the
other side, where its image already is. Nothing else changes: velocities, spins and every contact's
history are kept, so the total momentum and the forces are those of the same material.

Contacts. A pair (l, r) in which l touches r shifted by m P is a direct contact (m = 0) or a seam
pair (m = -1: l on the left side, r's image at x - P). Moving the disks by s_l P and s_r P changes m
to m + s_l - s_r (new_offset): a direct contact whose disks end on opposite sides becomes a seam pair,
a seam pair whose disks end on one side becomes a direct contact, each with its normal, tangential
force, stiffnesses and overlap. Contacts of a moved disk with a driven layer go to the layer disk one
period away (each layer disk has such a partner: the layers are two periods long). Between re-cuts no
particle crosses.

The offset arithmetic (new_offset, shifts) is plain numpy; apply() runs under YADE.
"""
import numpy as np


def shifts(x, xc, period, overhang):
    """Per disk, the shift in periods (-1, 0 or +1) of a re-cut of disks at x [m] (array): all zero unless
    some disk lies more than `overhang` [m] beyond the lines xc +- period/2; then -1 for every disk right of
    xc + period/2 and +1 for every disk left of xc - period/2 (the re-cut straightens the seam there)."""
    x = np.asarray(x, dtype=float)
    if not (period > 0 and overhang >= 0):
        raise ValueError('period must be > 0 and overhang >= 0 [m], got %r, %r' % (period, overhang))
    if not np.isfinite(x).all():
        raise ValueError('non-finite x position among %d disks' % len(x))
    d = x - xc
    s = np.zeros(len(x), dtype=int)
    if len(x) and np.abs(d).max() > 0.5 * period + overhang:
        s[d > 0.5 * period] = -1
        s[d < -0.5 * period] = 1
    return s


def new_offset(m, s_left, s_right):
    """The image offset of a pair after a re-cut: l touched r + m P; after moving l by s_left P and r by
    s_right P, l touches r + (m + s_left - s_right) P. 0: a direct contact; -1: a seam pair with l on the
    left; +1: a seam pair with r on the left. |result| > 1 cannot happen in a material one period wide."""
    out = m + s_left - s_right
    if abs(out) > 1:
        raise ValueError('a pair cannot end %d periods apart (offset %d, shifts %d, %d)' % (out, m, s_left, s_right))
    return out


def apply(drive, wp, bi, s, collider=None):
    """Moves the free disks of `drive` (dem.shear_box.Drive) by s[k] * wp.period along x (s from shifts, in
    the order of drive.free), hands every affected contact over with its history, and re-identifies the
    boundary (bi.identify()). Call between steps or from a PyRunner placed before ForceResetter. Returns
    dict(moved, toLeft, toRight, seamToDirect, directToSeam, layerContacts, layerLost)."""
    from yade import O, utils, Vector3
    P = wp.period
    shift = {i: int(k) for i, k in zip(drive.free, s) if k}
    if not shift:
        return dict(moved=[], toLeft=0, toRight=0, seamToDirect=0, directToSeam=0, layerContacts=0, layerLost=0)
    sh = lambda i: shift.get(i, 0)  # noqa: E731
    free = set(drive.free)
    # 1. seam pairs: keep, swap roles, or become direct contacts
    seam, direct = [], []
    for (l, r, nx, ny, fsx, fsy, kn, ks, tp, un) in wp.seamState():
        m = new_offset(-1, sh(l), sh(r))
        if m == -1:
            seam.append((l, r, nx, ny, fsx, fsy, kn, ks, tp, un))
        elif m == 1:  # r is now the left disk: the normal and the force on the right disk's image flip
            seam.append((r, l, -nx, -ny, -fsx, -fsy, kn, ks, tp, un))
        else:
            direct.append((l, r, Vector3(fsx, fsy, 0), Vector3(nx, ny, 0)))  # tangential force on r, normal from l to r
    n_seam_to_direct = len(direct)
    # 2. the moved disks' direct contacts: to the seam (free neighbours left behind) or to a layer partner
    layer, done = [], set()
    n_direct_to_seam = layer_lost = 0
    for a in shift:
        for i in O.interactions.withBody(a):
            b = i.id2 if i.id1 == a else i.id1
            key = (min(a, b), max(a, b))
            if key in done:
                continue
            done.add(key)
            if not i.isReal:
                continue
            if b in free:
                m = new_offset(0, sh(i.id1), sh(i.id2))
                if m == 0:
                    continue  # moved together: stays a direct contact
                n, fs = i.geom.normal, i.phys.shearForce  # from id1 to id2; shear force on id2
                if m == -1:
                    seam.append((i.id1, i.id2, n[0], n[1], fs[0], fs[1], i.phys.kn, i.phys.ks,
                                 i.phys.tangensOfFrictionAngle, i.geom.penetrationDepth))
                else:
                    seam.append((i.id2, i.id1, -n[0], -n[1], -fs[0], -fs[1], i.phys.kn, i.phys.ks,
                                 i.phys.tangensOfFrictionAngle, i.geom.penetrationDepth))
                n_direct_to_seam += 1
            elif b in drive.partner:
                # the tangential force on the layer disk, carried to its partner one period away
                sign = 1 if i.id2 == b else -1
                layer.append((a, b, drive.partner[b], Vector3(i.phys.shearForce) * sign, Vector3(i.geom.normal) * sign))
            else:
                continue  # a wall or another body: the collider makes the new contacts afresh
            O.interactions.erase(i.id1, i.id2)
    # 3. move, then create the direct contacts with their history
    for a, k in shift.items():
        st = O.bodies[a].state
        st.pos = st.pos + Vector3(k * P, 0, 0)
        drive.shifted[a] = drive.shifted.get(a, 0.0) + k * P
    for a, b, pb, f, n in layer:
        pos_a, pos_pb = O.bodies[a].state.pos, O.bodies[pb].state.pos
        gap = (pos_a - pos_pb).norm() - O.bodies[a].shape.radius - O.bodies[pb].shape.radius
        if gap > 0 or O.interactions.has(a, pb):
            layer_lost += 1  # the partner is not where the image is (a layer wrap in between): made afresh
            continue
        direct.append((a, pb, f, n))
    for l, r, f, n in direct:
        if O.interactions.has(l, r) and O.interactions[l, r].isReal:
            continue
        if O.interactions.has(l, r):
            O.interactions.erase(l, r)
        i = utils.createInteraction(l, r)
        sign = 1 if i.id2 == r else -1
        i.phys.shearForce = f * sign
        # the last step's normal: the next step rotates the tangential force to the new normal, as the
        # contact's own history would have
        i.geom.normal = n * sign
    wp.setSeamState(seam)
    if collider is not None:
        collider.doSort = True  # the moved disks' bounds jumped by a period
    bi.identify()
    bi.iterLast = O.iter  # its period restarts from this identification
    return dict(moved=sorted(shift), toLeft=sum(1 for k in shift.values() if k < 0), toRight=sum(1 for k in shift.values() if k > 0),
                seamToDirect=n_seam_to_direct, directToSeam=n_direct_to_seam, layerContacts=len(layer) - layer_lost,
                layerLost=layer_lost)
