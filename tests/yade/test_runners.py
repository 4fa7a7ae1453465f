"""PyRunner commands through dem.runners: each calls the callable it was made for, whatever __main__ holds."""
import pytest
from yade import O, utils
from yade.wrapper import ForceResetter, NewtonIntegrator, PyRunner

from dem import runners


def test_each_runner_calls_its_own_callable_and_needs_nothing_in_main():
    import __main__
    calls = []
    a = runners.command(lambda: calls.append('a'))
    b = runners.command(lambda: calls.append('b'))
    assert a != b and 'from dem import runners' in a
    before = set(vars(__main__))
    O.reset()
    O.bodies.append(utils.sphere((0, 0, 0), 1e-3))
    O.dt = 1e-6
    O.engines = [ForceResetter(), PyRunner(command=a, iterPeriod=1, initRun=True), PyRunner(command=b, iterPeriod=2, initRun=True), NewtonIntegrator()]
    O.run(4, True)
    assert calls.count('a') == 4 and calls.count('b') == 2
    assert set(vars(__main__)) - before <= {'runners'}  # the command's own import, nothing the library wrote


def test_bad_runner_input_is_refused_with_a_clear_error():
    with pytest.raises(TypeError, match='callable'):
        runners.command(3)
    key = int(runners.command(lambda: None).rsplit('(', 1)[1].rstrip(')'))
    runners.forget(key)
    with pytest.raises(KeyError, match='no Python callable registered for PyRunner key %d' % key):
        runners.call(key)
