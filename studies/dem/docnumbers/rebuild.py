"""scripts/reproduce's run times, from its catalogue (dem.catalogue): the full rebuild and each study's; and the
measured time of --verify from an empty folder (studies/benchmarks/verify-<date>.txt, the newest)."""
import glob
import os

from .. import catalogue
from . import BENCHMARKS, csv


def _hours():
    return '%d' % round(catalogue.full_rebuild_hours())


def newest(pattern):
    """The repository-relative path of the newest (by the date in its name) timing table matching `pattern` in
    studies/benchmarks/; FileNotFoundError if there is none."""
    found = sorted(glob.glob(os.path.join(BENCHMARKS, pattern)))
    if not found:
        raise FileNotFoundError('no studies/benchmarks/%s: run its script' % pattern)
    return os.path.relpath(found[-1], catalogue.ROOT)


def _verify(column, scale=60.0, fmt='%.1f'):
    return lambda: fmt % (csv(newest('verify-*.txt'), sep=r'\s+').set_index('stage').loc['total', column] / scale)


NUMBERS = {'rebuild.hours': _hours,
           'rebuild.verifyMinutes': _verify('wallSeconds'),
           'rebuild.verifyCpuMinutes': _verify('cpuSeconds'),
           'rebuild.verifyFile': lambda: os.path.basename(newest('verify-*.txt'))}
# each study's full-size run time as --list gives it ('7 min'): rebuild.time.<study>
NUMBERS.update({'rebuild.time.%s' % name: (lambda name=name: catalogue.STUDIES[name][2]) for name in catalogue.STUDIES})
