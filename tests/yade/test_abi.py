"""The ABI of the build: the plugin's compiled layout of YADE's classes against the running YADE.

yade_ext/engines/AbiMembers.hpp lists, once, the members of YADE's classes that the plugin relies on. The probe
(yade_ext/engines/AbiCheck.cpp) checks each of them, scripts/setup runs it right after the build
(yade_ext/abi_probe.py), and the engines repeat the part that needs no scene the first time one of them acts. These tests hold
the list, the probe and the engines' sources to one another, and check that the test-only probe plugin
(tests/plugin/ExtAbiProbe.cpp) reads what Python set."""
import glob
import os
import re
import subprocess

import pytest
from yade import O, utils
from yade.wrapper import BoundaryIdentifier, ExtAbiProbe, ForceResetter, NewtonIntegrator

from conftest import ROOT

ENGINES = os.path.join(ROOT, 'yade_ext', 'engines')
MEMBERS = os.path.join(ENGINES, 'AbiMembers.hpp')
BUILD = os.environ.get('YADE_EXT_BUILD', os.path.join(ROOT, 'build'))


def listed():
    """The entries of AbiMembers.hpp in its order, as [('Class.member', where)]."""
    text = open(MEMBERS).read()
    return [(c + '.' + m, w) for c, m, w in re.findall(r'^YADE_EXT_ABI_MEMBER\((\w+), (\w+), (\w+)\)$', text, re.M)]


# ---------------------------------------------------------------- the probe checks the list
def test_the_list_names_each_member_once_and_covers_what_the_engines_need_most():
    names = [n for n, _ in listed()]
    assert len(names) == len(set(names)) and len(names) >= 30
    assert {w for _, w in listed()} == {'Objects', 'CurrentScene'}
    assert {'Body.id', 'Scene.forces', 'Scene.engines', 'Scene.bodies', 'State.pos', 'Engine.scene'} <= set(names)


def test_the_probe_checks_every_member_of_the_list_and_this_build_matches():
    """abiProbe() (what scripts/setup runs) checks each listed member and passes on this build; the first-step check
    (abiMembers()) covers the members that need no scene."""
    assert BoundaryIdentifier.abiProbe().split(', ') == [n for n, _ in listed()]
    assert BoundaryIdentifier.abiMembers().split(', ') == [n for n, w in listed() if w == 'Objects']


def test_the_probe_needs_an_empty_scene_and_leaves_it_as_it_was():
    engines = O.engines
    assert BoundaryIdentifier.abiProbe()
    assert len(O.bodies) == 0 and len(O.interactions) == 0 and len(O.materials) == 0
    assert [e.__class__.__name__ for e in O.engines] == [e.__class__.__name__ for e in engines]
    O.bodies.append(utils.sphere((0, 0, 0), 1.0))
    with pytest.raises(ValueError, match='abiProbe'):
        BoundaryIdentifier.abiProbe()
    assert len(O.bodies) == 1


def test_setup_runs_the_probe_and_it_passes_on_this_build():
    setup = open(os.path.join(ROOT, 'scripts', 'setup')).read()
    assert 'yade_ext/abi_probe.py' in setup
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'yade_ext', 'abi_probe.py')],
                       capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert all(n in r.stdout for n, _ in listed())


def test_the_setup_probe_fails_where_the_plugin_is_not_loaded():
    """Under the packaged YADE alone (no prefix) the probe finds no plugin and exits non-zero."""
    env = {k: v for k, v in os.environ.items() if k != 'YADE_PREFIX'}
    r = subprocess.run(['/usr/bin/yade-double', '-n', '-x', os.path.join(ROOT, 'yade_ext', 'abi_probe.py')], capture_output=True,
                       text=True, timeout=300, stdin=subprocess.DEVNULL, env=env)
    assert r.returncode == 1, r.stdout[-2000:] + r.stderr[-2000:]
    assert r.stderr.strip() and 'Traceback' not in r.stderr


# ---------------------------------------------------------------- the engines use no member outside the list
BRACKETS = r'\[(?:[^\[\]]|\[[^\[\]]*\])*\]'
# the receivers in the engines' sources whose type is a YADE class, as the engines name them
RECEIVERS = [
    (r'\bscene->(\w+)', 'Scene'),
    (r'\bstate->(\w+)', 'State'),  # b->state->pos, refs[k].state->pos
    (r'\bst\.(\w+)', 'State'),  # const State& st
    (r'\bb(?:->|\.)(\w+)', 'Body'),  # const shared_ptr<Body>& b, const Body& b, const Body* b
    (r'\bbodies\)?\s*' + BRACKETS + r'\s*->\s*(\w+)', 'Body'),  # (*scene->bodies)[id]->groupMask, bodies[id]->state
    (r'\bs->(\w+)', 'Sphere'),  # const Sphere* s
    (r'\bm->(\w+)', 'FrictMat'),  # const FrictMat* m
    (r'\bkv\.second->(\w+)', 'Interaction'),  # an entry of Body.intrs
    (r'\be->(\w+)', 'Engine'),  # an entry of Scene.engines
    (r'\benergy->(\w+)', 'EnergyTracker'),
    (r'\bforces\.(\w+)', 'ForceContainer'),
    (r'\b(?:bodies|bc)(?:->|\.)(\w+)', 'BodyContainer'),
    (r'\bidentifier->(\w+)', 'BoundaryIdentifier'),  # its members from YADE's PeriodicEngine are YADE's
]
BASES = {'Sphere': ['Shape'], 'FrictMat': ['ElastMat', 'Material'], 'PeriodicEngine': ['Engine'],
         'BoundaryIdentifier': ['PeriodicEngine', 'Engine']}
# YADE's functions compiled into YADE (not inline, or virtual): calling them relies on no layout of theirs here
COMPILED = {'BodyContainer': {'exists', 'size', 'begin', 'end'}, 'ForceContainer': {'addForce', 'addTorque'},
            'Engine': {'getClassName'}}
# YADE's inline functions the engines call, and the members they read
INLINE = {'Body.getId': ['Body.id'], 'Interaction.isReal': ['Interaction.geom', 'Interaction.phys'],
          'EnergyTracker.add': ['EnergyTracker.add']}
# the members of Engine that YADE's loop reads in the engines this plugin constructs (and that the engines' sources
# do not name)
READ_BY_YADE = {'Engine.dead', 'Engine.ompThreads', 'Engine.label', 'Engine.timingInfo'}
# the probe, the list, and CellShim.cpp: a definition of a YADE function that the packaged runtime lacks and that
# nothing calls (it only satisfies the loader)
NOT_ENGINE_CODE = {'AbiCheck.cpp', 'AbiCheck.hpp', 'AbiMembers.hpp', 'CellShim.cpp'}


def code(text):
    """C++ without its comments and with its string and character literals emptied."""
    lit = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:[^"\\\n]|\\.)*"|\'(?:[^\'\\\n]|\\.)*\'', re.S)
    return lit.sub(lambda m: {'"': '""', "'": "''"}.get(m.group(0)[0], ' '), text)


def yade_headers():
    """The YADE source tree the plugin was built against (build/cmake/CMakeCache.txt)."""
    cache = open(os.path.join(BUILD, 'cmake', 'CMakeCache.txt')).read()
    return re.search(r'^YADE_SOURCE_DIR:PATH=(.*)$', cache, re.M).group(1)


def yade_members(header, cls):
    """The data members of YADE's class `cls` in `header`: its attributes ((type, name, ...)) and the plain ones
    declared before them."""
    text = code(open(os.path.join(yade_headers(), header)).read())
    body = text[text.index('class %s ' % cls):]
    body = body[:body.index('REGISTER_SERIALIZABLE(%s)' % cls)]
    attrs = re.findall(r'\(\(\s*[\w:<>, ]+?\s*,\s*(\w+)\s*,', body)
    plain = re.findall(r'^\t(?:const )?[\w:]+(?:<[\w:, ]+>)?\*?\s+\*?(\w+)\s*;', body.split('YADE_CLASS')[0], re.M)
    return set(attrs) | set(plain)


def used_members(text, own_bases):
    """'Class.member' for every member of a YADE class that C++ source `text` touches: through a receiver of
    RECEIVERS, through an inline function of INLINE, and by name as a member of its own YADE base classes."""
    base = {'PeriodicEngine': yade_members('pkg/common/PeriodicEngines.hpp', 'PeriodicEngine'),
            'Engine': yade_members('core/Engine.hpp', 'Engine')}
    found, unknown = set(), set()
    for pattern, cls in RECEIVERS:
        for member in re.findall(pattern, text):
            chain = [cls] + BASES.get(cls, [])
            if cls == 'BoundaryIdentifier':
                owner = [c for c in ('PeriodicEngine', 'Engine') if member in base[c]]
                if owner:
                    found.add(owner[0] + '.' + member)
                continue
            if any(member in COMPILED.get(c, ()) for c in chain):
                continue
            inline = [INLINE[c + '.' + member] for c in chain if c + '.' + member in INLINE]
            if inline:
                found.update(inline[0])
                continue
            found.add(cls + '.' + member)
    for cls in own_bases:
        for member in base[cls]:
            if re.search(r'(?<![\w.>])' + member + r'\b', text):
                found.add(cls + '.' + member)
    return found


def resolve(names):
    """Each 'Class.member' as the list names it: a member of a base class under the class that declares it."""
    entries = {n for n, _ in listed()}
    out = set()
    for n in names:
        cls, member = n.split('.')
        out.add(next((c + '.' + member for c in [cls] + BASES.get(cls, []) if c + '.' + member in entries), n))
    return out


def test_the_engines_use_no_yade_member_outside_the_list():
    found = set()
    sources = sorted(glob.glob(os.path.join(ENGINES, '*.cpp')) + glob.glob(os.path.join(ENGINES, '*.hpp')))
    for path in sources:
        if os.path.basename(path) in NOT_ENGINE_CODE:
            continue
        text = code(open(path, encoding='utf-8').read())
        own = ['PeriodicEngine', 'Engine'] if os.path.basename(path).startswith('BoundaryIdentifier.') else ['Engine']
        found |= used_members(text, own)
        if 'PeriodicEngine::isActivated' in text:  # YADE's inline isActivated, compiled here
            header = code(open(os.path.join(yade_headers(), 'pkg/common/PeriodicEngines.hpp')).read())
            body = header[header.index('bool isActivated() override'):header.index('YADE_CLASS_BASE_DOC_ATTRS_CTOR(PeriodicEngine')]
            found |= used_members(body, ['PeriodicEngine'])
    found = resolve(found)
    # the grep sees what the engines are known to use (it is not looking at nothing)
    assert {'Scene.forces', 'Scene.engines', 'Scene.bodies', 'Body.id', 'Body.intrs', 'State.pos', 'Sphere.radius',
            'ElastMat.young', 'PeriodicEngine.nDo', 'Engine.scene', 'EnergyTracker.add'} <= found
    outside = found - {n for n, _ in listed()}
    assert not outside, 'YADE members the engines use that yade_ext/engines/AbiMembers.hpp does not list: %s' % sorted(outside)
    # and the list holds nothing else
    assert {n for n, _ in listed()} == found | READ_BY_YADE


# ---------------------------------------------------------------- the test-only probe plugin
def test_abi_engine_reads_what_python_set_and_its_force_is_seen():
    """Fails loudly if the plugin's compiled class layout differs from the running YADE."""
    b = utils.sphere((0.125, -0.25, 0.0), 0.375)
    i = O.bodies.append(b)
    b.state.vel = (1.5, -2.5, 0.0)
    b.state.mass = 7.25
    O.dt = 1e-3
    probe = ExtAbiProbe(id=i, force=(3.0, -4.0, 0.0))
    O.engines = [ForceResetter(), probe, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.step()
    assert tuple(probe.readPos) == (0.125, -0.25, 0.0)
    assert tuple(probe.readVel) == (1.5, -2.5, 0.0)
    assert probe.readMass == 7.25
    assert probe.readRadius == 0.375
    assert probe.readIter == 0 and probe.readDt == 1e-3
    assert tuple(O.forces.f(i)) == (3.0, -4.0, 0.0)
    # the added force acted in the integrator: v1 = v0 + F/m dt
    assert O.bodies[i].state.vel[0] == pytest.approx(1.5 + 3.0 / 7.25 * 1e-3, rel=1e-14)
    assert O.bodies[i].state.vel[1] == pytest.approx(-2.5 - 4.0 / 7.25 * 1e-3, rel=1e-14)


def test_abi_identifier_reads_positions_and_radii():
    # centres 2.5 m apart, radii 1 m: gap 0.5 m. Neighbours only when the tolerance exceeds the gap,
    # which needs the radii read correctly.
    a = O.bodies.append(utils.sphere((0, 0, 0), 1.0))
    b = O.bodies.append(utils.sphere((2.5, 0, 0), 1.0))
    bi = BoundaryIdentifier(neighbourTolerance=0.6)
    bi.identify()
    assert bi.status == 'ok' and sorted(bi.boundary) == [a, b]
    bi.neighbourTolerance = 0.4
    bi.identify()
    assert bi.status == 'deadEnd'


def test_the_abi_probe_is_not_in_the_product_plugin(tmp_path):
    """ExtAbiProbe is a test-only plugin: scripts/yade-ext (the product prefix) does not load it."""
    script = tmp_path / 'probe.py'
    script.write_text("from yade import wrapper\nprint('classes:', hasattr(wrapper, 'BoundaryIdentifier'), hasattr(wrapper, 'ExtAbiProbe'))\n")
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', str(script)], capture_output=True, text=True,
                       timeout=300, stdin=subprocess.DEVNULL)
    assert 'classes: True False' in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]
