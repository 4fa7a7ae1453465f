"""PyRunner commands that call Python objects, without writing anything into __main__.

YADE runs a PyRunner's command string in the namespace of __main__ (yade's script, or pytest when the tests run
in-process). `command(fn)` keeps the callable `fn` in this module's table under a new key and returns the command
that imports this module and calls it, for example ``from dem import runners; runners.call(3)``. A scene's
runners call exactly the objects they were built with, whatever __main__ is, and two scenes built one after the
other do not share a callable. A key is never reused in one process; `forget(key)` drops one entry.
A PyRunner's command is a string, so a scene saved and loaded in another process finds no callable: `call`
then raises a KeyError naming the key.
"""
import itertools

_table = {}
_keys = itertools.count(1)


def command(fn):
    """The PyRunner command string that calls fn() (fn: any callable, kept alive here)."""
    if not callable(fn):
        raise TypeError('runners.command needs a callable, got %r' % (fn,))
    key = next(_keys)
    _table[key] = fn
    return 'from dem import runners; runners.call(%d)' % key


def call(key):
    """Call the callable registered under `key` (from a PyRunner's command)."""
    try:
        fn = _table[key]
    except KeyError:
        raise KeyError('no Python callable registered for PyRunner key %d in this process (a scene saved in '
                       'another process keeps only the command string)' % key) from None
    return fn()


def forget(key):
    _table.pop(key, None)
