"""scripts/reproduce's run times, from its catalogue (dem.catalogue): the full rebuild and each study's."""
from .. import catalogue


def _hours():
    return '%d' % round(catalogue.full_rebuild_hours())


NUMBERS = {'rebuild.hours': _hours}
# each study's full-size run time as --list gives it ('7 min'): rebuild.time.<study>
NUMBERS.update({'rebuild.time.%s' % name: (lambda name=name: catalogue.STUDIES[name][2]) for name in catalogue.STUDIES})
