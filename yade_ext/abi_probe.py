"""The layout check that scripts/setup runs right after the build, under the installed YADE with the build's prefix
(scripts/yade-ext -n -x yade_ext/abi_probe.py): every member of YADE's classes listed in
yade_ext/engines/AbiMembers.hpp is written through YADE's own accessors and read back through the plugin's compiled
layout (BoundaryIdentifier.abiProbe()). Exit status 0 when all match, with the members checked on stdout; 1 with the
members that differ named on stderr, or when the plugin did not load."""
import sys

import yade.config
from yade import wrapper


def main():
    if not hasattr(wrapper, 'BoundaryIdentifier'):
        print('yade_ext ABI check: the plugin is not loaded in this YADE %s (no BoundaryIdentifier); run it through '
              'scripts/yade-ext' % yade.config.version, file=sys.stderr)
        return 1
    try:
        members = wrapper.BoundaryIdentifier.abiProbe()
    except (RuntimeError, ValueError) as e:
        print(e, file=sys.stderr)
        return 1
    print('yade_ext ABI check: %d members of YADE\'s classes match the running YADE %s: %s'
          % (len(members.split(', ')), yade.config.version, members))
    return 0


sys.exit(main())
