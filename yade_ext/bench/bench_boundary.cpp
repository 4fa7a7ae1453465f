// Benchmark of the boundary identification core (bnd::identify) against a CGAL 2D alpha shape.
//
// Not a test: it prints one table of times and ratios measured in a single run.
//   * packings: deterministic sequential deposition of polydisperse disks (radii uniform in
//     rmean*(1 +- 0.2)) into a box of width W chosen so that the packing is roughly square; every new
//     disk touches the disk placed before it in its layer and one disk below (or the floor), so the
//     contact network is connected and neighbours touch exactly;
//   * bnd::identify with mostRight and with smallestDeviation, neighbourTolerance = kTolFrac * rmean;
//   * CGAL::Alpha_shape_2 (REGULARIZED) over a Delaunay triangulation of the centres, timed from the
//     triangulation to the set of boundary vertices (endpoints of the REGULAR edges).
// Times are medians of several repetitions (std::chrono::steady_clock).
//
//   bench_boundary [--quick]      --quick: N up to 1e4 only

#include "boundary.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <random>
#include <string>
#include <vector>

#ifdef WITH_CGAL
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/version.h>
#endif

namespace {

constexpr double        kPi      = 3.14159265358979323846;
constexpr double        kRmean   = 1e-3;  // mean radius [m]
constexpr double        kPoly    = 0.2;   // radii uniform in rmean*(1 +- kPoly)
constexpr double        kTolFrac = 0.05;  // neighbourTolerance / rmean
constexpr double        kPhi     = 0.82;  // packing fraction assumed when sizing the box
constexpr std::uint64_t kSeed    = 20140601;

using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double median(std::vector<double> v)
{
	std::sort(v.begin(), v.end());
	const size_t n = v.size();
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Uniform [0,1) from the standard-specified mt19937_64 (the distributions of <random> are not portable).
struct Rng {
	std::mt19937_64 g;
	explicit Rng(std::uint64_t s) : g(s) { }
	double u01() { return double(g() >> 11) * (1.0 / 9007199254740992.0); }
};

// Bucket grid over placed disks; rows grow as the packing grows upwards.
struct DepositGrid {
	double                            h;
	std::int64_t                      nx;
	std::vector<std::vector<std::int32_t>> cells; // row-major, nx per row
	DepositGrid(double cell, double width) : h(cell), nx(std::int64_t(width / cell) + 1) { }
	std::int64_t col(double x) const { return std::clamp<std::int64_t>(std::int64_t(std::floor(x / h)), 0, nx - 1); }
	std::int64_t row(double y) const { return std::max<std::int64_t>(0, std::int64_t(std::floor(y / h))); }
	std::int64_t rows() const { return std::int64_t(cells.size()) / nx; }
	void         add(std::int32_t i, double x, double y)
	{
		const std::int64_t r = row(y);
		if (r >= rows()) cells.resize(size_t((r + 1) * nx));
		cells[size_t(r * nx + col(x))].push_back(i);
	}
	template <class F> void forNear(double x, double y, std::int64_t reach, F f) const
	{
		const std::int64_t c = col(x), r = row(y);
		for (std::int64_t rr = std::max<std::int64_t>(0, r - reach); rr <= std::min(rows() - 1, r + reach); ++rr)
			for (std::int64_t cc = std::max<std::int64_t>(0, c - reach); cc <= std::min(nx - 1, c + reach); ++cc)
				for (auto i : cells[size_t(rr * nx + cc)])
					f(i);
	}
};

// Sequential deposition, layer by layer from left to right. A new disk of radius r rolls clockwise
// around the previously placed disk P (starting from the top of P) until it meets another disk or the
// floor; a layer ends at the right wall and the next starts by dropping a disk vertically at the left wall.
bnd::Disks depositPacking(size_t n, std::uint64_t seed, double& width)
{
	Rng          rng(seed);
	const double rmax = kRmean * (1 + kPoly);
	const double r2   = kRmean * kRmean * (1 + kPoly * kPoly / 3); // <r^2> of the uniform distribution
	width             = std::sqrt(double(n) * kPi * r2 / kPhi);
	bnd::Disks d;
	d.x.reserve(n);
	d.y.reserve(n);
	d.r.reserve(n);
	DepositGrid grid(2 * rmax, width);
	const double W = width;

	// lowest y at abscissa x for a disk of radius r dropped from above (rests on disks or the floor)
	auto drop = [&](double x, double r) {
		double y = r;
		for (std::int64_t rr = 0; rr < grid.rows(); ++rr)
			for (std::int64_t cc = std::max<std::int64_t>(0, grid.col(x) - 1); cc <= std::min(grid.nx - 1, grid.col(x) + 1); ++cc)
				for (auto q : grid.cells[size_t(rr * grid.nx + cc)]) {
					const double dx = x - d.x[size_t(q)], S = d.r[size_t(q)] + r;
					if (std::fabs(dx) < S) y = std::max(y, d.y[size_t(q)] + std::sqrt(S * S - dx * dx));
				}
		return y;
	};

	std::int32_t prev = -1; // last disk placed in the current layer
	struct Arc {
		double a, b;
	};
	std::vector<Arc> arcs;
	while (d.size() < n) {
		const double r = kRmean * (1 + kPoly * (2 * rng.u01() - 1));
		double       x = 0, y = 0;
		bool         placed = false;
		if (prev >= 0) {
			const double px = d.x[size_t(prev)], py = d.y[size_t(prev)], R = d.r[size_t(prev)] + r;
			// forbidden arcs of the rolling parameter t = pi/2 - theta (theta: polar angle around P), t in [0, pi]
			arcs.clear();
			auto addArc = [&](double centreTheta, double half) {
				double c = kPi / 2 - centreTheta;
				c        = std::remainder(c, 2 * kPi);
				for (int k = -1; k <= 1; ++k)
					arcs.push_back({ c - half + 2 * kPi * k, c + half + 2 * kPi * k });
			};
			grid.forNear(px, py, 2, [&](std::int32_t q) {
				if (q == prev) return;
				const double qx = d.x[size_t(q)] - px, qy = d.y[size_t(q)] - py, S = d.r[size_t(q)] + r;
				const double dist = std::hypot(qx, qy);
				if (dist >= R + S) return;
				const double ca = std::clamp((dist * dist + R * R - S * S) / (2 * dist * R), -1.0, 1.0);
				addArc(std::atan2(qy, qx), std::acos(ca));
			});
			const double s0 = (r - py) / R; // floor: y >= r  <=>  sin(theta) >= s0
			if (s0 > -1) addArc(-kPi / 2, kPi / 2 + std::asin(std::min(1.0, s0)));
			// escape the arcs that contain the start, then roll to the next arc
			double t = 0;
			for (bool moved = true; moved;) {
				moved = false;
				for (auto& a : arcs)
					if (a.a <= t && t < a.b) {
						t     = a.b;
						moved = true;
					}
			}
			double hit = std::numeric_limits<double>::infinity();
			for (auto& a : arcs)
				if (a.a > t) hit = std::min(hit, a.a);
			if (hit <= kPi) {
				const double th = kPi / 2 - hit;
				x               = px + R * std::cos(th);
				y               = py + R * std::sin(th);
			} else { // nothing to rest on while rolling: drop beside P
				x = px + R;
				y = drop(x, r);
			}
			placed = x + r <= W;
		}
		if (!placed) { // new layer at the left wall
			x = r;
			y = drop(x, r);
		}
		const std::int32_t i = std::int32_t(d.size());
		d.x.push_back(x);
		d.y.push_back(y);
		d.r.push_back(r);
		grid.add(i, x, y);
		prev = i;
	}
	return d;
}

struct Stats {
	double minGap = 0, meanDegree = 0;
};
Stats packingStats(const bnd::Disks& d, const bnd::NeighbourGraph& g)
{
	Stats s;
	s.minGap = std::numeric_limits<double>::infinity();
	for (size_t i = 0; i < d.size(); ++i)
		for (auto e = g.start[i]; e < g.start[i + 1]; ++e) {
			const size_t j = size_t(g.adj[size_t(e)]);
			s.minGap       = std::min(s.minGap, std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]) - d.r[i] - d.r[j]);
		}
	s.meanDegree = 2.0 * double(g.edgeCount()) / double(d.size());
	return s;
}

size_t uniqueCount(const std::vector<std::int32_t>& v, size_t n)
{
	std::vector<char> seen(n, 0);
	size_t            k = 0;
	for (auto i : v)
		if (!seen[size_t(i)]) {
			seen[size_t(i)] = 1;
			++k;
		}
	return k;
}

#ifdef WITH_CGAL
using K   = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbi = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, K>;
using Vb  = CGAL::Alpha_shape_vertex_base_2<K, Vbi>;
using Fb  = CGAL::Alpha_shape_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt  = CGAL::Delaunay_triangulation_2<K, Tds>;
using As  = CGAL::Alpha_shape_2<Dt>;

struct AlphaRun {
	double                    tTri = 0, tAlpha = 0, tExtract = 0;
	std::vector<std::int32_t> boundary; // particle indices of the boundary vertices (any order, unique)
	size_t                    outer = 0; // of them, on the outer boundary (REGULAR edges facing the unbounded exterior)
	std::vector<char>         isOuter;
	size_t                    components = 0;
	size_t                    boundaryNd = 0; // boundary vertices at alphaNd
};

// Triangulation + alpha shape + boundary vertices (the timed part); then, untimed, which of them lie on the
// outer boundary: flood the EXTERIOR faces from the infinite ones, an outer REGULAR edge has a flooded face.
AlphaRun alphaShape(const std::vector<std::pair<K::Point_2, std::int32_t>>& pts, double alpha, bool analyse, double alphaNd = 0)
{
	AlphaRun   res;
	const auto t0 = Clock::now();
	Dt         dt;
	dt.insert(pts.begin(), pts.end()); // spatially sorted insertion
	const auto t1 = Clock::now();
	As         as(dt, alpha, As::REGULARIZED); // swaps the triangulation in
	const auto t2 = Clock::now();
	std::vector<char> mark(pts.size(), 0);
	for (auto it = as.alpha_shape_edges_begin(); it != as.alpha_shape_edges_end(); ++it) {
		const auto f = it->first;
		const int  k = it->second;
		for (int s : { as.cw(k), as.ccw(k) }) {
			const std::int32_t id = f->vertex(s)->info();
			if (!mark[size_t(id)]) {
				mark[size_t(id)] = 1;
				res.boundary.push_back(id);
			}
		}
	}
	const auto t3 = Clock::now();
	res.tTri      = ms(t0, t1);
	res.tAlpha    = ms(t1, t2);
	res.tExtract  = ms(t2, t3);
	if (!analyse) return res;
	res.components = as.number_of_solid_components();
	// flood the exterior from the infinite faces
	std::vector<As::Face_handle> stack;
	std::set<As::Face_handle>    seen; // small and untimed: keep it simple
	for (auto f = as.all_faces_begin(); f != as.all_faces_end(); ++f)
		if (as.is_infinite(f)) {
			stack.push_back(f);
			seen.insert(f);
		}
	while (!stack.empty()) {
		const As::Face_handle f = stack.back();
		stack.pop_back();
		for (int k = 0; k < 3; ++k) {
			const As::Face_handle g = f->neighbor(k);
			if (seen.count(g) || as.is_infinite(g) || as.classify(g) != As::EXTERIOR) continue;
			seen.insert(g);
			stack.push_back(g);
		}
	}
	res.isOuter.assign(pts.size(), 0);
	for (auto it = as.alpha_shape_edges_begin(); it != as.alpha_shape_edges_end(); ++it) {
		const auto f = it->first;
		const int  k = it->second;
		if (seen.count(f) || seen.count(f->neighbor(k)))
			for (int s : { as.cw(k), as.ccw(k) })
				res.isOuter[size_t(f->vertex(s)->info())] = 1;
	}
	res.outer = size_t(std::count(res.isOuter.begin(), res.isOuter.end(), char(1)));
	if (alphaNd > 0) { // boundary vertices at the neighbour-distance alpha
		as.set_alpha(alphaNd);
		std::vector<char> m(pts.size(), 0);
		for (auto it = as.alpha_shape_edges_begin(); it != as.alpha_shape_edges_end(); ++it)
			for (int s : { as.cw(it->second), as.ccw(it->second) })
				m[size_t(it->first->vertex(s)->info())] = 1;
		res.boundaryNd = size_t(std::count(m.begin(), m.end(), char(1)));
	}
	return res;
}
#endif

} // namespace

int main(int argc, char** argv)
{
	bool   quick          = false;
	double alphaRadiusArg = 0; // [rmean]; 0: default (ignored without CGAL)
	for (int a = 1; a < argc; ++a)
		if (!std::strcmp(argv[a], "--quick")) quick = true;
		else if (!std::strcmp(argv[a], "--alpha-radius") && a + 1 < argc) alphaRadiusArg = std::atof(argv[++a]);
	std::vector<size_t> sizes = { 1000, 3000, 10000, 30000, 100000 };
	if (quick) sizes.resize(3);
	const double tol = kTolFrac * kRmean;

	std::printf("# packing: sequential deposition, radii uniform in rmean*(1 +- %.2f), rmean = %g m, seed %llu\n", kPoly, kRmean,
	            (unsigned long long)kSeed);
	std::printf("# neighbourTolerance = %.3f * rmean = %g m; times: median over reps of warm calls (each after an identical\n"
	            "#   untimed call), the methods interleaved per repetition; std::chrono::steady_clock, one thread\n", kTolFrac, tol);
#ifdef WITH_CGAL
	// alpha = (one mean diameter)^2. At the neighbour-distance value ((2*rmean + tol)/2)^2 (also reported, column
	// bA@nd) the regularized shape is almost empty: CGAL keeps a triangle only if its circumradius is below
	// sqrt(alpha), and already three touching disks of radius rmean give 1.155*rmean; the 4- and 5-sided pores of
	// a contact network of mean degree ~4 give 1.4-1.7 rmean, so (1.5*rmean)^2 is still perforated.
	const double alphaRadius   = alphaRadiusArg > 0 ? alphaRadiusArg * kRmean : 2 * kRmean;
	const double alphaRadiusNd = (2 * kRmean + tol) / 2;
	std::printf("# alpha shape: CGAL %s Alpha_shape_2 REGULARIZED on Delaunay_triangulation_2 (Epick) of the centres,\n", CGAL_VERSION_STR);
	std::printf("#   alpha = (%.3f*rmean)^2 (one mean diameter: a round value without holes in these packings; at the\n"
	            "#   neighbour-distance alpha ((2*rmean + tol)/2)^2 = (%.3f*rmean)^2 the shape is nearly empty, see bA@nd);\n"
	            "#   timed: Delaunay insertion + Alpha_shape_2 construction + boundary vertices (endpoints of REGULAR edges)\n",
	            alphaRadius / kRmean, alphaRadiusNd / kRmean);
#else
	(void)alphaRadiusArg;
	std::printf("# alpha shape: skipped (built without CGAL; alpha columns show '-')\n");
#endif
	std::printf("# targets: t_mostRight linear in N (ns/particle about constant); t_alpha/t_mostRight >= 10 at N = 1e5\n");
	std::printf("#\n");

	struct Row {
		size_t      n;
		std::string stMR, stSD;
		double      tMR, tSD, tA, nsPer;
		size_t      bMR, bSD, exSD, bA, outerA;
		double      frac, fracOuter;
		// breakdown
		double tGraph, tWalkMR, tWalkSD, tTri, tAlpha, tExtract, tGen, minGap, deg;
		size_t reps, comps, bNd;
	};
	std::vector<Row> rows;
	for (size_t n : sizes) {
		Row        row{};
		row.n          = n;
		double     W   = 0;
		const auto g0  = Clock::now();
		bnd::Disks d   = depositPacking(n, kSeed + n, W);
		row.tGen       = ms(g0, Clock::now());
		const int reps = n <= 3000 ? 51 : (n <= 10000 ? 21 : (n <= 30000 ? 11 : 9));
		row.reps       = size_t(reps);

		// untimed first runs: results for the checks, warm caches and allocator
		bnd::Options opt;
		opt.neighbourTolerance = tol;
		opt.method             = bnd::Method::mostRight;
		const bnd::Result rMR  = bnd::identify(d, opt);
		opt.method             = bnd::Method::smallestDeviation;
		const bnd::Result rSD  = bnd::identify(d, opt);
		row.stMR               = bnd::failureName(rMR.failure);
		row.stSD               = bnd::failureName(rSD.failure);
		row.bMR                = uniqueCount(rMR.contour, n);
		row.bSD                = uniqueCount(rSD.contour, n);
		row.exSD               = rSD.excluded.size();
		std::vector<char> inGroup(n, 1);
		for (auto i : rMR.detached)
			inGroup[size_t(i)] = 0;
		{
			const Stats s = packingStats(d, bnd::buildNeighbourGraph(d, tol));
			row.minGap    = s.minGap;
			row.deg       = s.meanDegree;
		}
#ifdef WITH_CGAL
		std::vector<std::pair<K::Point_2, std::int32_t>> pts;
		pts.reserve(n);
		for (size_t i = 0; i < n; ++i)
			pts.emplace_back(K::Point_2(d.x[i], d.y[i]), std::int32_t(i));
		const double   alpha = alphaRadius * alphaRadius;
		const AlphaRun first = alphaShape(pts, alpha, true, alphaRadiusNd * alphaRadiusNd);
#endif

		// Timed repetitions, interleaved so that a burst of load on the machine hits every method alike. Each timed
		// call follows an identical untimed one: interleaving alone would time the small N with caches full of the
		// other method's data (at N = 1e3 that adds ~40% to t_mostRight), back-to-back pairs time every method warm.
		std::vector<double> tMR, tSD, tg, tw1, tw2, tA, tTri, tAs, tEx;
		for (int k = 0; k < reps; ++k) {
#ifdef WITH_CGAL
			for (int pass = 0; pass < 2; ++pass) {
				const AlphaRun ar = alphaShape(pts, alpha, false);
				if (ar.boundary.size() != first.boundary.size()) std::fprintf(stderr, "non-deterministic alpha shape at N=%zu\n", n);
				if (pass == 0) continue;
				tA.push_back(ar.tTri + ar.tAlpha + ar.tExtract);
				tTri.push_back(ar.tTri);
				tAs.push_back(ar.tAlpha);
				tEx.push_back(ar.tExtract);
			}
#endif
			for (bnd::Method m : { bnd::Method::mostRight, bnd::Method::smallestDeviation }) {
				opt.method = m;
				for (int pass = 0; pass < 2; ++pass) {
					const auto        a = Clock::now();
					const bnd::Result r = bnd::identify(d, opt);
					const double      t = ms(a, Clock::now());
					if (r.contour != (m == bnd::Method::mostRight ? rMR : rSD).contour)
						std::fprintf(stderr, "non-deterministic result at N=%zu\n", n);
					if (pass == 1) (m == bnd::Method::mostRight ? tMR : tSD).push_back(t);
				}
			}
			// breakdown of identify: neighbour graph and the walks (public API pieces); warm after identify
			const auto                a  = Clock::now();
			const bnd::NeighbourGraph g  = bnd::buildNeighbourGraph(d, tol);
			const auto                b  = Clock::now();
			const bnd::WalkResult     w1 = bnd::walk(d, g, rMR.start, inGroup, bnd::Method::mostRight);
			const auto                c  = Clock::now();
			const bnd::WalkResult     w2 = bnd::walk(d, g, rMR.start, inGroup, bnd::Method::smallestDeviation);
			const auto                e  = Clock::now();
			tg.push_back(ms(a, b));
			tw1.push_back(ms(b, c));
			tw2.push_back(ms(c, e));
			if (w1.contour != rMR.contour || w2.failure != rSD.failure) std::fprintf(stderr, "walk differs from identify at N=%zu\n", n);
		}
		row.tMR     = median(tMR);
		row.tSD     = median(tSD);
		row.nsPer   = row.tMR * 1e6 / double(n);
		row.tGraph  = median(tg);
		row.tWalkMR = median(tw1);
		row.tWalkSD = median(tw2);
#ifdef WITH_CGAL
		row.tA       = median(tA);
		row.tTri     = median(tTri);
		row.tAlpha   = median(tAs);
		row.tExtract = median(tEx);
		row.bA       = first.boundary.size();
		row.outerA   = first.outer;
		row.comps    = first.components;
		row.bNd      = first.boundaryNd;
		{
			std::vector<char> onMR(n, 0);
			for (auto i : rMR.contour)
				onMR[size_t(i)] = 1;
			size_t both = 0, bothOuter = 0;
			for (auto i : first.boundary) {
				both += onMR[size_t(i)];
				if (first.isOuter[size_t(i)]) bothOuter += onMR[size_t(i)];
			}
			row.frac      = first.boundary.empty() ? 0 : double(both) / double(first.boundary.size());
			row.fracOuter = first.outer ? double(bothOuter) / double(first.outer) : 0;
		}
#endif
		rows.push_back(row);
		std::fprintf(stderr, "N=%zu done (generation %.0f ms, box width %.1f rmean)\n", n, row.tGen, W / kRmean);
	}

	auto opt3 = [](double v, bool have) {
		char b[32];
		if (have) std::snprintf(b, sizeof b, "%.3f", v);
		else std::snprintf(b, sizeof b, "-");
		return std::string(b);
	};
#ifdef WITH_CGAL
	const bool haveA = true;
#else
	const bool haveA = false;
#endif
	std::printf("%7s %-6s %-16s %9s %9s %9s %8s %8s %6s %6s %5s %6s %8s %8s\n", "N", "st_mR", "st_sD", "t_mR[ms]", "t_sD[ms]", "t_alpha", "alph/mR",
	            "mR[ns/p]", "|b_mR|", "|b_sD|", "ex_sD", "|b_a|", "a_in_mR", "aOut_mR");
	for (auto& r : rows) {
		std::printf("%7zu %-6s %-16s %9.3f %9.3f %9s %8s %8.1f %6zu %6zu %5zu %6s %8s %8s\n", r.n, r.stMR.c_str(), r.stSD.c_str(), r.tMR, r.tSD,
		            opt3(r.tA, haveA).c_str(), opt3(r.tA / r.tMR, haveA).c_str(), r.nsPer, r.bMR, r.bSD, r.exSD,
		            haveA ? std::to_string(r.bA).c_str() : "-", opt3(r.frac, haveA).c_str(), opt3(r.fracOuter, haveA).c_str());
	}
	std::printf("#\n# columns: st_* = failure status of the walk (ok = closed contour, all checks passed); t_* = median wall time of\n"
	            "#   bnd::identify (validate + neighbour graph + groups + walk + checks + segments); t_alpha = CGAL total;\n"
	            "#   |b_*| = distinct boundary particles; ex_sD = particles smallestDeviation leaves outside (by design);\n"
	            "#   |b_a| = alpha-shape boundary vertices (all REGULAR edges, holes included); a_in_mR = fraction of them on the\n"
	            "#   mostRight contour; aOut_mR = the same for the alpha-shape vertices on the outer boundary only.\n");
	std::printf("#\n# breakdown [ms] (medians over reps): gen = packing generation (once); graph = bnd::buildNeighbourGraph;\n"
	            "#   walk_* = bnd::walk incl. its contour checks; rest_mR = t_mR - graph - walk_mR (validate, connected groups,\n"
	            "#   start search, segments);\n"
	            "#   tri / ashape / extr = Delaunay insertion / Alpha_shape_2 construction / boundary vertices;\n"
	            "#   deg = mean neighbour count; inner = alpha boundary vertices not on the outer boundary (hole rims);\n"
	            "#   bA@nd = alpha boundary vertices at the neighbour-distance alpha; minGap/r = smallest neighbour gap / rmean\n");
	std::printf("%7s %4s %8s %8s %9s %9s %8s %8s %8s %8s %6s %5s %7s %10s\n", "N", "reps", "gen", "graph", "walk_mR", "rest_mR", "walk_sD", "tri",
	            "ashape", "extr", "deg", "inner", "bA@nd", "minGap/r");
	for (auto& r : rows) {
		const std::string inner = haveA ? std::to_string(r.bA > r.outerA ? r.bA - r.outerA : 0) : "-";
		const std::string nd    = haveA ? std::to_string(r.bNd) : "-";
		std::printf("%7zu %4zu %8.1f %8.3f %9.3f %9.3f %8.3f %8s %8s %8s %6.2f %5s %7s %10.2e\n", r.n, r.reps, r.tGen, r.tGraph, r.tWalkMR,
		            std::max(0.0, r.tMR - r.tGraph - r.tWalkMR), r.tWalkSD,
		            opt3(r.tTri, haveA).c_str(), opt3(r.tAlpha, haveA).c_str(), opt3(r.tExtract, haveA).c_str(), r.deg, inner.c_str(), nd.c_str(),
		            r.minGap / kRmean);
	}
	const Row& a = rows.front();
	const Row& b = rows.back();
	// least-squares slope of log t against log N (1 = linear)
	auto slope = [&](double Row::*t) {
		double sx = 0, sy = 0, sxx = 0, sxy = 0;
		for (auto& r : rows) {
			const double x = std::log(double(r.n)), y = std::log(r.*t);
			sx += x;
			sy += y;
			sxx += x * x;
			sxy += x * y;
		}
		const double m = double(rows.size());
		return (m * sxy - sx * sy) / (m * sxx - sx * sx);
	};
	std::printf("#\n# log-log slope over all N (1 = linear): t_mostRight %.3f, neighbour graph %.3f, mostRight walk %.3f", slope(&Row::tMR),
	            slope(&Row::tGraph), slope(&Row::tWalkMR));
#ifdef WITH_CGAL
	std::printf(", alpha shape %.3f", slope(&Row::tA));
#endif
	std::printf("\n");
	std::printf("# scaling: t_mostRight grows %.1fx for %.0fx more particles (ns/particle %.1f -> %.1f)\n", b.tMR / a.tMR, double(b.n) / double(a.n),
	            a.nsPer, b.nsPer);
	std::printf("# where the time goes at N = %zu: neighbour graph %.0f%%, mostRight walk + checks %.0f%%, rest %.0f%% of t_mostRight\n", b.n,
	            100 * b.tGraph / b.tMR, 100 * b.tWalkMR / b.tMR, 100 * std::max(0.0, b.tMR - b.tGraph - b.tWalkMR) / b.tMR);
#ifdef WITH_CGAL
	std::printf("# CGAL at N = %zu: Delaunay %.0f%%, Alpha_shape_2 construction %.0f%%, boundary extraction %.0f%%\n", b.n, 100 * b.tTri / b.tA,
	            100 * b.tAlpha / b.tA, 100 * b.tExtract / b.tA);
	std::printf("# alpha/mostRight at N = %zu: %.1fx (target >= 10x): %s\n", b.n, b.tA / b.tMR, b.tA / b.tMR >= 10 ? "met" : "NOT met");
#else
	std::printf("# alpha/mostRight: not measured (no CGAL)\n");
#endif
	std::printf("# note: targets are t_mostRight linear in N and >= 10x faster than the CGAL alpha shape at N = 1e5\n");
	bool allOk = true;
	for (auto& r : rows)
		allOk = allOk && r.stMR == "ok";
	std::printf("# mostRight status: %s\n", allOk ? "ok for every N" : "FAILED for some N (see st_mR)");
	size_t sdFailed = 0;
	for (auto& r : rows)
		sdFailed += r.stSD != "ok";
	if (sdFailed)
		std::printf("# smallestDeviation failed for %zu of %zu N: t_sD, walk_sD and |b_sD| are those of the aborted walk (the straightest\n"
		            "#   continuation leaves the outer layer into the bulk of these dense packings and closes a loop there)\n",
		            sdFailed, rows.size());
	return allOk ? 0 : 1;
}
