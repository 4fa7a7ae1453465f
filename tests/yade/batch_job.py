# A job for the yade-batch test: identifies the boundary of a 5x4 lattice with the table's method.
from yade import utils
from yade.utils import readParamsFromTable
readParamsFromTable(method='mostRight', noTableOk=True)
from yade.params.table import method
for j in range(4):
    for i in range(5):
        O.bodies.append(utils.sphere((2.0 * i, 2.0 * j, 0), 1.0))
bi = BoundaryIdentifier(method=method, neighbourTolerance=0.1)
bi.identify()
open('result-%s.txt' % method, 'w').write('%s %s %d\n' % (method, bi.status, len(bi.boundary)))
