// Geometry of an identified contour and the loads a pressure puts on it. Plain C++17, no YADE include.
#pragma once

#include <cstdint>
#include <vector>

namespace bnd {

// Segment of each contour entry, in the order the engines list them.
enum SegmentCode : std::int8_t { kNoSegment = -1, kLeft = 0, kBottom = 1, kRight = 2, kTop = 3 };
constexpr int kSegments = 4;

// Geometry of a closed contour given by its entries' centres in order (counter-clockwise; the last entry
// connects back to the first; an entry may repeat where the contour runs out along a dangling chain and back).
//   load vector a_k = 1/2 rot(p[k+1] - p[k-1]), rot(x, y) = (y, -x): outward for a counter-clockwise contour;
//     a uniform pressure p on the polygon's edges, each edge's share split half to each end, puts -p a_k on
//     entry k (per unit thickness). Its length is the distance between the midpoints of the entry's two edges.
//   weight[k] = |a_k| [m], normal[k] = a_k / |a_k|. Where a_k vanishes (the tip of a dangling chain, whose two
//     neighbours coincide, or a contour of fewer than 3 entries) the weight is 0 and the normal points from the
//     previous entry to this one (along the chain, away from it), or is (0, 0) if the two coincide.
//   Sum over entries of weight * normal = 0 exactly (a closed polygon), so a pressure on the whole contour
//   has no resultant; sum of weights <= perimeter, equal where the contour is straight.
//   area: signed shoelace area of the polygon of centres [m^2] (> 0 counter-clockwise; a chain walked out and
//     back adds nothing); perimeter: sum of its edge lengths [m] (a chain walked out and back counts twice).
struct ContourGeometry {
	std::vector<double> nx, ny, weight;
	double              area = 0, perimeter = 0;
};
ContourGeometry contourGeometry(const std::vector<double>& x, const std::vector<double>& y);

// The load vector a_k of entry k (see contourGeometry) from the current centres.
void loadVector(const std::vector<double>& x, const std::vector<double>& y, std::size_t k, double& ax, double& ay);

// Where each segment lies along the contour, from the entries' segment codes: start[s] and end[s] are the
// first and last entry (inclusive, walking counter-clockwise, wrapping past the last entry) of the shortest
// cyclic range holding every entry of segment s; entries of the range with another code (a bump on a driven
// surface) keep their own code. Both are -1 for an empty segment.
void segmentRanges(const std::vector<std::int8_t>& code, int start[kSegments], int end[kSegments]);

} // namespace bnd
