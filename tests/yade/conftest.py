"""YADE tests run under Debian's python3.11 with the overlay prefix (scripts/test sets
YADE_PREFIX and PYTHONPATH); ``import yade`` boots YADE with the yade_ext plugin loaded."""
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'studies'))

import yade  # noqa: E402,F401
from yade import O  # noqa: E402

if not hasattr(yade.wrapper, 'BoundaryIdentifier'):
    raise RuntimeError('yade_ext is not loaded: run the tests through scripts/test (YADE_PREFIX=%s)'
                       % os.environ.get('YADE_PREFIX'))


@pytest.fixture(autouse=True)
def fresh_scene():
    O.reset()
    yield
    O.reset()
