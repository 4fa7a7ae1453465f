// YADE adapter of the boundary identification core (../core/boundary.hpp).
#pragma once

#include <core/Scene.hpp>

#include "Format.hpp"
#include <pkg/common/PeriodicEngines.hpp>

#include "../core/boundary.hpp"

namespace yade {

class BoundaryIdentifier : public PeriodicEngine {
	bnd::Disks                disks;   // gathered x, y, r of the spheres considered
	std::vector<Body::id_t>   bodyOf;  // index in `disks` -> body id
	std::vector<int>          toIds(const std::vector<std::int32_t>& idx) const;
	void                      gather();
	void                      updateGeometry(const std::vector<std::int32_t>& contour, const std::vector<std::int8_t>& code);
	void                      clearGeometry();
	double                    effectiveTolerance(double meanRadius) const; // [m], from neighbourTolerance or relativeTolerance

public:
	void                action() override; // identify(), or with moveTrigger only after a move or at the period
	bool                isActivated() override; // refuses a period that would never run it
	void                identify();
	void                identifyPy(); // from Python: on the current scene (a loaded engine may hold a stale one)
	boost::python::dict failureCountsPy() const;
	boost::python::list failureLogPy() const;
	void                drivenSegments(const std::vector<std::int32_t>& contourIdx); // segmentMode 'drivenLayers'
	std::vector<char>   marks;            // buffer: what each contour entry touches
	static std::vector<std::string> failureKindsPy() { return bnd::failureNames(); }
	void                checkSettings() const; // throws std::invalid_argument naming the attribute
	static std::string  abiMembersPy();
	static std::string  abiProbePy();
	void                postLoad(BoundaryIdentifier&); // checks the settings; a refused value is put back
	struct Settings {
		std::string method, fallback, segmentMode;
		int         topMask, bottomMask;
		Real        neighbourTolerance, relativeTolerance;
		long        maxPairsPerSphere;
		Real        moveTrigger;
		std::string moveReference;
		long        moveCheckPeriod;
		Real        moveFraction;
	};
	bool                      boundaryMoved() const;
	Settings            settings() const;
	void                restore(const Settings& s);
	Settings            accepted;
	// the modes of the accepted settings, parsed once (constructor and postLoad), read by identify()
	struct Modes {
		bnd::Method method = bnd::Method::mostRight, fallback = bnd::Method::smallestDeviation;
		bool        useFallback = false, drivenLayers = false, relativeMove = false;
	};
	Modes modes;
	void  parseModes();

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(BoundaryIdentifier, PeriodicEngine,
		"Finds the boundary layer of a 2D assembly of spheres (Živković et al. 2014, section 2): from the left-most sphere of the largest connected group of the neighbour graph it walks counter-clockwise by the most-right rule (eq. 1-2, ``'mostRight'``) or the smallest-deviation rule (eq. 3-5, ``'smallestDeviation'``), classifies a failed walk (:yref:`failureKinds` names the kinds, in the order of :yref:`failureCount`) and then tries the :yref:`fallback`, splits the contour into the :yref:`left`, :yref:`bottom`, :yref:`right` and :yref:`top` segments and gives its geometry (:yref:`normals`, :yref:`weights`, :yref:`area`), which :yref:`BoundaryPressure` loads; it is a PeriodicEngine: put it anywhere in O.engines with ``iterPeriod`` (it only reads positions; before NewtonIntegrator if :yref:`moveExcluded` is set), or call :yref:`identify`; docs/identifier.md gives its rules and guarantees, docs/boundary-pressure.md the contour's geometry.",
		((Real, moveTrigger, 0, Attr::triggerPostLoad, "Move of a boundary sphere since the last identification, in its radii, past which it identifies again before its period is up (0: off) [-]."))
		((std::string, moveReference, "absolute", Attr::triggerPostLoad, "What :yref:`moveTrigger` measures a move against: ``'absolute'`` (each boundary sphere's own displacement) or ``'neighbours'`` (its displacement relative to the next sphere along the contour, so that a translation triggers nothing) [-]."))
		((long, moveCheckPeriod, 10, Attr::triggerPostLoad, "Steps between two checks of :yref:`moveTrigger`, made at the iterations that are multiples of it, >= 1 [steps]."))
		((Real, moveFraction, 0, Attr::triggerPostLoad, "Share of the boundary's entries that must have moved past :yref:`moveTrigger` before it triggers, in [0, 1) (0: any one entry) [-]."))
		((long, nMoveTriggered, 0, Attr::readonly, "Identifications started by :yref:`moveTrigger` [-]."))
		((std::string, method, "mostRight", Attr::triggerPostLoad, "Primary rule, ``'mostRight'`` (eq. 1-2) or ``'smallestDeviation'`` (eq. 3-5) [-]."))
		((std::string, fallback, "", Attr::triggerPostLoad, "Rule tried when the primary one fails, ``''`` (none) or the other method [-]."))
		((Real, neighbourTolerance, 0, Attr::triggerPostLoad, "Gap (centre distance minus both radii) below which two spheres are neighbours, >= 0 and at most 10 mean radii (for a tolerance in radii use :yref:`relativeTolerance`) [m]."))
		((Real, relativeTolerance, NaN, Attr::triggerPostLoad, "Gap tolerance as a multiple of the mean radius of the spheres considered, recomputed at each identification (NaN: use :yref:`neighbourTolerance`; setting both is an error) [-]."))
		((Real, tolerance, 0, Attr::readonly, "Gap tolerance used in the last identification [m]."))
		((Real, meanRadius, 0, Attr::readonly, "Mean radius of the spheres considered in the last identification, 0 before the first and when there were none [m]."))
		((long, maxPairsPerSphere, 100, Attr::triggerPostLoad, "Cap on the neighbour pairs per sphere considered, beyond which the identification raises ValueError [-]."))
		((int, mask, 0, , "If non-zero, only spheres with ``groupMask & mask`` are considered [-]."))
		((bool, keepOnFailure, true, , "When the walk and its fallback fail, keep the last successful boundary and segments (true) or empty them (false) [-]."))
		((bool, moveExcluded, false, , "After a successful identification, move each :yref:`excluded` sphere along the line to its nearest contour sphere until first contact, never into an overlap (the paper's optional routine) [-]."))
		((std::vector<int>, boundary, , Attr::readonly, "Body ids of the contour, counter-clockwise from the left-most sphere, a sphere appearing twice where the contour goes out along a dangling chain and back [-]."))
		((std::vector<int>, excluded, , Attr::readonly, "Ids of the walked group's spheres that lie outside the contour, by design for ``'smallestDeviation'`` and a failure for ``'mostRight'`` [-]."))
		((std::vector<int>, detached, , Attr::readonly, "Ids of the spheres outside the largest connected group, which are not walked [-]."))
		((std::vector<int>, left, , Attr::readonly, "Ids of the left segment, strictly between the top-left and bottom-left corners, counter-clockwise and unique [-]."))
		((std::vector<int>, bottom, , Attr::readonly, "Ids of the bottom segment, from the bottom-left to the bottom-right corner (both included), counter-clockwise and unique [-]."))
		((std::vector<int>, right, , Attr::readonly, "Ids of the right segment, strictly between the bottom-right and top-right corners, counter-clockwise and unique [-]."))
		((std::vector<int>, top, , Attr::readonly, "Ids of the top segment, from the top-right to the top-left corner (both included), counter-clockwise and unique [-]."))
		((std::string, segmentMode, "corners", Attr::triggerPostLoad, "How the contour is split into segments: ``'corners'`` (by its four extremal corners) or ``'drivenLayers'`` (by contact with the bodies of :yref:`topMask` and :yref:`bottomMask`, for a sheared box, where corners fail) [-]."))
		((int, topMask, 0, Attr::triggerPostLoad, "groupMask bits of the top driven layer's bodies with ``segmentMode='drivenLayers'`` [-]."))
		((int, bottomMask, 0, Attr::triggerPostLoad, "groupMask bits of the bottom driven layer's bodies with ``segmentMode='drivenLayers'``, disjoint from :yref:`topMask` [-]."))
		((std::vector<Vector3r>, normals, , Attr::readonly, "Unit outward normal (z = 0) of each :yref:`boundary` entry, the direction of its load vector a_k defined in docs/boundary-pressure.md [-]."))
		((std::vector<Real>, weights, , Attr::readonly, "Length of contour each :yref:`boundary` entry carries, |a_k|: the distance between the midpoints of its two contour edges [m]."))
		((Real, area, 0, Attr::readonly, "Area enclosed by the polygon of the contour's centres, > 0 counter-clockwise [m^2]."))
		((Real, perimeter, 0, Attr::readonly, "Length of the polygon of the contour's centres, a dangling chain counting twice [m]."))
		((std::vector<int>, segmentOf, , Attr::readonly, "Segment of each :yref:`boundary` entry: 0 left, 1 bottom, 2 right, 3 top, -1 none [-]."))
		((std::vector<int>, segmentStart, , Attr::readonly, "Index in :yref:`boundary` of the first entry of each segment, in the order left, bottom, right, top (-1: empty) [-]."))
		((std::vector<int>, segmentEnd, , Attr::readonly, "Index in :yref:`boundary` of the last entry of each segment, in the order of :yref:`segmentStart` (-1: empty) [-]."))
		((std::vector<int>, logIter, , Attr::hidden, "Iteration of each identification whose primary method failed (see :yref:`failureLog`) [-]."))
		((std::vector<std::string>, logPrimary, , Attr::hidden, "Primary status of each logged identification [-]."))
		((std::vector<std::string>, logStatus, , Attr::hidden, "Final status of each logged identification [-]."))
		((std::vector<std::string>, logMethod, , Attr::hidden, "Method used in each logged identification [-]."))
		((std::vector<int>, logKept, , Attr::hidden, "keptPrevious of each logged identification, 1 or 0 [-]."))
		((std::vector<int>, triggerIds, , Attr::hidden, "The move trigger's spheres, the boundary at the last identification, saved so that a loaded scene resumes the trigger [-]."))
		((std::vector<Vector3r>, triggerPoints, , Attr::hidden, "Per :yref:`triggerIds` entry, its x and y at the last identification [m] and the allowed move squared [m^2]."))
		((std::vector<int>, failedContour, , Attr::readonly, "Ids visited by the last walk that failed, empty after a success [-]."))
		((std::string, status, "notRun", Attr::readonly, "Outcome of the last identification, ``'ok'`` or a failure kind of :yref:`failureKinds` (``'notRun'`` before the first) [-]."))
		((std::string, primaryStatus, "notRun", Attr::readonly, "Outcome of the primary method in the last identification, which differs from :yref:`status` when the fallback ran [-]."))
		((std::string, usedMethod, "", Attr::readonly, "Method whose walk produced the last result [-]."))
		((bool, keptPrevious, false, Attr::readonly, "True when the last identification failed and the previous boundary was kept [-]."))
		((long, nIdentify, 0, Attr::readonly, "Number of identifications run [-]."))
		((long, nFallback, 0, Attr::readonly, "Number of identifications in which the fallback ran [-]."))
		((long, nMoved, 0, Attr::readonly, "Cumulative number of excluded spheres moved by :yref:`moveExcluded` [-]."))
		((long, nNeighbourPairs, 0, Attr::readonly, "Neighbour pairs in the last identification [-]."))
		((std::vector<int>, failureCount, std::vector<int>(bnd::kFailureKinds, 0), Attr::readonly, "Cumulative count of the primary method's outcomes in the order of :yref:`failureKinds`, index 0 counting successes (:yref:`failureCounts` gives them as a dict) [-]."))
		, /*ctor*/ accepted = settings(); parseModes();
		, /*py*/
		.def("identify", &BoundaryIdentifier::identifyPy, "Identify the boundary now, whatever the period.")
		.def("abiMembers", &abiMembersPy, "The members of YADE's classes whose layout the plugin checks against the running YADE the first time any of its engines acts (the members that need no scene), as one string 'Class.member, ...'; runs the check (RuntimeError naming the members that differ).").staticmethod("abiMembers")
		.def("abiProbe", &abiProbePy, "The whole layout check that scripts/setup runs after the build, over every member of yade_ext/engines/AbiMembers.hpp, as one string 'Class.member, ...' (RuntimeError naming the members that differ); it adds two bodies to the current scene and removes them, so it needs a scene without bodies (ValueError otherwise).").staticmethod("abiProbe")
		.add_property("failureLog", &BoundaryIdentifier::failureLogPy, "Every identification whose primary method failed, as a list of dicts {iter, primaryStatus, status, usedMethod, keptPrevious}: status 'ok' means the fallback took over; otherwise the previous boundary was kept (keptPrevious 1) or the segments were emptied.")
		.add_property("failureCounts", &BoundaryIdentifier::failureCountsPy, "Cumulative outcomes of the primary method per kind, as a dict {kind: count} [-].")
		.add_static_property("failureKinds", &BoundaryIdentifier::failureKindsPy)
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(BoundaryIdentifier);

} // namespace yade
