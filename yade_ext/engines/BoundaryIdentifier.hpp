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
		"Finds the boundary layer of a 2D assembly of spheres (paper: Živković et al. 2014, section 2). "
		"Starting at the left-most sphere (smallest x-r) of the largest connected group of the neighbour graph "
		"(pairs whose gap is below :yref:`neighbourTolerance`), it walks counter-clockwise choosing the next "
		"sphere by the most-right rule (eq. 1-2, ``'mostRight'``) or the smallest deviation angle rule (eq. 3-5 "
		"with atan2, minimising the absolute turn from the straight continuation, ``'smallestDeviation'``). "
		"The walk ends when it comes back to its first edge, so a dangling chain is walked out and back. Failures "
		"are detected and classified (see :yref:`failureKinds`); on failure the :yref:`fallback` method, if set, "
		"is tried. The closed contour is split into left, bottom, right and top segments.\n\n"
		"``BoundaryIdentifier.failureKinds`` (class attribute, read-only) lists the outcome kinds in the order of :yref:`failureCount`: "
		"ok; deadEnd (no candidate next sphere); stepBound (the walk exceeded 2*edges+4 steps); cycleMissesStart (it closed a loop "
		"without the start); selfCrossing (the contour crosses itself: too large a tolerance, paper Fig. 3); particlesOutside (spheres "
		"of the walked group outside the contour beyond what the method allows); clockwise (the closed contour encloses a negative "
		"area).\n\n"
		"Contour geometry, updated at each successful identification: :yref:`normals`, :yref:`weights`, :yref:`area`, :yref:`perimeter`, "
		":yref:`segmentOf`, :yref:`segmentStart`, :yref:`segmentEnd`; :yref:`BoundaryPressure` loads the contour with them.\n\n"
		"Only bodies with a Sphere shape are considered (walls, facets, clump bodies are ignored; clump members "
		"that are spheres count as spheres); x and y of their centres are used (a 2D scene, typically "
		"``blockedDOFs='zXY'``); if the centres' z differ by more than half the smallest radius, identify() raises ValueError. A PeriodicEngine: set ``iterPeriod`` to re-identify as the assembly deforms; "
		"place it anywhere in O.engines (it only reads positions, unless :yref:`moveExcluded` is set, in which case "
		"place it before NewtonIntegrator). :yref:`identify` runs it immediately.",
		((Real, moveTrigger, 0, Attr::triggerPostLoad, "Re-identify as soon as a sphere of the boundary has moved more than moveTrigger times its radius since the last identification [-]; 0: off. The period (:yref:`iterPeriod`, virtPeriod, realPeriod) stays the longest interval between identifications, so a scene pays for identifications when its boundary moves, and a slow one can take a long period. The check reads the boundary's positions every :yref:`moveCheckPeriod` steps (O(boundary)) in the engine's action, so that :yref:`execTime<Engine.execTime>` includes it; :yref:`execCount<Engine.execCount>` then counts steps, :yref:`nIdentify` identifications. Identifications it caused are counted in :yref:`nMoveTriggered`."))
		((std::string, moveReference, "absolute", Attr::triggerPostLoad, "What :yref:`moveTrigger` measures a move against: ``'absolute'`` (each boundary sphere's displacement since the last identification) or ``'neighbours'`` (each boundary sphere's displacement relative to the next sphere along the contour, compared with moveTrigger times the first one's radius). With ``'neighbours'`` a translation of the assembly or of a stretch of its contour, such as a driven layer carried at its imposed velocity, triggers nothing, since it leaves the contour's shape, and so the identification's result, as it was; the contour's deformation triggers."))
		((long, moveCheckPeriod, 10, Attr::triggerPostLoad, "Steps between two checks of :yref:`moveTrigger` (at the iterations that are multiples of it) [steps], >= 1. A check reads every boundary sphere's position; a move is seen at most moveCheckPeriod steps late, in which a sphere moves moveCheckPeriod times its displacement per step (in a DEM step, typically 1e-3 of a radius or less)."))
		((Real, moveFraction, 0, Attr::triggerPostLoad, "Share of the boundary's entries that must have moved past :yref:`moveTrigger` before it triggers [-], in [0, 1): it triggers when more than moveFraction times the number of entries have; 0 (default): any one entry. The worst entry of a longer contour moves that far sooner (along a contour of n entries some pair's relative move reaches a given value after a time that shrinks with n), so with 0 a large assembly identifies more often than a small one at the same shear rate; a share (for example 0.05) makes the trigger a property of the contour's deformation, the same at every N."))
		((long, nMoveTriggered, 0, Attr::readonly, "Identifications started by :yref:`moveTrigger` [-]."))
		((std::string, method, "mostRight", Attr::triggerPostLoad, "Primary rule: ``'mostRight'`` or ``'smallestDeviation'``."))
		((std::string, fallback, "", Attr::triggerPostLoad, "Secondary rule tried when the primary fails: ``''`` (none) or the other method."))
		((Real, neighbourTolerance, 0, Attr::triggerPostLoad, "Two spheres are neighbours when their gap (centre distance minus both radii) is below this value [m]; >= 0. With 0 only overlapping (contacting) spheres are neighbours. An absolute length: for a tolerance in radii use :yref:`relativeTolerance`. A tolerance above 10 mean radii is refused (ValueError): the contour would be close to the convex hull, and such a value is almost always a relative one given here by mistake."))
		((Real, relativeTolerance, NaN, Attr::triggerPostLoad, "Neighbour tolerance relative to the mean radius of the spheres considered [-] (like YADE's aabbEnlargeFactor is relative): the gap tolerance used is relativeTolerance * mean radius, recomputed at each identification. NaN (default): use :yref:`neighbourTolerance`. Setting both (a finite relativeTolerance and a non-zero neighbourTolerance) is an error."))
		((Real, tolerance, 0, Attr::readonly, "Gap tolerance used in the last identification [m] (:yref:`neighbourTolerance`, or :yref:`relativeTolerance` times the mean radius)."))
		((Real, meanRadius, 0, Attr::readonly, "Mean radius of the spheres considered in the last identification [m]; 0 before the first and when there were none. :yref:`relativeTolerance` is relative to it, and :yref:`BoundaryPressure` refuses a thickness above 10 times it."))
		((long, maxPairsPerSphere, 100, Attr::triggerPostLoad, "Cap on the neighbour pairs, per sphere considered [-]: beyond it the identification raises ValueError before building the rest of the graph (a tolerance far too large otherwise builds millions of pairs)."))
		((int, mask, 0, , "If non-zero, only spheres with ``groupMask & mask`` are considered [-]."))
		((bool, keepOnFailure, true, , "When the walk (and the fallback) fails: keep the last successful boundary and segments (true) or empty them (false). :yref:`status` reports the failure in both cases; the failed contour is in :yref:`failedContour`."))
		((bool, moveExcluded, false, , "After a successful identification, move each excluded sphere along the line to its nearest contour sphere until first contact (the paper's optional routine); a move never creates an overlap. Off by default."))
		((std::vector<int>, boundary, , Attr::readonly, "Body ids of the contour in counter-clockwise order, starting at the left-most sphere. A sphere may appear twice where the contour goes out along a dangling chain and back. The last entry connects back to the first."))
		((std::vector<int>, excluded, , Attr::readonly, "Ids of spheres of the walked group that lie outside the contour: by design for ``'smallestDeviation'``, a failure for ``'mostRight'``."))
		((std::vector<int>, detached, , Attr::readonly, "Ids of spheres outside the largest connected group (not walked)."))
		((std::vector<int>, left, , Attr::readonly, "Ids of the left segment (strictly between the top-left and bottom-left corners), counter-clockwise, unique."))
		((std::vector<int>, bottom, , Attr::readonly, "Ids of the bottom segment (bottom-left to bottom-right corner, both included), counter-clockwise, unique."))
		((std::vector<int>, right, , Attr::readonly, "Ids of the right segment (strictly between the bottom-right and top-right corners), counter-clockwise, unique."))
		((std::vector<int>, top, , Attr::readonly, "Ids of the top segment (top-right to top-left corner, both included), counter-clockwise, unique."))
		((std::string, segmentMode, "corners", Attr::triggerPostLoad, "How the contour is split into segments: ``'corners'`` (by the four extremal corners, see :yref:`left`) or ``'drivenLayers'`` (a shear box: :yref:`top` and :yref:`bottom` are the contour spheres in contact with a body of :yref:`topMask` / :yref:`bottomMask`, :yref:`left` the contour run from the top contacts down to the bottom ones, :yref:`right` the run from the bottom up to the top; runs between two contacts with the same layer, such as a bump on a driven surface, belong to no segment). Works for the parallelogram a sheared box becomes, where corners do not. After a failed identification that kept no boundary, the segments are empty."))
		((int, topMask, 0, Attr::triggerPostLoad, "groupMask bits of the top driven layer (``segmentMode='drivenLayers'``): a contour sphere in a real interaction with a body with ``groupMask & topMask`` touches the top layer [-]."))
		((int, bottomMask, 0, Attr::triggerPostLoad, "groupMask bits of the bottom driven layer (``segmentMode='drivenLayers'``), disjoint from :yref:`topMask` [-]."))
		((std::vector<Vector3r>, normals, , Attr::readonly, "Unit outward normal of each :yref:`boundary` entry (z = 0), from the identification's positions: the direction of a_k = 1/2 rot(p[k+1] - p[k-1]) with p the centres of the entry's contour neighbours and rot(x, y) = (y, -x). At the tip of a dangling chain (both neighbours the same sphere) a_k = 0: the normal then points along the chain, away from it, and the weight is 0. A sphere that appears twice gets one normal per entry [-]."))
		((std::vector<Real>, weights, , Attr::readonly, "Length of contour each :yref:`boundary` entry carries [m]: |a_k| (see :yref:`normals`), the distance between the midpoints of its two contour edges. A pressure p on a thickness t puts -p t weight normal on the entry, exactly the pressure on the polygon of centres with each edge's share split half to each end; so sum(weights * normals) = 0 on the closed contour, and sum(weights) <= perimeter (equal where the contour is straight). 0 at the tip of a dangling chain; along a chain walked out and back the two entries of a sphere get opposite loads."))
		((Real, area, 0, Attr::readonly, "Area enclosed by the polygon of the contour's centres [m^2] (shoelace, > 0 counter-clockwise; a chain walked out and back adds nothing). Smaller than the area inside the spheres' outer surface by about a mean radius times the perimeter."))
		((Real, perimeter, 0, Attr::readonly, "Length of the polygon of the contour's centres [m]; a dangling chain counts twice (out and back)."))
		((std::vector<int>, segmentOf, , Attr::readonly, "Segment of each :yref:`boundary` entry: 0 left, 1 bottom, 2 right, 3 top, -1 none (``'drivenLayers'``: a run between two contacts with the same layer) [-]. Per entry, so an id that repeats is unambiguous."))
		((std::vector<int>, segmentStart, , Attr::readonly, "Index in :yref:`boundary` of the first entry of each segment, in the order left, bottom, right, top (-1: empty). The segment runs counter-clockwise from segmentStart to :yref:`segmentEnd` (inclusive), wrapping past the last entry; entries of that range with another :yref:`segmentOf` (a bump on a driven surface) are not in it [-]."))
		((std::vector<int>, segmentEnd, , Attr::readonly, "Index in :yref:`boundary` of the last entry of each segment (left, bottom, right, top; -1: empty), see :yref:`segmentStart` [-]."))
		((std::vector<int>, logIter, , Attr::hidden, "Iteration of each identification whose primary method failed (see :yref:`failureLog`)."))
		((std::vector<std::string>, logPrimary, , Attr::hidden, "Primary status of each logged identification."))
		((std::vector<std::string>, logStatus, , Attr::hidden, "Final status of each logged identification."))
		((std::vector<std::string>, logMethod, , Attr::hidden, "Method used in each logged identification."))
		((std::vector<int>, logKept, , Attr::hidden, "keptPrevious of each logged identification."))
		((std::vector<int>, triggerIds, , Attr::hidden, "The move trigger's spheres: the boundary at the last identification (saved with the scene, so a loaded scene resumes the trigger)."))
		((std::vector<Vector3r>, triggerPoints, , Attr::hidden, "Per :yref:`triggerIds` entry: x and y at the last identification [m] and the allowed move squared [m^2]."))
		((std::vector<int>, failedContour, , Attr::readonly, "Ids visited by the last walk that failed (for diagnosis); empty after a success."))
		((std::string, status, "notRun", Attr::readonly, "Outcome of the last identification: ``'ok'`` or the failure kind (see :yref:`failureKinds`); ``'notRun'`` before the first."))
		((std::string, primaryStatus, "notRun", Attr::readonly, "Outcome of the primary method in the last identification (differs from :yref:`status` when the fallback ran)."))
		((std::string, usedMethod, "", Attr::readonly, "Method whose walk produced the last result."))
		((bool, keptPrevious, false, Attr::readonly, "True when the last identification failed and the previous boundary was kept."))
		((long, nIdentify, 0, Attr::readonly, "Number of identifications run [-]."))
		((long, nFallback, 0, Attr::readonly, "Number of identifications in which the fallback ran [-]."))
		((long, nMoved, 0, Attr::readonly, "Cumulative number of excluded spheres moved by :yref:`moveExcluded` [-]."))
		((long, nNeighbourPairs, 0, Attr::readonly, "Neighbour pairs in the last identification [-]."))
		((std::vector<int>, failureCount, std::vector<int>(bnd::kFailureKinds, 0), Attr::readonly, "Cumulative count per outcome of the primary method, in the order of :yref:`failureKinds` (index 0 counts successes) [-]. :yref:`failureCounts` gives the same as a dict."))
		, /*ctor*/ accepted = settings(); parseModes();
		, /*py*/
		.def("identify", &BoundaryIdentifier::identifyPy, "Identify the boundary now, whatever the period.")
		.def("abiMembers", &abiMembersPy, "The members of YADE's classes whose layout the plugin checks against the running YADE at the first step of any of its engines, as one string 'Class.member, ...'; runs the check (RuntimeError naming the members that differ).").staticmethod("abiMembers")
		.add_property("failureLog", &BoundaryIdentifier::failureLogPy, "Every identification whose primary method failed, as a list of dicts {iter, primaryStatus, status, usedMethod, keptPrevious}: status 'ok' means the fallback took over; otherwise the previous boundary was kept (keptPrevious 1) or the segments were emptied.")
		.add_property("failureCounts", &BoundaryIdentifier::failureCountsPy, "Cumulative outcomes of the primary method per kind, as a dict {kind: count} [-].")
		.add_static_property("failureKinds", &BoundaryIdentifier::failureKindsPy)
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(BoundaryIdentifier);

} // namespace yade
