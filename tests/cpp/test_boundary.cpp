// Unit tests of the YADE-independent boundary core (yade_ext/core/boundary.hpp).
// Every expectation below is derived from the geometry of the constructed case or from an independent
// brute-force check written here, never from a dump of the code's own output.
#include "boundary.hpp"
#include "test_rng.hpp"

#include <gtest/gtest.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

using namespace bnd;
using Idx = std::vector<std::int32_t>;

namespace {

constexpr double kPi = 3.14159265358979323846;

using testutil::Rng;

void push(Disks& d, double x, double y, double r)
{
	d.x.push_back(x);
	d.y.push_back(y);
	d.r.push_back(r);
}

// nx * ny lattice with spacing 1 and radius 0.5 (touching neighbours), index = row * nx + col.
// Hexagonal: odd rows shifted by 0.5, rows sqrt(3)/2 apart.
Disks lattice(int nx, int ny, bool hex, double r = 0.5)
{
	Disks d;
	for (int j = 0; j < ny; ++j)
		for (int i = 0; i < nx; ++i)
			push(d, i + (hex && (j % 2) ? 0.5 : 0.0), hex ? j * std::sqrt(3.0) / 2 : double(j), r);
	return d;
}

// The outer ring of such a lattice, counter-clockwise from the bottom-left particle: bottom row left to
// right, the last particle of each inner row upwards, top row right to left, first particle of each inner row downwards.
Idx outerRing(int nx, int ny)
{
	Idx ring;
	for (int i = 0; i < nx; ++i)
		ring.push_back(i);
	for (int j = 1; j < ny - 1; ++j)
		ring.push_back(j * nx + nx - 1);
	for (int i = nx - 1; i >= 0; --i)
		ring.push_back((ny - 1) * nx + i);
	for (int j = ny - 2; j >= 1; --j)
		ring.push_back(j * nx);
	return ring;
}

Result run(const Disks& d, double tol, Method m = Method::mostRight)
{
	Options o;
	o.neighbourTolerance = tol;
	o.method             = m;
	return identify(d, o);
}

bool contains(const Idx& v, std::int32_t i) { return std::find(v.begin(), v.end(), i) != v.end(); }

// Independent point-in-polygon: winding number by summing signed angles; a point on a segment counts as inside.
bool insideOrOn(const Disks& d, const Idx& c, double px, double py)
{
	const std::size_t n = c.size();
	double            sum = 0;
	for (std::size_t k = 0; k < n; ++k) {
		const double ax = d.x[c[k]] - px, ay = d.y[c[k]] - py;
		const double bx = d.x[c[(k + 1) % n]] - px, by = d.y[c[(k + 1) % n]] - py;
		const double cross = ax * by - ay * bx, dot = ax * bx + ay * by;
		const double len = std::hypot(bx - ax, by - ay);
		if (std::fabs(cross) <= 1e-12 * (1 + len) && dot <= 0) return true; // on the segment (or on a vertex)
		sum += std::atan2(cross, dot);
	}
	return std::fabs(sum) > kPi; // winding number != 0
}

double signedArea(const Disks& d, const Idx& c)
{
	double a = 0;
	for (std::size_t k = 0; k < c.size(); ++k) {
		const auto i = c[k], j = c[(k + 1) % c.size()];
		a += 0.5 * (d.x[i] * d.y[j] - d.x[j] * d.y[i]);
	}
	return a;
}

// Brute-force: does any pair of contour segments cross properly?
bool bruteSelfCrossing(const Disks& d, const Idx& c)
{
	const std::size_t n = c.size();
	auto o = [&](std::int32_t a, std::int32_t b, std::int32_t p) {
		return (d.x[b] - d.x[a]) * (d.y[p] - d.y[a]) - (d.y[b] - d.y[a]) * (d.x[p] - d.x[a]);
	};
	for (std::size_t s = 0; s < n; ++s)
		for (std::size_t t = s + 1; t < n; ++t) {
			const auto a = c[s], b = c[(s + 1) % n], p = c[t], q = c[(t + 1) % n];
			if (a == p || a == q || b == p || b == q) continue;
			const double o1 = o(a, b, p), o2 = o(a, b, q), o3 = o(p, q, a), o4 = o(p, q, b);
			if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
		}
	return false;
}

// Is particle i exposed: does some ray from its centre reach infinity without touching any other disk grown
// by tol/2? Neighbours (gap < tol) then overlap when grown, so no ray from a particle strictly inside the
// contour of neighbour edges can escape; a particle on a convex-ish outer boundary has a wide free sector.
bool exposed(const Disks& d, std::size_t i, double tol, int directions = 720)
{
	for (int k = 0; k < directions; ++k) {
		const double ux = std::cos(2 * kPi * k / directions), uy = std::sin(2 * kPi * k / directions);
		bool         blocked = false;
		for (std::size_t j = 0; j < d.size() && !blocked; ++j) {
			if (j == i) continue;
			const double ox = d.x[j] - d.x[i], oy = d.y[j] - d.y[i], R = d.r[j] + tol / 2;
			const double t = ox * ux + oy * uy, dist2 = ox * ox + oy * oy;
			if (t < 0) blocked = dist2 < R * R;
			else blocked = dist2 - t * t < R * R;
		}
		if (!blocked) return true;
	}
	return false;
}

// The segments must split the unique contour particles: each exactly once over the four lists.
void expectSegmentsPartitionContour(const Result& r)
{
	std::multiset<std::int32_t> all;
	for (const Idx* s : { &r.segments.left, &r.segments.bottom, &r.segments.right, &r.segments.top })
		all.insert(s->begin(), s->end());
	const std::set<std::int32_t> unique(r.contour.begin(), r.contour.end());
	EXPECT_EQ(all.size(), unique.size());
	EXPECT_EQ(std::set<std::int32_t>(all.begin(), all.end()), unique);
}

// Is `c` the cyclic sequence `ring` rotated to start at c[0]?
bool cyclicEqual(const Idx& c, const Idx& ring)
{
	if (c.size() != ring.size() || c.empty()) return false;
	const auto it = std::find(ring.begin(), ring.end(), c[0]);
	if (it == ring.end()) return false;
	Idx rot(it, ring.end());
	rot.insert(rot.end(), ring.begin(), it);
	return rot == c;
}

// A jittered, polydisperse hexagonal packing: spacing 1, radii in [0.38, 0.449], centres moved by less than
// 0.05, so no two disks overlap (distance >= 0.9 > 2 * 0.449) and with tolerance 0.4 the neighbours are
// exactly the lattice neighbours (largest lattice gap 1.1 - 0.76 = 0.34, smallest second-neighbour gap
// sqrt(3) - 0.1 - 0.898 > 0.73). `holes` interior (non-ring) sites are left empty. Returns the particle
// index of every lattice site (-1 for a hole) in `site`.
Disks jitteredHex(int nx, int ny, std::uint64_t seed, int holes, std::vector<std::int32_t>& site)
{
	Rng               rng(seed);
	const Idx         ring = outerRing(nx, ny);
	std::vector<char> empty(std::size_t(nx * ny), 0);
	for (int h = 0; h < holes;) {
		const auto s = std::int32_t(rng.below(std::size_t(nx * ny)));
		if (contains(ring, s) || empty[std::size_t(s)]) continue;
		empty[std::size_t(s)] = 1;
		++h;
	}
	Disks d;
	site.assign(std::size_t(nx * ny), -1);
	for (int j = 0; j < ny; ++j)
		for (int i = 0; i < nx; ++i) {
			const std::size_t s = std::size_t(j * nx + i);
			if (empty[s]) continue;
			const double rho = 0.0499 * std::sqrt(rng.uniform(0, 1)), phi = rng.uniform(0, 2 * kPi);
			site[s] = std::int32_t(d.size());
			push(d, i + ((j % 2) ? 0.5 : 0.0) + rho * std::cos(phi), j * std::sqrt(3.0) / 2 + rho * std::sin(phi), rng.uniform(0.38, 0.449));
		}
	return d;
}

// Random sequential adsorption in an L x L box: radii in [rmin, rmax], no overlap (gap >= 0).
Disks rsa(std::size_t n, double L, double rmin, double rmax, std::uint64_t seed)
{
	Rng   rng(seed);
	Disks d;
	for (std::size_t tries = 0; d.size() < n && tries < 200000; ++tries) {
		const double x = rng.uniform(0, L), y = rng.uniform(0, L), r = rng.uniform(rmin, rmax);
		bool         ok = true;
		for (std::size_t j = 0; j < d.size() && ok; ++j)
			ok = std::hypot(x - d.x[j], y - d.y[j]) >= r + d.r[j];
		if (ok) push(d, x, y, r);
	}
	return d;
}

// Brute-force neighbour lists with the documented predicate gap = |c_i - c_j| - r_i - r_j < tol.
std::vector<Idx> bruteNeighbours(const Disks& d, double tol)
{
	std::vector<Idx> nb(d.size());
	for (std::size_t i = 0; i < d.size(); ++i)
		for (std::size_t j = i + 1; j < d.size(); ++j)
			if (std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]) - d.r[i] - d.r[j] < tol) {
				nb[i].push_back(std::int32_t(j));
				nb[j].push_back(std::int32_t(i));
			}
	for (auto& v : nb)
		std::sort(v.begin(), v.end());
	return nb;
}

void expectGraphIsBruteForce(const Disks& d, double tol)
{
	const NeighbourGraph   g  = buildNeighbourGraph(d, tol);
	const std::vector<Idx> nb = bruteNeighbours(d, tol);
	ASSERT_EQ(g.start.size(), d.size() + 1);
	std::size_t pairs = 0;
	for (std::size_t i = 0; i < d.size(); ++i) {
		const Idx got(g.adj.begin() + g.start[i], g.adj.begin() + g.start[i + 1]);
		EXPECT_EQ(got, nb[i]) << "neighbours of particle " << i;
		EXPECT_EQ(g.degree(i), nb[i].size());
		pairs += nb[i].size();
	}
	EXPECT_EQ(g.edgeCount(), pairs / 2);
}

// A 4 x 4 block of touching disks (spacing 1, radius 0.5, index = row * 4 + col) with a chain of `len`
// disks sticking out to the right of particle 7 = (3, 1), the first one `gap` away from the block.
Disks blockWithChain(int len, double gap = 0)
{
	Disks d = lattice(4, 4, false);
	for (int k = 0; k < len; ++k)
		push(d, 4 + gap + k, 1, 0.5);
	return d;
}

std::string invalidMessage(const Disks& d, double tol)
{
	try {
		validate(d, tol);
	} catch (const std::invalid_argument& e) {
		return e.what();
	}
	return "";
}

} // namespace

// ---------------------------------------------------------------- regular lattices

TEST(Lattice, SquareContourIsOuterRingCounterClockwise)
{
	const int   nx = 6, ny = 5;
	const Disks d  = lattice(nx, ny, false);
	const Result r = run(d, 0.1); // diagonals (gap 0.41) are not neighbours
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.primaryFailure, Failure::none);
	EXPECT_FALSE(r.fallbackUsed);
	EXPECT_EQ(r.start, 0);
	EXPECT_EQ(r.contour, outerRing(nx, ny));
	EXPECT_TRUE(r.excluded.empty());
	EXPECT_TRUE(r.detached.empty());
	EXPECT_EQ(r.neighbourPairs, std::size_t((nx - 1) * ny + nx * (ny - 1)));
	EXPECT_NEAR(signedArea(d, r.contour), (nx - 1) * (ny - 1), 1e-12);
	// segments: corners in bottom/top, left/right hold the rows strictly between
	EXPECT_EQ(r.segments.bottom, (Idx { 0, 1, 2, 3, 4, 5 }));
	EXPECT_EQ(r.segments.right, (Idx { 11, 17, 23 }));
	EXPECT_EQ(r.segments.top, (Idx { 29, 28, 27, 26, 25, 24 }));
	EXPECT_EQ(r.segments.left, (Idx { 18, 12, 6 }));
	expectSegmentsPartitionContour(r);
}

TEST(Lattice, SquareSmallestDeviationGivesTheSameRing)
{
	const Disks  d = lattice(5, 4, false);
	const Result r = run(d, 0.1, Method::smallestDeviation);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.usedMethod, Method::smallestDeviation);
	EXPECT_EQ(r.contour, outerRing(5, 4));
	EXPECT_TRUE(r.excluded.empty());
}

TEST(Lattice, HexagonalContourIsOuterRingIncludingZigZagEnds)
{
	// odd rows are shifted right, so the right side zig-zags: the ends of the even rows lie inside the
	// convex hull and still belong to the ring
	const int   nx = 6, ny = 5;
	const Disks d  = lattice(nx, ny, true);
	const Result r = run(d, 0.05);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.start, 0);
	EXPECT_EQ(r.contour, outerRing(nx, ny));
	EXPECT_TRUE(r.excluded.empty());
	EXPECT_TRUE(r.detached.empty());
	EXPECT_GT(signedArea(d, r.contour), 0);
	EXPECT_EQ(r.neighbourPairs, std::size_t(ny * (nx - 1) + (ny - 1) * (2 * nx - 1)));
	EXPECT_EQ(r.segments.bottom, (Idx { 0, 1, 2, 3, 4, 5 }));
	EXPECT_EQ(r.segments.right, (Idx { 11, 17, 23 }));
	EXPECT_EQ(r.segments.top, (Idx { 29, 28, 27, 26, 25, 24 }));
	EXPECT_EQ(r.segments.left, (Idx { 18, 12, 6 }));
	expectSegmentsPartitionContour(r);
}

TEST(Lattice, StartAtTheTopLeftCornerIsSplitCorrectly)
{
	// a hexagonal parallelogram leaning left: the left-most particle is the top-left corner, so the top
	// segment must end at the start again (contour position n)
	const int nx = 6, ny = 5;
	Disks     d;
	for (int j = 0; j < ny; ++j)
		for (int i = 0; i < nx; ++i)
			push(d, i - 0.5 * j, j * std::sqrt(3.0) / 2, 0.5);
	const Result r = run(d, 0.05);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.start, 24);
	EXPECT_EQ(r.contour, (Idx { 24, 18, 12, 6, 0, 1, 2, 3, 4, 5, 11, 17, 23, 29, 28, 27, 26, 25 }));
	EXPECT_EQ(r.segments.bottom, (Idx { 0, 1, 2, 3, 4, 5 }));
	EXPECT_EQ(r.segments.right, (Idx { 11, 17, 23 }));
	EXPECT_EQ(r.segments.top, (Idx { 29, 28, 27, 26, 25, 24 }));
	EXPECT_EQ(r.segments.left, (Idx { 18, 12, 6 }));
}

// ---------------------------------------------------------------- dense random packing

TEST(RandomPacking, MostRightEnclosesEverythingAndContourIsExposed)
{
	const int  nx = 14, ny = 11;
	const double tol = 0.4;
	for (std::uint64_t seed : { 1u, 2u, 3u, 4u, 5u }) {
		SCOPED_TRACE("seed " + std::to_string(seed));
		std::vector<std::int32_t> site;
		const Disks               d = jitteredHex(nx, ny, seed, 12, site);
		// sanity of the generator: no overlap anywhere
		for (std::size_t i = 0; i < d.size(); ++i)
			for (std::size_t j = i + 1; j < d.size(); ++j)
				ASSERT_GE(std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]), d.r[i] + d.r[j]);
		const Result r = run(d, tol);
		ASSERT_EQ(r.failure, Failure::none);
		EXPECT_TRUE(r.detached.empty());
		EXPECT_TRUE(r.excluded.empty());
		// start: smallest x - r, checked by brute force
		std::size_t lm = 0;
		for (std::size_t i = 1; i < d.size(); ++i)
			if (d.x[i] - d.r[i] < d.x[lm] - d.r[lm]) lm = i;
		EXPECT_EQ(r.start, std::int32_t(lm));
		ASSERT_FALSE(r.contour.empty());
		EXPECT_EQ(r.contour[0], r.start);
		EXPECT_GT(signedArea(d, r.contour), 0);
		EXPECT_FALSE(bruteSelfCrossing(d, r.contour));
		for (std::size_t i = 0; i < d.size(); ++i)
			EXPECT_TRUE(insideOrOn(d, r.contour, d.x[i], d.y[i])) << "particle " << i << " outside";
		// exposure: the contour particles are exactly the particles with a free escape ray
		const std::set<std::int32_t> on(r.contour.begin(), r.contour.end());
		for (std::size_t i = 0; i < d.size(); ++i)
			EXPECT_EQ(on.count(std::int32_t(i)) == 1, exposed(d, i, tol)) << "particle " << i;
		// and they are the lattice's outer ring, in order
		Idx ring;
		for (auto s : outerRing(nx, ny))
			ring.push_back(site[std::size_t(s)]);
		EXPECT_TRUE(cyclicEqual(r.contour, ring));
		expectSegmentsPartitionContour(r);
	}
}

// The neighbour graph and the search for particles outside the contour run in blocks on OpenMP's threads from
// 1000 particles up: with 1, 2 and 3 threads the graph is the brute-force one and identify gives the same result
// (an RSA packing: the contour leaves particles outside with the smallest-deviation walk and a tight tolerance).
TEST(RandomPacking, ThreadCountChangesNothing)
{
	const Disks packing = rsa(1500, 60, 0.4, 0.7, 11), square = lattice(40, 30, false);
	ASSERT_GE(packing.size(), 1000u);
#ifdef _OPENMP
	const int        saved  = omp_get_max_threads();
	std::vector<int> counts = { 1, 2, 3 };
#else
	std::vector<int> counts = { 1 };
#endif
	bool someExcluded = false;
	// a tight tolerance (groups detached), long ones (the walk fails), and a square lattice at a tolerance beyond a
	// diameter, whose walk closes after three particles and leaves the others outside (Fig. 3)
	for (const auto& c : { std::make_pair(&packing, 0.6), std::make_pair(&packing, 1.5), std::make_pair(&packing, 3.0), std::make_pair(&square, 1.1) }) {
		const Disks& d = *c.first;
		const double tol = c.second;
		Options opt;
		opt.method             = Method::mostRight;
		opt.neighbourTolerance = tol;
		std::vector<Result> got;
		for (int nth : counts) {
			SCOPED_TRACE("tolerance " + std::to_string(tol) + ", threads " + std::to_string(nth));
#ifdef _OPENMP
			omp_set_num_threads(nth);
#endif
			expectGraphIsBruteForce(d, tol);
			got.push_back(identify(d, opt));
		}
		EXPECT_FALSE(got[0].contour.empty());
		someExcluded = someExcluded || !got[0].excluded.empty();
		for (size_t k = 1; k < got.size(); ++k) {
			EXPECT_EQ(got[k].failure, got[0].failure);
			EXPECT_EQ(got[k].contour, got[0].contour);
			EXPECT_EQ(got[k].excluded, got[0].excluded);
			EXPECT_EQ(got[k].detached, got[0].detached);
			EXPECT_EQ(got[k].neighbourPairs, got[0].neighbourPairs);
		}
	}
#ifdef _OPENMP
	omp_set_num_threads(saved);
#endif
	EXPECT_TRUE(someExcluded); // the outside search had something to find
}

// ---------------------------------------------------------------- tolerance too large (paper Fig. 3)

TEST(ToleranceTooLarge, LongEdgesOnSquareLatticeAreAFailure)
{
	// tolerance 1.1 > diameter: second neighbours along a row (gap 1) become neighbours, and at (2,0) the
	// edge back to (0,0) is the most-right choice; the walk closes after three particles.
	const Disks  d = lattice(6, 5, false);
	const Result ok = run(d, 0.1);
	ASSERT_EQ(ok.failure, Failure::none);
	const Result r = run(d, 1.1);
	EXPECT_NE(r.failure, Failure::none);
	EXPECT_TRUE(r.failure == Failure::selfCrossing || r.failure == Failure::particlesOutside || r.failure == Failure::cycleMissesStart)
	        << failureName(r.failure);
	EXPECT_NE(r.contour, outerRing(6, 5));
	if (r.failure == Failure::particlesOutside) {
		EXPECT_FALSE(r.excluded.empty());
		for (auto i : r.excluded)
			EXPECT_FALSE(insideOrOn(d, r.contour, d.x[i], d.y[i]));
	}
}

TEST(ToleranceTooLarge, LongEdgeBridgesOverAParticleOutside)
{
	// a(0,0) and b(2,0) are neighbours only through the large tolerance; p below their edge hangs on q,
	// which sits just above it, and is too far from a and b to be a candidate: the walk a -> b passes
	// over p and leaves it outside.
	Disks d;
	push(d, 0, 0, 0.5);    // 0 a
	push(d, 2, 0, 0.5);    // 1 b
	push(d, 1, 1.8, 0.5);  // 2 t
	push(d, 1, 0.1, 0.5);  // 3 q
	push(d, 1, -2.0, 0.5); // 4 p: gap to a, b = 1.236 > tol, gap to q = 1.1 < tol
	const Result r = run(d, 1.2);
	EXPECT_EQ(r.failure, Failure::particlesOutside);
	EXPECT_EQ(r.contour, (Idx { 0, 1, 2 }));
	EXPECT_EQ(r.excluded, (Idx { 4 }));
	EXPECT_TRUE(r.detached.empty());
	// an adequate tolerance makes p detached and the rest a tree walked there and back: no failure
	const Result s = run(d, 0.9);
	EXPECT_EQ(s.failure, Failure::none);
	EXPECT_EQ(s.detached, (Idx { 4 }));
	EXPECT_EQ(s.contour, (Idx { 0, 3, 1, 3, 2, 3 }));
}

// ---------------------------------------------------------------- dangling chain (paper Fig. 4)

TEST(DanglingChain, ContourGoesOutAndBack)
{
	const Disks  d = blockWithChain(3); // chain 16, 17, 18 to the right of particle 7
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	const Idx expected { 0, 1, 2, 3, 7, 16, 17, 18, 17, 16, 7, 11, 15, 14, 13, 12, 8, 4 };
	EXPECT_EQ(r.contour, expected);
	EXPECT_EQ(std::count(r.contour.begin(), r.contour.end(), 16), 2);
	EXPECT_EQ(std::count(r.contour.begin(), r.contour.end(), 17), 2);
	EXPECT_EQ(std::count(r.contour.begin(), r.contour.end(), 18), 1); // the tip
	EXPECT_TRUE(r.excluded.empty());
	EXPECT_NEAR(signedArea(d, r.contour), 9, 1e-12); // the chain adds no area
	EXPECT_EQ(r.segments.right.size() + r.segments.left.size() + r.segments.top.size() + r.segments.bottom.size(), 15u);
	EXPECT_TRUE(contains(r.segments.right, 18) || contains(r.segments.bottom, 18) || contains(r.segments.top, 18));
	expectSegmentsPartitionContour(r);
}

TEST(DanglingChain, ChainAtTheStartParticle)
{
	// the chain sticks out to the left, so its tip is the start particle
	Disks d = lattice(4, 4, false);
	push(d, -1, 2, 0.5); // 16
	push(d, -2, 2, 0.5); // 17 tip, left-most
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.start, 17);
	const Idx expected { 17, 16, 8, 4, 0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 16 };
	EXPECT_EQ(r.contour, expected);
}

// ---------------------------------------------------------------- hole near the boundary

TEST(Hole, VoidNextToTheBoundaryStaysOffTheContour)
{
	const int nx = 7, ny = 7;
	Disks     full = lattice(nx, ny, false);
	// remove (1,2), (1,3), (1,4): a void one layer inside the left side
	const std::set<int> removed { 2 * nx + 1, 3 * nx + 1, 4 * nx + 1 };
	Disks               d;
	std::vector<std::int32_t> site(full.size(), -1);
	for (std::size_t s = 0; s < full.size(); ++s)
		if (!removed.count(int(s))) {
			site[s] = std::int32_t(d.size());
			push(d, full.x[s], full.y[s], full.r[s]);
		}
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	Idx ring;
	for (auto s : outerRing(nx, ny))
		ring.push_back(site[std::size_t(s)]);
	EXPECT_EQ(r.contour, ring);
	// the particles lining the void from inside are not on the outer contour
	for (int s : { 1 * nx + 1, 5 * nx + 1, 2 * nx + 2, 3 * nx + 2, 4 * nx + 2 })
		EXPECT_FALSE(contains(r.contour, site[std::size_t(s)])) << "site " << s;
	EXPECT_TRUE(r.excluded.empty());
	EXPECT_NEAR(signedArea(d, r.contour), 36, 1e-12);
}

TEST(Hole, DeepVoidInHexPacking)
{
	const int nx = 10, ny = 9;
	Disks     full = lattice(nx, ny, true);
	// a void of 4 sites around (4, 4)
	const std::set<int> removed { 4 * nx + 4, 4 * nx + 5, 3 * nx + 4, 5 * nx + 4 };
	Disks               d;
	std::vector<std::int32_t> site(full.size(), -1);
	for (std::size_t s = 0; s < full.size(); ++s)
		if (!removed.count(int(s))) {
			site[s] = std::int32_t(d.size());
			push(d, full.x[s], full.y[s], full.r[s]);
		}
	const Result r = run(d, 0.05);
	EXPECT_EQ(r.failure, Failure::none);
	Idx ring;
	for (auto s : outerRing(nx, ny))
		ring.push_back(site[std::size_t(s)]);
	EXPECT_EQ(r.contour, ring);
	for (int s : { 4 * nx + 3, 4 * nx + 6, 3 * nx + 3, 3 * nx + 5, 5 * nx + 3, 5 * nx + 5 })
		EXPECT_FALSE(contains(r.contour, site[std::size_t(s)])) << "site " << s;
}

// ---------------------------------------------------------------- tiny inputs

TEST(Tiny, EmptyInput)
{
	const Result r = run(Disks {}, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_TRUE(r.contour.empty());
	EXPECT_EQ(r.start, -1);
}

TEST(Tiny, OneParticle)
{
	Disks d;
	push(d, 3, 4, 1);
	for (Method m : { Method::mostRight, Method::smallestDeviation }) {
		const Result r = run(d, 0.1, m);
		EXPECT_EQ(r.failure, Failure::none);
		EXPECT_EQ(r.contour, (Idx { 0 }));
		EXPECT_EQ(r.start, 0);
		EXPECT_TRUE(r.excluded.empty());
		EXPECT_TRUE(r.detached.empty());
		expectSegmentsPartitionContour(r);
	}
}

TEST(Tiny, TwoTouchingParticles)
{
	Disks d;
	push(d, 1, 0, 0.5); // 0 right one
	push(d, 0, 0, 0.5); // 1 left-most: the start
	for (Method m : { Method::mostRight, Method::smallestDeviation }) {
		const Result r = run(d, 0.01, m);
		EXPECT_EQ(r.failure, Failure::none);
		EXPECT_EQ(r.start, 1);
		EXPECT_EQ(r.contour, (Idx { 1, 0 }));
		EXPECT_EQ(r.neighbourPairs, 1u);
		expectSegmentsPartitionContour(r);
	}
}

TEST(Tiny, TwoFarApartParticlesIsDeadEnd)
{
	// documented: the start has no candidate; the other particle is a separate group
	Disks d;
	push(d, 0, 0, 0.5);
	push(d, 5, 0, 0.5);
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::deadEnd);
	EXPECT_EQ(r.start, 0);
	EXPECT_EQ(r.contour, (Idx { 0 }));
	EXPECT_EQ(r.detached, (Idx { 1 }));
	EXPECT_EQ(r.neighbourPairs, 0u);
}

TEST(Tiny, DetachedGroupsAreReported)
{
	// largest group wins over the left-most particle
	Disks d = lattice(3, 3, false);
	for (auto& x : d.x)
		x += 10;
	push(d, 0, 0, 0.5);  // 9
	push(d, 1, 0, 0.5);  // 10
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.start, 0);
	EXPECT_EQ(r.detached, (Idx { 9, 10 }));
	EXPECT_EQ(r.contour, outerRing(3, 3));
}

// ---------------------------------------------------------------- degenerate positions

TEST(Degenerate, CollinearChainIsWalkedThereAndBack)
{
	Disks d;
	for (int k = 0; k < 5; ++k)
		push(d, k, 0, 0.5);
	const Result r = run(d, 0.1);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.contour, (Idx { 0, 1, 2, 3, 4, 3, 2, 1 }));
	expectSegmentsPartitionContour(r);
}

TEST(Degenerate, VerticalCollinearChainInShuffledOrder)
{
	const int order[] = { 3, 0, 4, 1, 2 }; // particle k sits at y = order[k]
	Disks     d;
	for (int k = 0; k < 5; ++k)
		push(d, 0, order[k], 0.5);
	const Result r = run(d, 0.1, Method::smallestDeviation);
	EXPECT_EQ(r.failure, Failure::none);
	std::vector<int> ys;
	for (auto i : r.contour)
		ys.push_back(order[i]);
	EXPECT_EQ(ys, (std::vector<int> { 0, 1, 2, 3, 4, 3, 2, 1 })); // start is the bottom one (tie on x - r)
}

TEST(Degenerate, CollinearWithLongEdgesIsNotSilentlyWrong)
{
	// second neighbours on the line are neighbours too; whatever the walk does, "ok" must mean all on the contour
	Disks d;
	for (int k = 0; k < 6; ++k)
		push(d, 0.6 * k, 0.8 * k, 0.5);
	for (Method m : { Method::mostRight, Method::smallestDeviation }) {
		const Result r = run(d, 1.5, m);
		if (r.failure == Failure::none)
			for (std::int32_t i = 0; i < 6; ++i)
				EXPECT_TRUE(contains(r.contour, i)) << methodName(m) << " particle " << i;
		for (auto i : r.contour)
			EXPECT_TRUE(i >= 0 && i < 6);
	}
}

TEST(Degenerate, TwoParticlesAtTheSamePosition)
{
	Disks d;
	push(d, 1, 1, 0.5);
	push(d, 1, 1, 0.5);
	const Result r = run(d, 0.1);
	// the only neighbour carries no direction: documented as no candidate
	EXPECT_EQ(r.failure, Failure::deadEnd);
	EXPECT_EQ(r.start, 0);
	EXPECT_EQ(r.contour, (Idx { 0 }));
	EXPECT_EQ(r.neighbourPairs, 1u);
}

TEST(Degenerate, ManyCopiesOfOnePoint)
{
	Disks d;
	for (int k = 0; k < 6; ++k)
		push(d, -2, 7, 0.3);
	for (Method m : { Method::mostRight, Method::smallestDeviation }) {
		const Result r = run(d, 0.1, m);
		EXPECT_EQ(r.failure, Failure::deadEnd);
		EXPECT_EQ(r.neighbourPairs, 15u);
	}
}

TEST(Degenerate, DuplicatesInALattice)
{
	Disks d = lattice(4, 4, false);
	push(d, 3, 0, 0.5); // 16: copy of the corner 3
	push(d, 1, 1, 0.5); // 17: copy of the interior 5
	push(d, 0, 0, 0.5); // 18: copy of the start 0 (ties on x - r and y: the lower index starts)
	for (Method m : { Method::mostRight, Method::smallestDeviation }) {
		SCOPED_TRACE(methodName(m));
		const Result r = run(d, 0.1, m);
		EXPECT_EQ(r.failure, Failure::none);
		EXPECT_EQ(r.start, 0);
		EXPECT_EQ(r.contour, outerRing(4, 4));
		// a copy lies on a contour vertex: inside, not excluded
		EXPECT_TRUE(r.excluded.empty());
		EXPECT_FALSE(contains(r.contour, 16));
		EXPECT_FALSE(contains(r.contour, 17));
		EXPECT_FALSE(contains(r.contour, 18));
	}
}

// ---------------------------------------------------------------- invalid input

TEST(Invalid, NonFiniteCoordinateOrRadius)
{
	const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
	struct Case {
		int    field; // 0 x, 1 y, 2 r
		double value;
	};
	for (Case c : { Case { 0, nan }, Case { 1, inf }, Case { 0, -inf }, Case { 2, nan }, Case { 2, inf } }) {
		Disks d = lattice(3, 1, false);
		(c.field == 0 ? d.x : c.field == 1 ? d.y : d.r)[2] = c.value;
		const std::string msg = invalidMessage(d, 0.1);
		EXPECT_NE(msg.find("particle 2"), std::string::npos) << msg;
		EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
		Options o;
		o.neighbourTolerance = 0.1;
		EXPECT_THROW(identify(d, o), std::invalid_argument);
	}
}

TEST(Invalid, NegativeRadius)
{
	Disks d = lattice(3, 1, false);
	d.r[1] = -0.1;
	const std::string msg = invalidMessage(d, 0.1);
	EXPECT_NE(msg.find("particle 1"), std::string::npos) << msg;
	EXPECT_NE(msg.find("negative radius"), std::string::npos) << msg;
	Options o;
	EXPECT_THROW(identify(d, o), std::invalid_argument);
	d.r[1] = 0; // a zero radius is allowed
	EXPECT_EQ(invalidMessage(d, 0.1), "");
}

TEST(Invalid, NegativeOrNonFiniteTolerance)
{
	const Disks d = lattice(3, 1, false);
	for (double tol : { -1e-9, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() }) {
		const std::string msg = invalidMessage(d, tol);
		EXPECT_NE(msg.find("neighbourTolerance"), std::string::npos) << tol << ": " << msg;
		Options o;
		o.neighbourTolerance = tol;
		EXPECT_THROW(identify(d, o), std::invalid_argument);
	}
	EXPECT_EQ(invalidMessage(d, 0), "");
	// the tolerance is checked even for an empty assembly
	Options o;
	o.neighbourTolerance = -1;
	EXPECT_THROW(identify(Disks {}, o), std::invalid_argument);
}

TEST(Invalid, MismatchedSizes)
{
	Disks d = lattice(3, 1, false);
	d.r.pop_back();
	EXPECT_NE(invalidMessage(d, 0.1).find("same length"), std::string::npos);
	Options o;
	EXPECT_THROW(identify(d, o), std::invalid_argument);
}

TEST(Names, MethodAndFailureNamesRoundTrip)
{
	for (const auto& n : methodNames())
		EXPECT_EQ(methodName(parseMethod(n)), n);
	EXPECT_THROW(parseMethod("mostright"), std::invalid_argument);
	try {
		parseMethod("bogus");
	} catch (const std::invalid_argument& e) {
		EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
	}
	const auto f = failureNames();
	ASSERT_EQ(int(f.size()), kFailureKinds);
	EXPECT_EQ(f[0], "ok");
	EXPECT_EQ(std::set<std::string>(f.begin(), f.end()).size(), f.size());
	EXPECT_EQ(f[int(Failure::selfCrossing)], "selfCrossing");
}

// ---------------------------------------------------------------- neighbour graph

TEST(NeighbourGraph, EqualsBruteForceOnRandomSets)
{
	Rng rng(42);
	for (int trial = 0; trial < 20; ++trial) {
		SCOPED_TRACE("trial " + std::to_string(trial));
		Disks             d;
		const std::size_t n   = 50 + rng.below(400);
		const double      L   = rng.uniform(2, 40);
		const double      tol = trial % 5 == 0 ? 0 : rng.uniform(0, 1.5);
		for (std::size_t i = 0; i < n; ++i) {
			// every fourth set clusters points on a coarse grid, which makes exact duplicates
			const double x = trial % 4 == 3 ? std::floor(rng.uniform(0, 5)) : rng.uniform(0, L);
			const double y = trial % 4 == 3 ? std::floor(rng.uniform(0, 5)) : rng.uniform(0, L);
			push(d, x, y, i % 7 == 0 ? 0 : rng.uniform(0, 0.6));
		}
		expectGraphIsBruteForce(d, tol);
	}
}

TEST(NeighbourGraph, EqualsBruteForceOnAwkwardLayouts)
{
	{ // all on one vertical line
		Disks d;
		for (int k = 0; k < 100; ++k)
			push(d, 1, 0.37 * k, 0.2);
		expectGraphIsBruteForce(d, 0.05);
	}
	{ // one far outlier: the grid's cell cap must not lose neighbours
		Disks d = rsa(200, 15, 0.2, 0.5, 7);
		push(d, 1e7, -3e6, 0.5);
		push(d, 1e7 + 0.9, -3e6, 0.5);
		expectGraphIsBruteForce(d, 0.1);
	}
	{ // huge tolerance: everything connected
		Disks d = rsa(60, 10, 0.1, 0.3, 8);
		expectGraphIsBruteForce(d, 1e3);
		EXPECT_EQ(buildNeighbourGraph(d, 1e3).edgeCount(), d.size() * (d.size() - 1) / 2);
	}
	{ // extreme spread of coordinates
		Disks d;
		push(d, -1e300, 0, 1);
		push(d, 1e300, 0, 1);
		push(d, 0, 0, 1);
		push(d, 1.5, 0, 1);
		expectGraphIsBruteForce(d, 0.1);
	}
	{ // tiny radii and a very large tolerance relative to the spacing
		Disks d = rsa(300, 1, 0.001, 0.002, 9);
		expectGraphIsBruteForce(d, 0.2);
	}
}

// ---------------------------------------------------------------- classification against brute force

TEST(Classification, ClosedWalksAgreeWithBruteForceChecks)
{
	// loose random sets with generous tolerances: crossings and particles left outside happen; every closed
	// walk's verdict must match an independent check of its own contour
	std::map<Failure, int> seen, seenMostRight;
	for (std::uint64_t seed = 1; seed <= 400; ++seed) {
		Rng          rng(seed);
		const double rmax = seed % 2 ? 0.5 : 0.8;
		const Disks  d    = rsa(8 + rng.below(25), 6, seed % 2 ? 0.5 : 0.2, rmax, 1000 + seed);
		const double tol  = rng.uniform(0.2, 2.0);
		for (Method m : { Method::mostRight, Method::smallestDeviation }) {
			SCOPED_TRACE("seed " + std::to_string(seed) + " " + methodName(m));
			const Result r = run(d, tol, m);
			++seen[r.failure];
			if (m == Method::mostRight) ++seenMostRight[r.failure];
			if (r.failure == Failure::deadEnd || r.failure == Failure::stepBound || r.failure == Failure::cycleMissesStart) continue;
			const bool crosses = bruteSelfCrossing(d, r.contour);
			EXPECT_EQ(r.failure == Failure::selfCrossing, crosses);
			if (crosses) continue;
			std::set<std::int32_t> outside;
			const std::set<std::int32_t> on(r.contour.begin(), r.contour.end()), det(r.detached.begin(), r.detached.end());
			for (std::int32_t i = 0; i < std::int32_t(d.size()); ++i)
				if (!on.count(i) && !det.count(i) && (r.contour.size() < 3 || !insideOrOn(d, r.contour, d.x[i], d.y[i]))) outside.insert(i);
			EXPECT_EQ(std::set<std::int32_t>(r.excluded.begin(), r.excluded.end()), outside);
			if (m == Method::mostRight) EXPECT_EQ(r.failure == Failure::particlesOutside, !outside.empty());
			// an ok contour is never clockwise (a tree: area 0), for either method; a clockwise one is classified
			if (r.failure == Failure::none) EXPECT_GE(signedArea(d, r.contour), -1e-12);
			if (r.failure == Failure::clockwise) EXPECT_LT(signedArea(d, r.contour), 0);
		}
	}
	for (auto& [f, n] : seen)
		std::printf("  %s: %d (mostRight %d)\n", failureName(f), n, seenMostRight[f]);
	EXPECT_GT(seen[Failure::none], 0);
	EXPECT_GT(seen[Failure::selfCrossing], 0);
	EXPECT_GT(seen[Failure::particlesOutside], 0);
}

TEST(Classification, StartNotLeftMostByCentreClosesClockwise)
{
	// the start has the smallest x - r but two small disks sit west of its centre: the first step assumes
	// due west is exterior, the walk closes clockwise, which must be a failure, not ok
	Disks d;
	d.x = { 0, -0.05, -0.05 };
	d.y = { 0, 0.2, -0.2 };
	d.r = { 0.1, 0.04, 0.04 };
	const Result r = run(d, 0.35, Method::mostRight);
	EXPECT_EQ(r.failure, Failure::clockwise);
	EXPECT_LT(signedArea(d, r.contour), 0);
}

// ---------------------------------------------------------------- independence of input order

TEST(InputOrder, PermutationGivesTheSameContour)
{
	std::vector<Disks>  cases;
	std::vector<double> tols;
	std::vector<std::int32_t> site;
	cases.push_back(jitteredHex(12, 9, 11, 8, site));
	tols.push_back(0.4);
	cases.push_back(lattice(7, 6, true));
	tols.push_back(0.05);
	cases.push_back(blockWithChain(3));
	tols.push_back(0.1);
	cases.push_back(rsa(150, 9, 0.3, 0.5, 12)); // loose: several groups, perhaps failures; must still agree
	tols.push_back(0.35);
	Rng rng(5);
	for (std::size_t c = 0; c < cases.size(); ++c)
		for (Method m : { Method::mostRight, Method::smallestDeviation })
			for (int trial = 0; trial < 3; ++trial) {
				SCOPED_TRACE("case " + std::to_string(c) + " " + methodName(m) + " trial " + std::to_string(trial));
				const Disks& d = cases[c];
				std::vector<std::int32_t> perm(d.size()); // new index k holds old particle perm[k]
				std::iota(perm.begin(), perm.end(), 0);
				for (std::size_t k = perm.size() - 1; k > 0; --k)
					std::swap(perm[k], perm[rng.below(k + 1)]);
				Disks p;
				for (auto i : perm)
					push(p, d.x[i], d.y[i], d.r[i]);
				const Result a = run(d, tols[c], m), b = run(p, tols[c], m);
				auto back = [&](const Idx& v) {
					Idx out;
					for (auto k : v)
						out.push_back(perm[std::size_t(k)]);
					return out;
				};
				auto sorted = [](Idx v) {
					std::sort(v.begin(), v.end());
					return v;
				};
				EXPECT_EQ(a.failure, b.failure);
				EXPECT_EQ(a.start, perm[std::size_t(b.start)]);
				EXPECT_EQ(a.contour, back(b.contour));
				EXPECT_EQ(sorted(a.excluded), sorted(back(b.excluded)));
				EXPECT_EQ(sorted(a.detached), sorted(back(b.detached)));
				EXPECT_EQ(a.segments.left, back(b.segments.left));
				EXPECT_EQ(a.segments.bottom, back(b.segments.bottom));
				EXPECT_EQ(a.segments.right, back(b.segments.right));
				EXPECT_EQ(a.segments.top, back(b.segments.top));
			}
}

// ---------------------------------------------------------------- fallback

// primary method m with fallback f at neighbour tolerance tol [m]
static Options withFallback(Method m, Method f, double tol)
{
	Options o;
	o.neighbourTolerance = tol;
	o.method             = m;
	o.useFallback        = true;
	o.fallback           = f;
	return o;
}

TEST(Fallback, SmallestDeviationFailsOnChainAndMostRightTakesOver)
{
	const Disks d = blockWithChain(3);
	Options     o;
	o.neighbourTolerance = 0.1;
	o.method             = Method::smallestDeviation;
	// alone: the straight walk passes the chain's root, leaving a chain particle with no contour neighbour
	Result r = identify(d, o);
	EXPECT_EQ(r.failure, Failure::particlesOutside);
	EXPECT_FALSE(r.fallbackUsed);
	EXPECT_EQ(r.usedMethod, Method::smallestDeviation);
	EXPECT_EQ(r.contour, outerRing(4, 4));
	// with the fallback
	o.useFallback = true;
	o.fallback    = Method::mostRight;
	r             = identify(d, o);
	EXPECT_EQ(r.primaryFailure, Failure::particlesOutside);
	EXPECT_TRUE(r.fallbackUsed);
	EXPECT_EQ(r.usedMethod, Method::mostRight);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_TRUE(contains(r.contour, 18));
	EXPECT_TRUE(r.excluded.empty());
	expectSegmentsPartitionContour(r);
}

TEST(Fallback, NotUsedWhenPrimarySucceeds)
{
	const Options o = withFallback(Method::mostRight, Method::smallestDeviation, 0.1);
	const Result r       = identify(blockWithChain(3), o);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_FALSE(r.fallbackUsed);
	EXPECT_EQ(r.usedMethod, Method::mostRight);
}

TEST(Fallback, BothFailReportsTheFallback)
{
	Disks d;
	push(d, 0, 0, 0.5);
	push(d, 2, 0, 0.5);
	push(d, 1, 1.8, 0.5);
	push(d, 1, 0.1, 0.5);
	push(d, 1, -2.0, 0.5);
	const Options o = withFallback(Method::mostRight, Method::smallestDeviation, 1.2);
	const Result r       = identify(d, o);
	EXPECT_TRUE(r.fallbackUsed);
	EXPECT_EQ(r.primaryFailure, Failure::particlesOutside);
	EXPECT_EQ(r.usedMethod, Method::smallestDeviation);
	EXPECT_EQ(r.failure, Failure::particlesOutside); // p is not next to the contour
	EXPECT_TRUE(contains(r.excluded, 4));
	EXPECT_TRUE(r.segments.left.empty() && r.segments.bottom.empty()); // no segments for a failed walk
}

TEST(Fallback, SameMethodAsFallbackIsNotRetried)
{
	const Options o = withFallback(Method::smallestDeviation, Method::smallestDeviation, 0.1);
	const Result r       = identify(blockWithChain(3), o);
	EXPECT_EQ(r.failure, Failure::particlesOutside);
	EXPECT_FALSE(r.fallbackUsed);
	EXPECT_EQ(r.usedMethod, Method::smallestDeviation);
}

// ---------------------------------------------------------------- smallest deviation by design

TEST(SmallestDeviation, OneBumpIsExcludedButAllowed)
{
	const Disks  d = blockWithChain(1, 0.05); // particle 16, 0.05 from 7: a neighbour, off the straight side
	const Result r = run(d, 0.1, Method::smallestDeviation);
	EXPECT_EQ(r.failure, Failure::none);
	EXPECT_EQ(r.contour, outerRing(4, 4));
	EXPECT_EQ(r.excluded, (Idx { 16 }));
	const Result m = run(d, 0.1, Method::mostRight);
	EXPECT_EQ(m.failure, Failure::none);
	EXPECT_TRUE(contains(m.contour, 16));
}

// ---------------------------------------------------------------- relocation of excluded particles

namespace {
// pairs that did not overlap before must not overlap after
void expectNoNewOverlap(const Disks& before, const Disks& after)
{
	for (std::size_t i = 0; i < before.size(); ++i)
		for (std::size_t j = i + 1; j < before.size(); ++j) {
			const bool was = std::hypot(before.x[i] - before.x[j], before.y[i] - before.y[j]) < before.r[i] + before.r[j];
			if (was) continue;
			EXPECT_GE(std::hypot(after.x[i] - after.x[j], after.y[i] - after.y[j]), after.r[i] + after.r[j]) << "pair " << i << ", " << j << " gap " << (std::hypot(after.x[i] - after.x[j], after.y[i] - after.y[j]) - after.r[i] - after.r[j]);
		}
}
std::size_t movedCount(const Disks& a, const Disks& b)
{
	std::size_t n = 0;
	for (std::size_t i = 0; i < a.size(); ++i)
		n += a.x[i] != b.x[i] || a.y[i] != b.y[i];
	return n;
}
} // namespace

TEST(Relocate, BumpMovesOntoTheContour)
{
	Disks        d = blockWithChain(1, 0.05);
	const Result r = run(d, 0.1, Method::smallestDeviation);
	ASSERT_EQ(r.excluded, (Idx { 16 }));
	const Disks before = d;
	EXPECT_EQ(relocateExcluded(d, r.excluded, r.contour), 1u);
	// it moved left along the line to particle 7 = (3, 1) and stops (just short of) touching it
	EXPECT_NEAR(d.y[16], 1, 1e-12);
	EXPECT_NEAR(d.x[16], 4, 1e-6);
	EXPECT_GE(d.x[16], 4);
	expectNoNewOverlap(before, d);
	EXPECT_EQ(movedCount(before, d), 1u);
	// a second pass may only close the remaining sliver of gap
	const Disks once = d;
	relocateExcluded(d, r.excluded, r.contour);
	EXPECT_NEAR(d.x[16], once.x[16], 1e-8);
	expectNoNewOverlap(before, d);
}

TEST(Relocate, NeverCreatesOverlapsOnRandomSets)
{
	for (std::uint64_t seed = 1; seed <= 12; ++seed) {
		SCOPED_TRACE("seed " + std::to_string(seed));
		Disks d = rsa(250, 14, 0.2, 0.6, 100 + seed);
		if (seed % 3 == 0) { // a few pre-existing overlaps; they may stay, no new ones may appear
			d.x[5] = d.x[6] + 0.1;
			d.y[5] = d.y[6];
		}
		Rng                    rng(seed);
		std::vector<std::size_t> idx(d.size());
		std::iota(idx.begin(), idx.end(), 0);
		for (std::size_t k = idx.size() - 1; k > 0; --k)
			std::swap(idx[k], idx[rng.below(k + 1)]);
		Idx contour, excluded;
		for (std::size_t k = 0; k < 40; ++k)
			contour.push_back(std::int32_t(idx[k]));
		for (std::size_t k = 40; k < 120; ++k)
			excluded.push_back(std::int32_t(idx[k]));
		const Disks       before = d;
		const std::size_t moved  = relocateExcluded(d, excluded, contour);
		EXPECT_GT(moved, 0u);
		EXPECT_EQ(moved, movedCount(before, d));
		expectNoNewOverlap(before, d);
		for (std::size_t k = 0; k < d.size(); ++k)
			if (!contains(excluded, std::int32_t(k))) EXPECT_TRUE(d.x[k] == before.x[k] && d.y[k] == before.y[k]);
	}
}

TEST(Relocate, AfterSmallestDeviationOnAPacking)
{
	// the straight walk leaves the zig-zag ends of a hexagonal packing outside; moving them must not overlap
	std::vector<std::int32_t> site;
	Disks                     d = jitteredHex(12, 9, 77, 0, site);
	const Result              r = run(d, 0.4, Method::smallestDeviation);
	const Disks               before = d;
	relocateExcluded(d, r.excluded, r.contour);
	expectNoNewOverlap(before, d);
	for (std::size_t k = 0; k < d.size(); ++k)
		if (!contains(r.excluded, std::int32_t(k))) EXPECT_TRUE(d.x[k] == before.x[k] && d.y[k] == before.y[k]);
}

TEST(Relocate, DoesNotDeepenAnExistingOverlap)
{
	// the excluded particle already overlaps a disk that lies on its way to the contour: it must stay
	Disks d;
	push(d, 0, 0, 0.5);   // 0 excluded
	push(d, 0.8, 0, 0.5); // 1 overlapping it, in the way
	push(d, 5, 0, 0.5);   // 2 contour
	EXPECT_EQ(relocateExcluded(d, Idx { 0 }, Idx { 2 }), 0u);
	EXPECT_EQ(d.x[0], 0);
	EXPECT_EQ(d.y[0], 0);
	// moving away from an overlap is fine
	d.x[1] = -0.8;
	EXPECT_EQ(relocateExcluded(d, Idx { 0 }, Idx { 2 }), 1u);
	EXPECT_NEAR(d.x[0], 4, 1e-6);
	EXPECT_LE(d.x[0], 4);
}

TEST(Relocate, EmptyContourMovesNothing)
{
	Disks d = lattice(3, 3, false);
	EXPECT_EQ(relocateExcluded(d, Idx { 1, 2 }, Idx {}), 0u);
}

// --- regressions found by the fuzz test (tests/cpp/fuzz_core.cpp)

TEST(ExtremeScale, TinyOverlappingDisksAreNeighbours)
{
	// at 1e-200 m both squares of the neighbour test underflow to 0: the overlapping pair was lost
	Disks d;
	push(d, 0, 0, 1e-200);
	push(d, 1.5e-200, 0, 1e-200);
	EXPECT_EQ(buildNeighbourGraph(d, 0).edgeCount(), 1u);
	push(d, 5e-200, 0, 1e-200); // gap 1.5e-200 >= 0: not a neighbour
	EXPECT_EQ(buildNeighbourGraph(d, 0).edgeCount(), 1u);
}

TEST(ExtremeScale, CentresFurtherApartThanDblMax)
{
	// distance 1.8 DBL_MAX < r_i + r_j = 1.9 DBL_MAX: overlapping, though the difference of the centres overflows
	const double M = std::numeric_limits<double>::max();
	Disks        d;
	push(d, -0.9 * M, 0, 0.95 * M);
	push(d, 0.9 * M, 0, 0.95 * M);
	EXPECT_EQ(buildNeighbourGraph(d, 0).edgeCount(), 1u);
	d.r = { 0.85 * M, 0.85 * M }; // 1.7 DBL_MAX < 1.8 DBL_MAX: apart
	EXPECT_EQ(buildNeighbourGraph(d, 0).edgeCount(), 0u);
}

TEST(ExtremeScale, WalkIsTheSameAtAnyPowerOfTwoScale)
{
	// the walk's products of coordinate differences under/overflowed far from unit scale: a 4x3 lattice
	// at 2^-700 m came out as a wrong contour or a failure; scaled by a power of two it is the same assembly
	const Disks  base = lattice(4, 3, false);
	const Result ref  = run(base, 0.1);
	ASSERT_EQ(ref.failure, Failure::none);
	ASSERT_EQ(ref.contour, outerRing(4, 3));
	for (int e : { -1000, -700, -300, 300, 700, 1000 }) {
		Disks d = base;
		for (std::size_t i = 0; i < d.size(); ++i) {
			d.x[i] = std::ldexp(d.x[i], e);
			d.y[i] = std::ldexp(d.y[i], e);
			d.r[i] = std::ldexp(d.r[i], e);
		}
		for (Method m : { Method::mostRight, Method::smallestDeviation }) {
			const Result r = run(d, std::ldexp(0.1, e), m);
			EXPECT_EQ(r.failure, Failure::none) << "2^" << e << " " << methodName(m);
			EXPECT_EQ(r.contour, outerRing(4, 3)) << "2^" << e << " " << methodName(m);
			EXPECT_EQ(r.segments.bottom, ref.segments.bottom) << "2^" << e;
		}
	}
}

TEST(ExtremeScale, ClockwiseWalkIsCaughtAtAnyScale)
{
	// StartNotLeftMostByCentreClosesClockwise at 1e-250 m and 1e250 m: the contour's area underflowed to 0
	// (or overflowed to NaN) and the clockwise contour passed as ok
	for (double s : { 1e-250, 1e250 }) {
		Disks d;
		d.x = { 0, -0.05 * s, -0.05 * s };
		d.y = { 0, 0.2 * s, -0.2 * s };
		d.r = { 0.1 * s, 0.04 * s, 0.04 * s };
		const Result r = run(d, 0.35 * s, Method::mostRight);
		EXPECT_EQ(r.failure, Failure::clockwise) << s;
	}
}

TEST(Relocate, NoMoveWhenTheWayOverflows)
{
	// excluded and contour particle 1.8 DBL_MAX apart: the step along inf put the particle at inf
	const double M = std::numeric_limits<double>::max();
	Disks        d;
	push(d, -0.9 * M, 0, 1);
	push(d, 0.9 * M, 0, 1);
	relocateExcluded(d, Idx { 0 }, Idx { 1 });
	EXPECT_TRUE(std::isfinite(d.x[0]) && std::isfinite(d.y[0]));
}

TEST(DrivenSides, SplitsTheContourBetweenTheDrivenRuns)
{
	// counter-clockwise from the left-most disk: down the left side, along the bottom layer, up the right
	// side, back along the top layer with a bump (entries 14, 15 between two top runs)
	const std::vector<std::int32_t> contour{ 1, 2, 3, 10, 11, 4, 5, 12, 13, 14, 15, 16, 17, 0 };
	const std::vector<char>         marks{ '.', '.', '.', 'B', 'B', '.', '.', 'T', 'T', '.', '.', 'T', 'T', '.' };
	std::vector<std::int32_t>       left, right;
	bnd::drivenSides(contour, marks, left, right);
	EXPECT_EQ(left, (std::vector<std::int32_t>{ 0, 1, 2, 3 }));
	EXPECT_EQ(right, (std::vector<std::int32_t>{ 4, 5 }));
	// a dangling chain walked out and back on the left side: each id once
	const std::vector<std::int32_t> chain{ 1, 7, 8, 7, 1, 10, 4, 12 };
	const std::vector<char>         chainMarks{ '.', '.', '.', '.', '.', 'B', '.', 'T' };
	bnd::drivenSides(chain, chainMarks, left, right);
	EXPECT_EQ(left, (std::vector<std::int32_t>{ 1, 7, 8 }));
	EXPECT_EQ(right, (std::vector<std::int32_t>{ 4 }));
	// no bottom layer touched: no sides
	bnd::drivenSides(contour, std::vector<char>(contour.size(), 'T'), left, right);
	EXPECT_TRUE(left.empty() && right.empty());
	EXPECT_THROW(bnd::drivenSides(contour, { 'T' }, left, right), std::invalid_argument);
}
