"""The numbers the docs quote, each written by the pipeline from the result file it comes from.

A number in README.md or docs/*.md sits in a marked span, ``<!-- n:NAME -->0.28<!-- /n -->``; NAME is the key of
a function in one of the page modules below (``NUMBERS = {NAME: function}``), which reads the committed result and
returns the text between the markers. A page module may also give whole generated blocks, ``TABLES = {(page,
marker): function}``, each function returning the lines scripts/reproduce writes between ``<!-- marker -->`` and
``<!-- /marker -->`` of that page (README.md or docs/NAME.md). ``scripts/reproduce --docs-only`` fills every span (``fill_docs``); a test
regenerates them in memory and checks that nothing changes. Rendered Markdown hides the markers.

Page modules (one per docs page, or per source of numbers that several pages quote):
  rebuild       scripts/reproduce's run times (the full rebuild, each study's)
  readme        README.md's own numbers (the main job's time, the comparison's headline)
and those listed in PAGES. A NAME is global: any page may quote any module's number.

Formatting helpers, so that a page prints its numbers one way: ``spaced`` (26 115), ``signed`` (+2.9 %),
``pm`` (2.9 ± 1.6 %), ``span`` (1.2–3.4).
"""
import functools
import glob
import importlib
import os
import re

import pandas as pd

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
RESULTS = os.path.join(ROOT, 'studies', 'results')
BENCHMARKS = os.path.join(ROOT, 'studies', 'benchmarks')
# the page modules of this package, in the order their names are merged
PAGES = ['rebuild', 'readme', 'shear_box', 'studies', 'vortices', 'boundary_pressure', 'weak_periodic', 'identifier',
         'reliability', 'benchmarks']
SPAN = re.compile(r'<!-- n:([\w.-]+) -->(.*?)<!-- /n -->', re.S)


def docs():
    """The repository-relative paths of the pages that may hold spans: README.md and docs/*.md."""
    return ['README.md'] + sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, 'docs', '*.md')))


def _modules():
    for page in PAGES:
        try:
            yield page, importlib.import_module('%s.%s' % (__name__, page))
        except ModuleNotFoundError as e:
            if e.name != '%s.%s' % (__name__, page):
                raise


def tables():
    """[(page, marker, function)] of every page module's TABLES."""
    return [(page, marker, fn) for _, mod in _modules() for (page, marker), fn in getattr(mod, 'TABLES', {}).items()]


def registry():
    """{NAME: function} over every page module that exists; a NAME defined twice raises ValueError."""
    out = {}
    for page, mod in _modules():
        for name, fn in getattr(mod, 'NUMBERS', {}).items():
            if name in out:
                raise ValueError('number %r is defined twice (the second in dem.docnumbers.%s)' % (name, page))
            out[name] = fn
    return out


def names_in(text):
    """The span names of a page's text, in order, repeats kept."""
    return [m.group(1) for m in SPAN.finditer(text)]


def fill(text, numbers=None, where='text'):
    """`text` with every span's content replaced by its function's value. A span whose NAME has no function raises
    KeyError naming it and `where`; a function that fails raises its error with the span's name added."""
    numbers = registry() if numbers is None else numbers
    cache = {}

    def value(m):
        name = m.group(1)
        if name not in numbers:
            raise KeyError('%s: span <!-- n:%s --> has no function in dem.docnumbers' % (where, name))
        if name not in cache:
            try:
                cache[name] = str(numbers[name]())
            except Exception as e:
                raise type(e)('%s: number %r: %s' % (where, name, e)) from e
            if '<!--' in cache[name] or '\n' in cache[name]:
                raise ValueError('%s: number %r gives %r: a span holds one line with no markers' % (where, name, cache[name]))
        return '<!-- n:%s -->%s<!-- /n -->' % (name, cache[name])

    return SPAN.sub(value, text)


# reading result files, each once per process

@functools.lru_cache(maxsize=None)
def csv(rel, **kw):
    """A CSV file under the repository (its '#' lines are comments), read once. Keyword arguments must be hashable."""
    return pd.read_csv(os.path.join(ROOT, rel), comment='#', **kw)


@functools.lru_cache(maxsize=None)
def json_file(rel):
    import json
    with open(os.path.join(ROOT, rel)) as f:
        return json.load(f)


def text_file(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return f.read()


# formatting, one way for every page

def spaced(x, digits=0):
    """A number with its thousands spaced, as the docs print it: 26115.3 -> '26 115' (digits after the point)."""
    return format(round(x, digits) if digits else round(x), ',.%df' % digits).replace(',', ' ')


def signed(x, digits=1, unit=' %'):
    """'+2.9 %': the sign always printed."""
    return '%+.*f%s' % (digits, x, unit)


def pm(x, err, digits=1, unit=' %'):
    """'2.9 ± 1.6 %'."""
    return '%.*f ± %.*f%s' % (digits, x, digits, err, unit)


def span(values, fmt='%.1f'):
    """'1.2–3.4', the smallest and the largest of `values`, or one value if they are equal as printed."""
    values = list(values)
    lo, hi = fmt % min(values), fmt % max(values)
    return lo if lo == hi else '%s–%s' % (lo, hi)
