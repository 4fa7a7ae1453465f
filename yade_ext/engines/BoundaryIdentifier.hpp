// YADE adapter of the boundary identification core (../core/boundary.hpp).
#pragma once

#include <core/Scene.hpp>
#include <pkg/common/PeriodicEngines.hpp>

#include "../core/boundary.hpp"

namespace yade {

class BoundaryIdentifier : public PeriodicEngine {
	bnd::Disks                disks;   // gathered x, y, r of the spheres considered
	std::vector<Body::id_t>   bodyOf;  // index in `disks` -> body id
	std::vector<int>          toIds(const std::vector<std::int32_t>& idx) const;
	void                      gather();

public:
	void                action() override { identify(); }
	void                identify();
	void                identifyPy(); // from Python: on the current scene (a loaded engine may hold a stale one)
	boost::python::dict failureCountsPy() const;
	boost::python::list failureLogPy() const;
	void                drivenSegments(); // segmentMode 'drivenLayers'
	std::vector<char>   marks;            // buffer: what each contour entry touches
	static std::vector<std::string> failureKindsPy() { return bnd::failureNames(); }
	void                checkSettings() const; // throws std::invalid_argument naming the attribute
	void                postLoad(BoundaryIdentifier&) { checkSettings(); }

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
		"Only bodies with a Sphere shape are considered (walls, facets, clump bodies are ignored; clump members "
		"that are spheres count as spheres); x and y of their centres are used (a 2D scene, typically "
		"``blockedDOFs='zXY'``); if the centres' z differ by more than half the smallest radius, identify() raises ValueError. A PeriodicEngine: set ``iterPeriod`` to re-identify as the assembly deforms; "
		"place it anywhere in O.engines (it only reads positions, unless :yref:`moveExcluded` is set, in which case "
		"place it before NewtonIntegrator). :yref:`identify` runs it immediately.",
		((std::string, method, "mostRight", Attr::triggerPostLoad, "Primary rule: ``'mostRight'`` or ``'smallestDeviation'``."))
		((std::string, fallback, "", Attr::triggerPostLoad, "Secondary rule tried when the primary fails: ``''`` (none) or the other method."))
		((Real, neighbourTolerance, 0, Attr::triggerPostLoad, "Two spheres are neighbours when their gap (centre distance minus both radii) is below this value [m]; >= 0. With 0 only overlapping (contacting) spheres are neighbours."))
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
		((std::vector<int>, logIter, , Attr::hidden, "Iteration of each identification whose primary method failed (see :yref:`failureLog`)."))
		((std::vector<std::string>, logPrimary, , Attr::hidden, "Primary status of each logged identification."))
		((std::vector<std::string>, logStatus, , Attr::hidden, "Final status of each logged identification."))
		((std::vector<std::string>, logMethod, , Attr::hidden, "Method used in each logged identification."))
		((std::vector<int>, logKept, , Attr::hidden, "keptPrevious of each logged identification."))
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
		, /*ctor*/
		, /*py*/
		.def("identify", &BoundaryIdentifier::identifyPy, "Identify the boundary now, whatever the period.")
		.add_property("failureLog", &BoundaryIdentifier::failureLogPy, "Every identification whose primary method failed, as a list of dicts {iter, primaryStatus, status, usedMethod, keptPrevious}: status 'ok' means the fallback took over; otherwise the previous boundary was kept (keptPrevious 1) or the segments were emptied.")
		.add_property("failureCounts", &BoundaryIdentifier::failureCountsPy, "Cumulative outcomes of the primary method per kind, as a dict {kind: count} [-].")
		.add_static_property("failureKinds", &BoundaryIdentifier::failureKindsPy, "Outcome kinds in the order of :yref:`failureCount`: ok, deadEnd (no candidate next sphere), stepBound (walk exceeded 2*edges+4 steps), cycleMissesStart (closed a loop without the start), selfCrossing (contour crosses itself, too large a tolerance), particlesOutside (spheres outside the contour beyond what the method allows), clockwise (the closed contour encloses a negative area).")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(BoundaryIdentifier);

// Diagnostic engine for the ABI check of the build: reads one body's state as this plugin's compiled
// layout sees it and adds a known force. A wrong compile define shifts members and shows up here.
class ExtAbiProbe : public GlobalEngine {
public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(ExtAbiProbe, GlobalEngine,
		"ABI check of the yade_ext plugin: each step, reads body :yref:`ExtAbiProbe.id` as compiled here and adds :yref:`ExtAbiProbe.force` to it. Tests compare what it read with what Python set.",
		((int, id, 0, , "Body id to read [-]."))
		((Vector3r, force, Vector3r::Zero(), , "Force added to the body each step [N]."))
		((Vector3r, readPos, Vector3r::Zero(), Attr::readonly, "Position read [m]."))
		((Vector3r, readVel, Vector3r::Zero(), Attr::readonly, "Velocity read [m/s]."))
		((Real, readMass, 0, Attr::readonly, "Mass read [kg]."))
		((Real, readRadius, 0, Attr::readonly, "Sphere radius read [m] (NaN if not a sphere)."))
		((long, readIter, -1, Attr::readonly, "Scene iteration read [-]."))
		((Real, readDt, 0, Attr::readonly, "Scene time step read [s]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(ExtAbiProbe);

} // namespace yade
