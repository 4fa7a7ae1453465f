"""The header facts a measurement in studies/benchmarks/ records: the commit, whether the measured code differs
from it, and the machine. Located from this file (under YADE a script's __file__ names YADE's launcher)."""
import os
import platform
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def commit(paths=('yade_ext', 'studies', 'scripts')):
    """HEAD's short hash, with ' (work tree modified)' when a tracked file under `paths` (the code the measurement
    runs) differs from it; untracked files, such as a new table, do not count. 'unknown' outside a checkout."""
    def git(*args):
        return subprocess.run(['git', '-C', ROOT] + list(args), capture_output=True, text=True).stdout.strip()
    head = git('rev-parse', '--short', 'HEAD') or 'unknown'
    if git('status', '--porcelain', '--untracked-files=no', '--', *paths):
        head += ' (work tree modified)'
    return head


def machine():
    """'N cores, <CPU model>'."""
    cpu = next((l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')),
               platform.processor())
    return '%d cores, %s' % (os.cpu_count(), cpu)
