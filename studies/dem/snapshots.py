"""Snapshot writer shared by the studies: the state that the figure scripts draw, as tidy CSV.

particles.csv  id, x, y, r [m], vx, vy [m/s], spin [rad/s]
boundary.csv   method, role, position, id   (role: contour, left, bottom, right, top, excluded;
               'method' is the label under which a BoundaryIdentifier result was stored)
summary.csv    one row per label: status, usedMethod and the sizes of each list
"""
import os

from yade import O


def write(out, ids, identifiers, seconds=None, extra_roles=None):
    """identifiers: {label: BoundaryIdentifier}; seconds: optional {label: time of identify() [s]};
    extra_roles: optional {label: {role: ids}} written as more boundary.csv rows (e.g. driven layers)."""
    with open(os.path.join(out, 'particles.csv'), 'w') as f:
        f.write('id,x,y,r,vx,vy,spin\n')
        for i in ids:
            b = O.bodies[i]
            if b is None:
                continue
            s = b.state
            f.write('%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n' % (i, s.pos[0], s.pos[1], b.shape.radius, s.vel[0], s.vel[1], s.angVel[2]))
    rows, summary = [], []
    for label, bi in identifiers.items():
        contour = bi.boundary if bi.status == 'ok' else bi.failedContour
        for pos, i in enumerate(contour):
            rows.append((label, 'contour', pos, i))
        for seg in ('left', 'bottom', 'right', 'top', 'excluded'):
            for pos, i in enumerate(getattr(bi, seg)):
                rows.append((label, seg, pos, i))
        for role, role_ids in ((extra_roles or {}).get(label) or {}).items():
            for pos, i in enumerate(role_ids):
                rows.append((label, role, pos, i))
        summary.append((label, bi.status, bi.usedMethod, len(contour), len(bi.excluded), len(bi.detached),
                        len(bi.left), len(bi.bottom), len(bi.right), len(bi.top), (seconds or {}).get(label, float('nan'))))
    for label, roles in (extra_roles or {}).items():  # roles of a scene without an identifier (references)
        if label not in identifiers:
            rows += [(label, role, pos, i) for role, role_ids in roles.items() for pos, i in enumerate(role_ids)]
    with open(os.path.join(out, 'boundary.csv'), 'w') as f:
        f.write('method,role,position,id\n')
        f.writelines('%s,%s,%d,%d\n' % r for r in rows)
    with open(os.path.join(out, 'summary.csv'), 'w') as f:
        f.write('method,status,usedMethod,contour,excluded,detached,left,bottom,right,top,seconds\n')
        f.writelines('%s,%s,%s,%d,%d,%d,%d,%d,%d,%d,%.6g\n' % s for s in summary)
