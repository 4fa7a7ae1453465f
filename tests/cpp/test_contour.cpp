// Contour geometry, segment codes and ranges, and the guards of the neighbour graph.
#include "boundary.hpp"
#include "contour.hpp"
#include "test_rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace bnd;
using Codes = std::vector<std::int8_t>;

namespace {
double sum(const std::vector<double>& v)
{
	double s = 0;
	for (double x : v)
		s += x;
	return s;
}
} // namespace

TEST(ContourGeometry, UnitSquare)
{
	const std::vector<double> x{ 0, 1, 1, 0 }, y{ 0, 0, 1, 1 };
	const ContourGeometry     g = contourGeometry(x, y);
	EXPECT_DOUBLE_EQ(g.area, 1.0);
	EXPECT_DOUBLE_EQ(g.perimeter, 4.0);
	for (int k = 0; k < 4; ++k)
		EXPECT_DOUBLE_EQ(g.weight[size_t(k)], std::sqrt(0.5)); // half the diagonal between its neighbours
	// outward: the corner (0, 0) points to (-1, -1)/sqrt 2, the corner (1, 1) to (1, 1)/sqrt 2
	EXPECT_NEAR(g.nx[0], -std::sqrt(0.5), 1e-15);
	EXPECT_NEAR(g.ny[0], -std::sqrt(0.5), 1e-15);
	EXPECT_NEAR(g.nx[2], std::sqrt(0.5), 1e-15);
	EXPECT_NEAR(g.ny[2], std::sqrt(0.5), 1e-15);
}

TEST(ContourGeometry, StraightEdgeEntriesCarryTheirLength)
{
	// a 3 x 1 rectangle with entries every unit: the mid-edge entries carry exactly 1 and point straight out
	const std::vector<double> x{ 0, 1, 2, 3, 3, 2, 1, 0 }, y{ 0, 0, 0, 0, 1, 1, 1, 1 };
	const ContourGeometry     g = contourGeometry(x, y);
	EXPECT_DOUBLE_EQ(g.weight[1], 1.0);
	EXPECT_DOUBLE_EQ(g.nx[1], 0.0);
	EXPECT_DOUBLE_EQ(g.ny[1], -1.0);
	EXPECT_DOUBLE_EQ(g.ny[5], 1.0);
	EXPECT_DOUBLE_EQ(g.area, 3.0);
	EXPECT_DOUBLE_EQ(g.perimeter, 8.0);
	EXPECT_LT(sum(g.weight), g.perimeter); // the corners cut across
}

TEST(ContourGeometry, DanglingChainTipAndRepeatedEntry)
{
	// unit square with a chain (1,1) -> (2,1) walked out and back: entries 2 and 4 are the same point
	const std::vector<double> x{ 0, 1, 1, 2, 1, 0 }, y{ 0, 0, 1, 1, 1, 1 };
	const ContourGeometry     g = contourGeometry(x, y);
	EXPECT_DOUBLE_EQ(g.weight[3], 0.0); // the tip: both neighbours coincide
	EXPECT_DOUBLE_EQ(g.nx[3], 1.0);     // pointing along the chain, away from it
	EXPECT_DOUBLE_EQ(g.ny[3], 0.0);
	EXPECT_DOUBLE_EQ(g.area, 1.0);      // the chain encloses nothing
	EXPECT_DOUBLE_EQ(g.perimeter, 6.0); // and counts out and back
	double fx = 0, fy = 0;
	for (size_t k = 0; k < x.size(); ++k) {
		fx += g.weight[k] * g.nx[k];
		fy += g.weight[k] * g.ny[k];
	}
	EXPECT_NEAR(fx, 0, 1e-15);
	EXPECT_NEAR(fy, 0, 1e-15);
	// fewer than 3 entries: no load anywhere, normals still unit or zero
	const ContourGeometry two = contourGeometry({ 0, 1 }, { 0, 0 });
	EXPECT_EQ(two.weight, (std::vector<double>{ 0, 0 }));
	EXPECT_DOUBLE_EQ(two.nx[1], 1.0);
	EXPECT_THROW(contourGeometry({ 0, 1 }, { 0 }), std::invalid_argument);
}

TEST(ContourGeometry, LoadsOfAClosedPolygonHaveNoResultantAndAnIsotropicMoment)
{
	// a random star-shaped counter-clockwise polygon: sum a_k = 0 and sum x_k (x) a_k = area * identity,
	// which is why a pressure p on the whole contour gives the Love-Weber stress -p I over that area
	testutil::Rng rng(7);
	for (int trial = 0; trial < 20; ++trial) {
		const int           n = 5 + int(rng.below(60));
		std::vector<double> x(static_cast<size_t>(n)), y(static_cast<size_t>(n));
		for (int k = 0; k < n; ++k) {
			const double t = 2 * M_PI * k / n, r = rng.uniform(1.0, 1.5);
			x[size_t(k)]   = 3 + r * std::cos(t);
			y[size_t(k)]   = -2 + r * std::sin(t);
		}
		const ContourGeometry g = contourGeometry(x, y);
		double                sx = 0, sy = 0, mxx = 0, mxy = 0, myx = 0, myy = 0;
		for (size_t k = 0; k < x.size(); ++k) {
			double ax, ay;
			loadVector(x, y, k, ax, ay);
			EXPECT_NEAR(ax, g.weight[k] * g.nx[k], 1e-14);
			EXPECT_NEAR(ay, g.weight[k] * g.ny[k], 1e-14);
			sx += ax;
			sy += ay;
			mxx += x[k] * ax;
			mxy += x[k] * ay;
			myx += y[k] * ax;
			myy += y[k] * ay;
		}
		EXPECT_NEAR(sx, 0, 1e-13);
		EXPECT_NEAR(sy, 0, 1e-13);
		EXPECT_GT(g.area, 0);
		EXPECT_NEAR(mxx, g.area, 1e-12);
		EXPECT_NEAR(myy, g.area, 1e-12);
		EXPECT_NEAR(mxy, 0, 1e-12);
		EXPECT_NEAR(myx, 0, 1e-12);
	}
}

TEST(SegmentRanges, ContiguousWrappingBumpsAndEmpty)
{
	int s[kSegments], e[kSegments];
	// left wraps past the end, a bump (-1) inside top, no right
	const Codes code{ kLeft, kBottom, kBottom, kTop, kNoSegment, kTop, kLeft, kLeft };
	segmentRanges(code, s, e);
	EXPECT_EQ(s[kLeft], 6);
	EXPECT_EQ(e[kLeft], 0);
	EXPECT_EQ(s[kBottom], 1);
	EXPECT_EQ(e[kBottom], 2);
	EXPECT_EQ(s[kRight], -1);
	EXPECT_EQ(e[kRight], -1);
	EXPECT_EQ(s[kTop], 3);
	EXPECT_EQ(e[kTop], 5);
	// one segment everywhere: the whole contour from its first entry
	segmentRanges(Codes(5, kTop), s, e);
	EXPECT_EQ(s[kTop], 0);
	EXPECT_EQ(e[kTop], 4);
	segmentRanges(Codes{}, s, e);
	EXPECT_EQ(s[kLeft], -1);
}

TEST(SegmentCodes, CornerSplitCodesAgreeWithTheLists)
{
	// 5 x 4 square lattice, walked by identify: each entry's code is the segment list holding its id
	Disks d;
	for (int j = 0; j < 4; ++j)
		for (int i = 0; i < 5; ++i) {
			d.x.push_back(2.0 * i);
			d.y.push_back(2.0 * j);
			d.r.push_back(1.0);
		}
	Options opt;
	opt.neighbourTolerance = 0.1;
	const Result r         = identify(d, opt);
	ASSERT_EQ(r.failure, Failure::none);
	ASSERT_EQ(r.segments.code.size(), r.contour.size());
	const std::vector<std::int32_t>* lists[kSegments] = { &r.segments.left, &r.segments.bottom, &r.segments.right, &r.segments.top };
	for (size_t k = 0; k < r.contour.size(); ++k) {
		const int c = r.segments.code[k];
		ASSERT_GE(c, 0);
		const auto& l = *lists[c];
		EXPECT_NE(std::find(l.begin(), l.end(), r.contour[k]), l.end()) << "entry " << k;
	}
}

TEST(SegmentCodes, DrivenSidesCodes)
{
	const std::vector<std::int32_t> contour{ 1, 2, 3, 10, 11, 4, 5, 12, 13, 14, 15, 16, 17, 0 };
	const std::vector<char>         marks{ '.', '.', '.', 'B', 'B', '.', '.', 'T', 'T', '.', '.', 'T', 'T', '.' };
	std::vector<std::int32_t>       left, right;
	Codes                           code;
	drivenSides(contour, marks, left, right, &code);
	const Codes want{ kLeft, kLeft, kLeft, kBottom, kBottom, kRight, kRight, kTop, kTop, kNoSegment, kNoSegment, kTop, kTop, kLeft };
	EXPECT_EQ(code, want);
}

TEST(NeighbourGraphGuards, PairCapAndBadParticleIndex)
{
	Disks d;
	for (int i = 0; i < 200; ++i) {
		d.x.push_back(1e-3 * (i % 20) * 2);
		d.y.push_back(1e-3 * (i / 20) * 2);
		d.r.push_back(1e-3);
	}
	// a tolerance in radii given as metres (0.3 m for 1 mm disks): every pair is a neighbour
	EXPECT_THROW(buildNeighbourGraph(d, 0.3, 1000), TooManyPairs);
	EXPECT_NO_THROW(buildNeighbourGraph(d, 1e-4, 1000));
	Options opt;
	opt.neighbourTolerance = 0.3;
	opt.maxNeighbourPairs  = 2000;
	EXPECT_THROW(identify(d, opt), TooManyPairs);
	d.r[17] = -1;
	try {
		validate(d, 0);
		FAIL() << "no throw";
	} catch (const BadParticle& e) {
		EXPECT_EQ(e.index, 17u);
	}
}
