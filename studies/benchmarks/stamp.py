"""The header facts a measurement in studies/benchmarks/ records: the commit, whether the measured code differs
from it (dem.gitinfo), and the machine. Needs studies/ on the path (for dem)."""
import os
import platform

from dem import gitinfo

ROOT = gitinfo.ROOT


def commit(paths=('yade_ext', 'studies', 'scripts')):
    """HEAD's short hash, with ' (work tree modified)' when a tracked file under `paths` (the code the measurement
    runs) differs from it; untracked files, such as a new table, do not count. 'unknown' outside a checkout."""
    head = gitinfo.head(short=True) or 'unknown'
    if gitinfo.dirty(paths):
        head += ' (work tree modified)'
    return head


def machine():
    """'N cores, <CPU model>'."""
    cpu = next((l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')),
               platform.processor())
    return '%d cores, %s' % (os.cpu_count(), cpu)


def write_table(name, head, rows, digits=1):
    """Write studies/benchmarks/<name>-<YYYY-MM-DD>.txt: `head` (a '# ...' line: what was measured, date, commit,
    machine) and the table of `rows` (dicts), which pandas reads with comment='#', sep=r'\\s+'; print both and
    return the path."""
    import time
    import pandas as pd
    table = pd.DataFrame(rows).to_string(index=False, float_format=lambda v: '%.*f' % (digits, v))
    path = os.path.join(ROOT, 'studies', 'benchmarks', '%s-%s.txt' % (name, time.strftime('%Y-%m-%d')))
    with open(path, 'w') as f:
        f.write(head + table + '\n')
    print(head + table)
    print('wrote', path)
    return path
