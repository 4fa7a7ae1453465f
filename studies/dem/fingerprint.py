"""Behavioural fingerprints: what a study's quick run computes, in a few numbers per table column.

A study's quick run (``scripts/reproduce --quick STUDY``: fixed seeds, one thread per YADE run) writes the same
tables at every commit whose code behaves the same. Its fingerprint is, for each CSV output of the quick run (the
study's listed outputs, dem.catalogue), the row count and per column: for numbers the count, mean, standard
deviation, smallest and largest value; for text the number of distinct values and a hash of the sorted values.
Columns that measure the machine rather than the physics (wall and CPU seconds, dates, commits, and the
speed-accuracy study's Pareto front, which is drawn on CPU seconds) are left out, and
so are the rows of a tidy table (one with a `quantity` column) whose quantity is such a measure (the comparison's
cpuSecondsPerStrain).

Two fingerprints match when they have the same tables, columns and row counts, equal text hashes, and every
number within ``RTOL`` of the committed one (relative, with ``ATOL`` for values near zero). YADE's runs on one
thread repeat bit for bit on this machine kind, so a match within 1e-6 says the behaviour is unchanged, and any
change of what is computed (a force, a servo's gain, a packing) moves several columns by far more.

The committed fingerprint of a study is ``studies/results/<study>/fingerprint.json``.
"""
import fnmatch
import glob
import hashlib
import json
import math
import os
import re

import pandas as pd

RTOL = 1e-6
ATOL = 1e-12
# columns that measure the machine or the clock, not the physics: never fingerprinted
MACHINE_COLUMNS = re.compile(r'(?i)(seconds|^cpu|wall|date|elapsed|machine|commit|^host|^returncode$|^path$|^folder$'
                             r'|^pareto$)')  # pareto: the speed-accuracy front, drawn on CPU seconds
FILE = 'fingerprint.json'
STATS = ('n', 'mean', 'std', 'min', 'max')


def _text_hash(values):
    return hashlib.sha1('\n'.join(sorted(str(v) for v in values)).encode()).hexdigest()[:16]


def _num(x):
    x = float(x)
    return None if math.isnan(x) else x


def table_print(df):
    """{'rows': n, 'columns': {name: stats}} of a table (a pandas DataFrame); see the module's docstring."""
    if 'quantity' in df.columns:  # a tidy table: a row per quantity, whose name says what its values measure
        df = df[~df['quantity'].astype(str).map(lambda q: bool(MACHINE_COLUMNS.search(q)))]
    cols = {}
    for c in df.columns:
        if MACHINE_COLUMNS.search(str(c)):
            continue
        s = df[c]
        if pd.api.types.is_bool_dtype(s):
            s = s.astype(int)
        if pd.api.types.is_numeric_dtype(s):
            v = s.dropna()
            cols[str(c)] = dict(n=int(v.size), mean=_num(v.mean()) if v.size else None,
                                std=_num(v.std(ddof=0)) if v.size else None,
                                min=_num(v.min()) if v.size else None, max=_num(v.max()) if v.size else None)
        else:
            v = s.dropna()
            cols[str(c)] = dict(n=int(v.size), distinct=int(v.nunique()), hash=_text_hash(v))
    return dict(rows=int(len(df)), columns=cols)


def tables_of(folder, outputs):
    """The CSV files of a study's folder that its listed outputs name (patterns relative to the folder, '*' within
    one path part), as sorted relative paths."""
    found = set()
    for pattern in outputs:
        if not pattern.endswith('.csv'):
            continue
        for p in glob.glob(os.path.join(folder, pattern)):
            rel = os.path.relpath(p, folder)
            if fnmatch.fnmatchcase(rel, pattern):
                found.add(rel)
    return sorted(found)


def study_print(folder, outputs):
    """The fingerprint of a study's run folder: {'tables': {relative path: table_print}}."""
    tables = {}
    for rel in tables_of(folder, outputs):
        try:
            df = pd.read_csv(os.path.join(folder, rel), comment='#')
        except pd.errors.EmptyDataError:
            df = pd.DataFrame()
        tables[rel] = table_print(df)
    return dict(tables=tables)


def _close(a, b, rtol, atol):
    if a is None or b is None:
        return a is None and b is None
    if a == b:  # infinities too (a run that blew up records inf)
        return True
    return abs(a - b) <= atol + rtol * max(abs(a), abs(b))


def differences(expected, actual, rtol=RTOL, atol=ATOL):
    """Where the fingerprint `actual` differs from `expected`, in table order, each a line 'TABLE: what differs'
    (a table or column missing or added, a row count, a column's statistic with both values). [] if they match."""
    out = []
    et, at = expected.get('tables', {}), actual.get('tables', {})
    for rel in sorted(set(et) | set(at)):
        if rel not in at:
            out.append('%s: not written by the quick run' % rel)
            continue
        if rel not in et:
            out.append('%s: a new table, not in the committed fingerprint' % rel)
            continue
        e, a = et[rel], at[rel]
        if e['rows'] != a['rows']:
            out.append('%s: %d rows, committed %d' % (rel, a['rows'], e['rows']))
        for col in list(e['columns']) + [c for c in a['columns'] if c not in e['columns']]:
            if col not in a['columns']:
                out.append('%s: column %s missing' % (rel, col))
            elif col not in e['columns']:
                out.append('%s: column %s is new' % (rel, col))
            else:
                ec, ac = e['columns'][col], a['columns'][col]
                if 'hash' in ec or 'hash' in ac:
                    if ec.get('hash') != ac.get('hash'):
                        out.append('%s: column %s: its text values differ (%s distinct, committed %s)'
                                   % (rel, col, ac.get('distinct'), ec.get('distinct')))
                    continue
                for stat in STATS:
                    if not _close(ec.get(stat), ac.get(stat), rtol, atol):
                        out.append('%s: column %s: %s %r, committed %r' % (rel, col, stat, ac.get(stat), ec.get(stat)))
                        break
    return out


def load(path):
    with open(path) as f:
        return json.load(f)


def save(path, fingerprint, **about):
    """Write a fingerprint with the facts that say where it came from (commit, machine, command), and the tolerance
    it is compared with."""
    data = dict(about, rtol=RTOL, atol=ATOL, **fingerprint)
    with open(path, 'w') as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write('\n')
