// The members of YADE's classes whose layout the plugin relies on: every member the engines read or write, those
// that YADE's inline code compiled into the plugin reads (PeriodicEngine::isActivated, Body::getId,
// Interaction::isReal, EnergyTracker::add), and Engine's, which YADE's loop reads in the engines this plugin
// constructs. This is the one list: AbiCheck.cpp has one check per entry (an entry without its check does not
// compile), and tests/yade/test_abi.py reads this file to compare it with the members the probe reports and with
// the members the engines' sources touch.
//
//   YADE_EXT_ABI_MEMBER(Class, member, where)
//
// where: Objects       checked on objects the probe makes from Python: at set-up (scripts/setup) and once per
//                      process, the first time any of the engines acts;
//        CurrentScene  needs the current scene (O) and adds bodies to it: at set-up only, after every Objects
//                      member has matched (a skewed layout would make these checks follow wrong pointers).
//
// No include guard: AbiCheck.cpp includes it with its own definition of YADE_EXT_ABI_MEMBER.

YADE_EXT_ABI_MEMBER(State, pos, Objects)
YADE_EXT_ABI_MEMBER(State, vel, Objects)
YADE_EXT_ABI_MEMBER(State, angVel, Objects)
YADE_EXT_ABI_MEMBER(State, mass, Objects)
YADE_EXT_ABI_MEMBER(Sphere, radius, Objects)
YADE_EXT_ABI_MEMBER(ElastMat, young, Objects)
YADE_EXT_ABI_MEMBER(ElastMat, poisson, Objects)
YADE_EXT_ABI_MEMBER(FrictMat, frictionAngle, Objects)
YADE_EXT_ABI_MEMBER(Body, id, Objects)
YADE_EXT_ABI_MEMBER(Body, state, Objects)
YADE_EXT_ABI_MEMBER(Body, shape, Objects)
YADE_EXT_ABI_MEMBER(Body, material, Objects)
YADE_EXT_ABI_MEMBER(Body, groupMask, Objects)
YADE_EXT_ABI_MEMBER(Interaction, geom, Objects)
YADE_EXT_ABI_MEMBER(Interaction, phys, Objects)
YADE_EXT_ABI_MEMBER(Scene, dt, Objects)
YADE_EXT_ABI_MEMBER(Scene, iter, Objects)
YADE_EXT_ABI_MEMBER(Scene, time, Objects)
YADE_EXT_ABI_MEMBER(Scene, trackEnergy, Objects)
YADE_EXT_ABI_MEMBER(Scene, energy, Objects)
YADE_EXT_ABI_MEMBER(Scene, engines, Objects)
YADE_EXT_ABI_MEMBER(Engine, scene, Objects)
YADE_EXT_ABI_MEMBER(Engine, dead, Objects)
YADE_EXT_ABI_MEMBER(Engine, ompThreads, Objects)
YADE_EXT_ABI_MEMBER(Engine, label, Objects)
YADE_EXT_ABI_MEMBER(Engine, timingInfo, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, virtPeriod, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, realPeriod, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, iterPeriod, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, nDo, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, initRun, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, firstIterRun, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, virtLast, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, realLast, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, iterLast, Objects)
YADE_EXT_ABI_MEMBER(PeriodicEngine, nDone, Objects)
YADE_EXT_ABI_MEMBER(EnergyTracker, add, Objects)
YADE_EXT_ABI_MEMBER(Scene, bodies, CurrentScene)
YADE_EXT_ABI_MEMBER(Body, intrs, CurrentScene)
YADE_EXT_ABI_MEMBER(Scene, forces, CurrentScene)
