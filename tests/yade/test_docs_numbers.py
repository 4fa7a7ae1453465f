"""The docs write their own numbers: every generated table and every number span of README.md and docs/*.md is what
the pipeline computes from the committed results (scripts/reproduce --docs-only), and the span machinery refuses
what it cannot fill."""
import pytest

from dem import reproduction as reproduce
from dem import docnumbers as numbers


def test_regenerating_the_docs_changes_nothing():
    changed = []
    for rel, (text, new) in reproduce.regenerated().items():
        if new != text:
            old_spans = dict(zip(numbers.names_in(text), [m.group(2) for m in numbers.SPAN.finditer(text)]))
            new_spans = dict(zip(numbers.names_in(new), [m.group(2) for m in numbers.SPAN.finditer(new)]))
            moved = ['%s: %r -> %r' % (k, old_spans[k], new_spans[k]) for k in old_spans if old_spans[k] != new_spans[k]]
            changed.append('%s (%s)' % (rel, '; '.join(moved) or 'a generated table'))
    assert not changed, 'run scripts/reproduce --docs-only: ' + ', '.join(changed)


def test_every_number_a_module_defines_is_quoted_and_every_span_has_its_number():
    registry = numbers.registry()
    quoted = set()
    for rel in numbers.docs():
        text = open(numbers.os.path.join(numbers.ROOT, rel)).read()
        names = numbers.names_in(text)
        assert set(names) <= set(registry), (rel, sorted(set(names) - set(registry)))
        quoted.update(names)
    unused = sorted(n for n in set(registry) - quoted if not n.startswith('rebuild.time.'))
    assert not unused, 'numbers no page quotes: %s' % unused
    assert len(quoted) >= 4


def test_a_span_without_a_function_or_with_a_bad_value_is_refused():
    text = 'a <!-- n:x -->1<!-- /n --> b <!-- n:x -->old<!-- /n -->'
    assert numbers.fill(text, {'x': lambda: 2.5}) == 'a <!-- n:x -->2.5<!-- /n --> b <!-- n:x -->2.5<!-- /n -->'
    with pytest.raises(KeyError, match='n:y'):
        numbers.fill('<!-- n:y -->1<!-- /n -->', {'x': lambda: 1}, 'page.md')
    with pytest.raises(ValueError, match='one line'):
        numbers.fill(text, {'x': lambda: '1\n2'})
    with pytest.raises(ZeroDivisionError, match="number 'x'"):
        numbers.fill(text, {'x': lambda: 1 / 0})


def test_the_formatting_helpers_print_as_the_docs_do():
    assert numbers.spaced(26115.3) == '26 115' and numbers.spaced(1234.56, 1) == '1 234.6'
    assert numbers.signed(2.94) == '+2.9 %' and numbers.signed(-0.04) == '-0.0 %'
    assert numbers.pm(2.94, 1.61) == '2.9 ± 1.6 %'
    assert numbers.span([3.0, 1.21, 2]) == '1.2–3.0' and numbers.span([1.01, 0.99]) == '1.0'
