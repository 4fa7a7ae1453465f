# A job for the sweep tests: OUT_DIR KEY=VALUE...; writes its parameters, appends its name to the sweep's
# starts.log (so a test can count how often each line ran), sleeps, and fails on request.
import os
import sys
import time

from yade.utils import readParamsFromTable
readParamsFromTable(value=0, sleep=0.0, fail=0, noTableOk=True)
import yade.params.table as P
from dem import cli
cli.apply_overrides(P, sys.argv[2:])
out = sys.argv[1]
with open(os.path.join(os.path.dirname(out), 'starts.log'), 'a') as f:
    f.write(os.path.basename(out) + '\n')
time.sleep(P.sleep)
if P.fail:
    raise RuntimeError('failing on request')
open(os.path.join(out, 'result.txt'), 'w').write('%g\n' % (P.value * 2))
