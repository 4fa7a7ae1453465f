// Boundary identification of a 2D disk assembly (Živković et al. 2014, section 2).
// Plain C++17, no YADE include: the engine in ../engines is a thin adapter over this file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace bnd {

// Disks in the x-y plane; index i is the caller's particle, ids are the caller's to keep.
struct Disks {
	std::vector<double> x, y, r; // centre coordinates and radius [m]
	std::size_t         size() const { return x.size(); }
};

// Symmetric neighbour graph in compressed rows: neighbours of i are
// adj[start[i]] .. adj[start[i+1]-1], sorted by index.
struct NeighbourGraph {
	std::vector<std::int64_t> start;
	std::vector<std::int32_t> adj;
	std::size_t               degree(std::size_t i) const { return std::size_t(start[i + 1] - start[i]); }
	std::size_t               edgeCount() const { return adj.size() / 2; }
};

// A bad particle: the message names its index; `index` lets a caller name its own id instead.
struct BadParticle : std::invalid_argument {
	std::size_t index;
	std::string problem; // e.g. "has a negative radius"
	BadParticle(std::size_t i, const std::string& what)
	        : std::invalid_argument("particle " + std::to_string(i) + " " + what), index(i), problem(what) {}
};

// Too many neighbour pairs (see Options::maxNeighbourPairs).
struct TooManyPairs : std::invalid_argument {
	using std::invalid_argument::invalid_argument;
};

// Checks sizes, finiteness (NaN/inf coordinate or radius), negative radius and tolerance.
// Throws BadParticle for the first bad particle, std::invalid_argument for the rest.
void validate(const Disks& d, double neighbourTolerance);

// Pairs whose gap |c_i - c_j| - r_i - r_j is below neighbourTolerance [m]; cell grid, O(N).
// With maxPairs > 0, throws TooManyPairs as soon as more pairs than that are found (before storing them all).
NeighbourGraph buildNeighbourGraph(const Disks& d, double neighbourTolerance, std::size_t maxPairs = 0);

enum class Method {
	mostRight,        // eq. 1-2: the candidate with the most clockwise turn (hugs the outside)
	smallestDeviation // eq. 3-5 with atan2: the candidate with the smallest |turn angle|
};
const char*        methodName(Method m);
Method             parseMethod(const std::string& s); // throws std::invalid_argument
std::vector<std::string> methodNames();

enum class Failure {
	none,            // closed contour, nothing wrong found
	deadEnd,         // the current particle had no candidate for the next one
	stepBound,       // the walk exceeded its hard step bound (safety net; see kStepBoundFactor)
	cycleMissesStart,// the walk entered a closed loop of directed edges that does not contain the start edge
	selfCrossing,    // two contour segments cross (too large a tolerance, paper Fig. 3)
	particlesOutside,// particles of the walked group lie outside the contour beyond what the method allows
	clockwise        // the closed contour encloses a negative area: the walk went round the wrong way
};
const char*              failureName(Failure f);
std::vector<std::string> failureNames(); // in enum order, "ok" first
constexpr int            kFailureKinds = 7;

// The walk may take at most kStepBoundFactor * (number of edges) + 4 steps.
constexpr std::size_t kStepBoundFactor = 2;

struct WalkResult {
	Method                    method = Method::mostRight;
	Failure                   failure = Failure::none;
	std::vector<std::int32_t> contour;  // particle indices, counter-clockwise, contour[0] = start; may repeat
	std::vector<std::int32_t> excluded; // walked-group particles outside the contour (smallestDeviation by design)
	std::size_t               steps = 0;
	double                    signedArea = 0; // of the contour polygon of centres [m^2], > 0 when counter-clockwise
};

// Walks one method from `start` over `g`; `group` flags the particles of start's connected group.
WalkResult walk(const Disks& d, const NeighbourGraph& g, std::int32_t start, const std::vector<char>& inGroup, Method m);

struct Segments {
	// Unique particle indices in counter-clockwise order along each side. Corners belong to the
	// bottom and top segments (the driven ones in a shear box); left and right hold what lies strictly between.
	std::vector<std::int32_t> left, bottom, right, top;
	// Segment of each contour entry (SegmentCode of contour.hpp: 0 left, 1 bottom, 2 right, 3 top, -1 none), by
	// position along the contour: an entry that repeats keeps the code of its own position.
	std::vector<std::int8_t> code;
};
// Corners are the contour particles extremal in (u+v), (u-v), (u+v), (v-u) with u, v the coordinates
// scaled to the contour's bounding box, searched in that order along the contour.
Segments splitSegments(const Disks& d, const std::vector<std::int32_t>& contour);

// Sides of a shear box between its driven layers. marks[k] tells what contour entry k touches: 'T' the
// top driven layer, 'B' the bottom one, anything else neither. Walking the counter-clockwise contour, the
// entries met between a 'T' run and the next 'B' run form the left side, those between a 'B' run and the
// next 'T' run the right side (unique, in contour order); runs between two 'T' (or two 'B') runs, such as
// a bump on a driven surface, belong to neither. Works for the parallelogram a sheared box becomes, where
// corner-based segments do not. Both sides are empty when there is no 'T' or no 'B' mark.
// `code`, if given, receives each entry's segment: 'T' top, 'B' bottom, the left and right runs, -1 the rest.
void drivenSides(const std::vector<std::int32_t>& contour, const std::vector<char>& marks, std::vector<std::int32_t>& left,
                 std::vector<std::int32_t>& right, std::vector<std::int8_t>* code = nullptr);

struct Options {
	Method      method = Method::mostRight;
	bool        useFallback = false;
	Method      fallback = Method::smallestDeviation;
	double      neighbourTolerance = 0; // [m]
	std::size_t maxNeighbourPairs  = 0; // > 0: identify throws TooManyPairs beyond this many pairs
};

struct Result {
	Failure                   failure = Failure::none; // of the walk whose result is returned
	Failure                   primaryFailure = Failure::none;
	Method                    usedMethod = Method::mostRight;
	bool                      fallbackUsed = false;
	std::vector<std::int32_t> contour, excluded;
	std::vector<std::int32_t> detached; // particles not in the start particle's connected group
	Segments                  segments;
	std::int32_t              start = -1;
	std::size_t               neighbourPairs = 0;
};

// The whole routine: validate, neighbour graph, start at the left-most particle (smallest x - r) of the
// largest connected group (others reported as `detached`), walk the primary method and, if it fails and
// a fallback is set, the fallback. Returns the result of the last walk tried. Empty input gives an empty
// result with failure none.
Result identify(const Disks& d, const Options& opt);

// Moves each excluded particle towards the contour: along the line to its nearest contour particle, by the
// largest fraction of the way that keeps every gap >= 0 with all particles (first contact solved exactly, then
// confirmed on the rounded position, halving the step up to 30 times).
// Returns the number of particles moved; positions in `d` are updated in place. Never creates an overlap
// that was not there before.
std::size_t relocateExcluded(Disks& d, const std::vector<std::int32_t>& excluded, const std::vector<std::int32_t>& contour);

} // namespace bnd
