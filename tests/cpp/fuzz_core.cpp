// Randomised fuzz test of the YADE-independent core (boundary.hpp, weak_periodic.hpp), built with
// AddressSanitizer and UndefinedBehaviorSanitizer (target fuzz_core, CMake option YADE_EXT_SANITIZE).
//
//   fuzz_core [--sets N] [--seed S] [--only K] [--jobs J] [--verbose]
//
// Each set k draws its own generator from (S, k), so `--seed S --only K --verbose` replays one set alone
// (and prints it), and the outcome does not depend on --jobs (worker threads, default 2).
// A set is one disk assembly (random, lattices, collinear, duplicates, clusters, rings, dangling chains,
// extreme coordinates and radii, non-finite values, huge/tiny/negative/NaN tolerances, mismatched lengths)
// sent through identify() with both walks, with and without the fallback, plus buildNeighbourGraph() and
// relocateExcluded(), and one weak-periodic case (sides of 0..40 particles, duplicate heights, extreme and
// non-finite values, bad K and masses) through evaluate(), reevaluate(), weightedGradient() and stabilityBound().
// Invalid input must throw std::invalid_argument; valid input must give a result whose invariants hold
// (checked against independent brute-force computations in long double). A set slower than 2 s fails;
// one slower than 30 s is reported as a hang and aborts the run.
//
// CI (ctest fuzz_core_short): --sets 100000 --seed 1, 29 s on this 2-core machine (ASan+UBSan, core at -O1).
// Long run (documented, not in CI):
//   /tmp/bld-fuzz/fuzz_core --sets 1000000 --seed 20240601
// measured: "fuzz: 1000000 passed, 0 failed", 315 s on 2 threads, slowest set 0.30 s.
#include "boundary.hpp"
#include "test_rng.hpp"
#include "weak_periodic.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Idx   = std::vector<std::int32_t>;
using Clock = std::chrono::steady_clock;

constexpr double kNaN    = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf    = std::numeric_limits<double>::infinity();
constexpr double kMax    = std::numeric_limits<double>::max();
constexpr double kDenorm = std::numeric_limits<double>::denorm_min();
constexpr double kPi     = 3.14159265358979323846;

using testutil::Rng;

// ---------------------------------------------------------------- failure bookkeeping

struct Stats {
	std::size_t                        failed = 0;
	std::map<std::string, std::size_t> outcomes; // "method/fallback: failure" and the like
	std::map<std::string, std::size_t> families;
	double                             slowest = 0;
	std::size_t                        slowestSet = 0;
	bool                               verbose = false;
};

struct CaseCtx {
	Stats&        st;
	std::size_t   set;
	std::uint64_t seed;
	std::string   family;
	bool          failedHere = false;
	void          fail(const std::string& what)
	{
		if (!failedHere && st.failed < 30)
			std::printf("FAIL set %zu (family %s; replay: --seed %llu --only %zu): %s\n", set, family.c_str(), (unsigned long long)seed, set,
			            what.c_str());
		else if (st.verbose)
			std::printf("  also: %s\n", what.c_str());
		failedHere = true;
	}
	void check(bool ok, const std::string& what)
	{
		if (!ok) fail(what);
	}
};

// ---------------------------------------------------------------- disk assemblies

void push(bnd::Disks& d, double x, double y, double r)
{
	d.x.push_back(x);
	d.y.push_back(y);
	d.r.push_back(r);
}

std::size_t drawSize(Rng& g)
{
	const double u = g.unit();
	if (u < 0.25) return g.below(6);           // 0..5: the degenerate end
	if (u < 0.99) return g.below(61);          // 0..60
	return 150 + g.below(251);                 // occasionally a few hundred
}

bnd::Disks makeDisks(Rng& g, std::string& family)
{
	bnd::Disks  d;
	const int   kind = int(g.below(9));
	std::size_t n    = drawSize(g);
	switch (kind) {
		case 0: { // random in a box, dilute to dense
			family           = "random";
			const double den = g.pick({ 0.6, 1.0, 1.5, 3.0 });
			const double L   = std::sqrt(double(n) + 1) * den;
			const double r0  = g.uniform(0.2, 0.7), dr = g.chance(0.5) ? 0 : g.uniform(0, 0.3);
			for (std::size_t i = 0; i < n; ++i)
				push(d, g.uniform(0, L), g.uniform(0, L), r0 + g.uniform(-dr, dr) * r0);
			break;
		}
		case 1: { // square or hexagonal lattice, touching or nearly, with holes and jitter sometimes
			family         = "lattice";
			const bool hex = g.chance(0.5);
			const int  nx = 1 + int(g.below(9)), ny = 1 + int(g.below(9));
			const double r      = 0.5 * g.pick({ 1.0, 1.0, 1 - 1e-12, 1 + 1e-12, 0.9, 1.1 });
			const double jitter = g.pick({ 0.0, 0.0, 1e-15, 1e-9, 0.05 });
			const double holes  = g.chance(0.3) ? g.uniform(0, 0.3) : 0;
			for (int j = 0; j < ny; ++j)
				for (int i = 0; i < nx; ++i) {
					if (g.chance(holes)) continue;
					const double x = i + (hex && (j % 2) ? 0.5 : 0.0), y = hex ? j * std::sqrt(3.0) / 2 : double(j);
					push(d, x + jitter * g.uniform(-1, 1), y + jitter * g.uniform(-1, 1), r);
				}
			break;
		}
		case 2: { // collinear, on an axis or at any angle, a few off the line sometimes
			family          = "collinear";
			const double an = g.chance(0.5) ? g.pick({ 0.0, kPi / 2, kPi, kPi / 4 }) : g.uniform(0, 2 * kPi);
			const double ux = std::cos(an), uy = std::sin(an), sp = g.uniform(0.5, 1.5);
			const bool   randomT = g.chance(0.3);
			for (std::size_t i = 0; i < n; ++i) {
				const double t = randomT ? g.uniform(0, double(n) * sp) : double(i) * sp;
				push(d, t * ux, t * uy, g.chance(0.8) ? 0.5 : g.uniform(0, 1));
			}
			const std::size_t off = g.chance(0.3) ? g.below(3) + 1 : 0;
			for (std::size_t k = 0; k < off && n; ++k)
				push(d, g.uniform(0, double(n) * sp) * ux - uy * g.uniform(-1, 1), g.uniform(0, double(n) * sp) * uy + ux * g.uniform(-1, 1), 0.5);
			break;
		}
		case 3: { // duplicate points: copies of a small base set, or all at one point
			family = "duplicates";
			if (g.chance(0.3)) {
				const double r = g.pick({ 0.0, 0.5, 1.0 });
				for (std::size_t i = 0; i < n; ++i)
					push(d, 1.0, 2.0, r);
			} else {
				const std::size_t base = 1 + g.below(12);
				bnd::Disks        b;
				for (std::size_t i = 0; i < base; ++i)
					push(b, std::floor(g.uniform(0, 4)), std::floor(g.uniform(0, 4)), 0.5);
				for (std::size_t i = 0; i < n; ++i) {
					const std::size_t k = g.below(base);
					push(d, b.x[k], b.y[k], g.chance(0.8) ? b.r[k] : g.uniform(0.3, 0.8));
				}
			}
			break;
		}
		case 4: { // separate clusters: several groups, the rest detached
			family           = "clusters";
			const int groups = 2 + int(g.below(4));
			for (std::size_t i = 0; i < n; ++i) {
				const int    c  = int(g.below(std::size_t(groups)));
				const double cx = 100.0 * c, cy = 37.0 * (c % 2);
				push(d, cx + g.uniform(0, 4), cy + g.uniform(0, 4), 0.6);
			}
			break;
		}
		case 5: { // ring or annulus: a hole inside
			family           = "ring";
			const double R   = 0.5 + double(n) / (2 * kPi) * g.uniform(0.7, 1.3);
			const double wid = g.chance(0.5) ? 0 : g.uniform(0, 3);
			for (std::size_t i = 0; i < n; ++i) {
				const double a = 2 * kPi * double(i) / double(std::max<std::size_t>(n, 1)) + g.uniform(0, 0.05), rr = R + g.uniform(0, wid);
				push(d, rr * std::cos(a), rr * std::sin(a), 0.5 * g.uniform(0.9, 1.2));
			}
			break;
		}
		case 6: { // degenerate radii: 0, denormal, tiny, huge, mixed in one set
			family = "radii";
			static const std::vector<double> radii{ 0.0, -0.0, kDenorm, 1e-300, 1e-10, 0.5, 1e10, 1e150, 1e300, kMax / 4, kMax };
			const bool                mixed = g.chance(0.5);
			const double              one   = g.pick(radii);
			for (std::size_t i = 0; i < n; ++i)
				push(d, g.uniform(0, 10), g.uniform(0, 10), mixed ? g.pick(radii) : one);
			break;
		}
		case 7: { // extreme coordinates: each point at its own scale, or huge offsets
			family = "coordinates";
			static const std::vector<double> vals{ 0.0, kDenorm, 1e-300, 1e-150, 1.0, 1e15, 1e150, 1e300, kMax / 2, kMax, -kMax };
			for (std::size_t i = 0; i < n; ++i) {
				double x = g.chance(0.5) ? g.pick(vals) : g.logUniform(-300, 300), y = g.chance(0.5) ? g.pick(vals) : g.logUniform(-300, 300);
				if (g.chance(0.5)) x = -x;
				if (g.chance(0.5)) y = -y;
				push(d, x, y, g.chance(0.5) ? 0.5 : std::fabs(x) * g.uniform(0, 1));
			}
			break;
		}
		default: { // star / spiky outline: long dangling chains off a core
			family = "chains";
			for (std::size_t i = 0; i < n; ++i) {
				const int    arm = int(g.below(5));
				const double a = 2 * kPi * arm / 5, t = double(g.below(12));
				push(d, t * std::cos(a) + g.uniform(-0.05, 0.05), t * std::sin(a) + g.uniform(-0.05, 0.05), 0.5);
			}
			break;
		}
	}
	// Radii or coordinates this extreme give (nearly) complete neighbour graphs, where a walk from a start
	// inside the hull costs O(N^3) (up to 2E+4 steps, each scanning N-1 neighbours): seconds for N = 400,
	// bounded but not what the hang guard is for. Dense sets are kept to at most 120 particles.
	if ((kind == 6 || kind == 7) && d.size() > 120) {
		d.x.resize(120);
		d.y.resize(120);
		d.r.resize(120);
	}
	// global scale and offset: the same assembly from 1e-300 m to 1e300 m
	if (kind != 6 && kind != 7 && g.chance(0.35)) {
		const double s = g.chance(0.5) ? g.pick({ 1e-300, 1e-200, 1e-150, 1e-10, 1e10, 1e150, 1e200, 1e300 }) : g.logUniform(-300, 300);
		for (std::size_t i = 0; i < d.size(); ++i) {
			d.x[i] *= s;
			d.y[i] *= s;
			d.r[i] *= s;
		}
	}
	if (g.chance(0.1)) { // huge offset: relative precision lost
		const double ox = g.pick({ 1e6, 1e12, 1e16, 1e100, -1e300 }), oy = g.chance(0.5) ? ox : 0;
		for (std::size_t i = 0; i < d.size(); ++i) {
			d.x[i] += ox;
			d.y[i] += oy;
		}
	}
	// corruptions: non-finite values, negative radius, -0, mismatched lengths
	if (d.size() && g.chance(0.06)) {
		const std::size_t i = g.below(d.size());
		const double      bad = g.pick({ kNaN, kInf, -kInf });
		switch (g.below(3)) {
			case 0: d.x[i] = bad; break;
			case 1: d.y[i] = bad; break;
			default: d.r[i] = bad; break;
		}
	}
	if (d.size() && g.chance(0.03)) d.r[g.below(d.size())] = g.pick({ -1.0, -kDenorm, -1e300 });
	if (d.size() && g.chance(0.02)) d.r[g.below(d.size())] = -0.0; // valid: -0 is not negative
	if (d.size() && g.chance(0.02)) {
		switch (g.below(3)) {
			case 0: d.x.pop_back(); break;
			case 1: d.y.pop_back(); break;
			default: d.r.pop_back(); break;
		}
	}
	if (g.chance(0.03)) { // shuffle: the result should not depend on a nice input order (checked only for crashes)
		for (std::size_t i = d.x.size(); i > 1; --i) {
			const std::size_t j = g.below(i);
			if (j < d.x.size() && j < d.y.size() && j < d.r.size() && i - 1 < d.x.size() && i - 1 < d.y.size() && i - 1 < d.r.size()) {
				std::swap(d.x[i - 1], d.x[j]);
				std::swap(d.y[i - 1], d.y[j]);
				std::swap(d.r[i - 1], d.r[j]);
			}
		}
	}
	return d;
}

double drawTolerance(Rng& g, const bnd::Disks& d)
{
	double rmean = 0;
	for (double r : d.r)
		if (std::isfinite(r)) rmean += std::fabs(r) / double(d.r.size());
	const double u = g.unit();
	if (u < 0.25) return 0;
	if (d.size() > 120 && u >= 0.60 && u < 0.88) return rmean * g.uniform(0, 0.5); // no complete graphs of hundreds (see above)
	if (u < 0.60) return rmean * g.uniform(0, 0.5);
	if (u < 0.68) return rmean * g.uniform(0.5, 5);
	if (u < 0.78) return g.logUniform(-300, 300);
	if (u < 0.83) return g.pick({ kDenorm, 1e-300, 1e-100 });
	if (u < 0.88) return g.pick({ 1e100, 1e300, kMax });
	if (u < 0.91) return -0.0;
	if (u < 0.95) return g.pick({ -1.0, -kDenorm, -1e300 });
	return g.pick({ kNaN, kInf, -kInf });
}

// ---------------------------------------------------------------- independent checks of a boundary result

bool inputValid(const bnd::Disks& d, double tol)
{
	if (d.y.size() != d.x.size() || d.r.size() != d.x.size()) return false;
	if (!std::isfinite(tol) || tol < 0) return false;
	for (std::size_t i = 0; i < d.x.size(); ++i)
		if (!std::isfinite(d.x[i]) || !std::isfinite(d.y[i]) || !std::isfinite(d.r[i]) || d.r[i] < 0) return false;
	return true;
}

// Largest |value| among coordinates, radii and the tolerance.
double magnitude(const bnd::Disks& d, double tol)
{
	double m = std::fabs(tol);
	for (std::size_t i = 0; i < d.size(); ++i)
		m = std::max({ m, std::fabs(d.x[i]), std::fabs(d.y[i]), d.r[i] });
	return m;
}

// Smallest non-zero |value|, to tell when squares could underflow.
double smallestNonZero(const bnd::Disks& d)
{
	double m = kInf;
	for (std::size_t i = 0; i < d.size(); ++i)
		for (double v : { d.x[i], d.y[i], d.r[i] })
			if (v != 0) m = std::min(m, std::fabs(v));
	return m;
}

struct Row {
	const std::int32_t* b;
	const std::int32_t* e;
	const std::int32_t* begin() const { return b; }
	const std::int32_t* end() const { return e; }
};

struct GraphCheck {
	bnd::NeighbourGraph g; // from buildNeighbourGraph, validated
	std::size_t         n  = 0;
	bool                ok = false;
	Row                 row(std::size_t i) const { return { g.adj.data() + g.start[i], g.adj.data() + g.start[i + 1] }; }
	bool                has(std::size_t i, std::int32_t j) const { return std::binary_search(row(i).begin(), row(i).end(), j); }
};

// Validates the CSR graph's structure and compares its pairs with a brute-force O(N^2) test in long double;
// pairs within a relative 1e-9 of the threshold may go either way.
GraphCheck checkGraph(const bnd::Disks& d, double tol, bnd::NeighbourGraph&& graph, CaseCtx& ctx, bool compareBrute)
{
	GraphCheck   gc;
	gc.g                       = std::move(graph);
	const bnd::NeighbourGraph& g = gc.g;
	const size_t n = d.size();
	gc.n           = n;
	gc.ok          = true;
	if (g.start.size() != n + 1 || (n && g.start[0] != 0) || (n && std::size_t(g.start[n]) != g.adj.size())) {
		ctx.fail("graph: malformed start array");
		gc.ok = false;
		return gc;
	}
	for (size_t i = 0; i < n; ++i) {
		if (g.start[i] > g.start[i + 1]) {
			ctx.fail("graph: start not monotone");
			gc.ok = false;
			return gc;
		}
		for (auto e = g.start[i]; e < g.start[i + 1]; ++e) {
			const auto j = g.adj[size_t(e)];
			if (j < 0 || size_t(j) >= n || size_t(j) == i) {
				ctx.fail("graph: neighbour index out of range or self loop at " + std::to_string(i));
				gc.ok = false;
				return gc;
			}
		}
		if (!std::is_sorted(gc.row(i).begin(), gc.row(i).end()) || std::adjacent_find(gc.row(i).begin(), gc.row(i).end()) != gc.row(i).end()) {
			ctx.fail("graph: neighbours of " + std::to_string(i) + " not sorted/unique");
			gc.ok = false;
		}
	}
	for (size_t i = 0; i < n && gc.ok; ++i)
		for (auto j : gc.row(i))
			if (!gc.has(size_t(j), std::int32_t(i))) {
				ctx.fail("graph: not symmetric");
				gc.ok = false;
				break;
			}
	if (!compareBrute || !gc.ok) return gc;
	for (size_t i = 0; i < n; ++i)
		for (size_t j = i + 1; j < n; ++j) {
			const long double dx = (long double)d.x[i] - d.x[j], dy = (long double)d.y[i] - d.y[j];
			const long double dist = std::sqrt(dx * dx + dy * dy), reach = (long double)d.r[i] + d.r[j] + tol;
			const bool        has = gc.has(i, std::int32_t(j));
			if (!(reach > 0)) {
				if (has) ctx.fail("graph: pair " + std::to_string(i) + "," + std::to_string(j) + " with zero reach is a neighbour");
				continue;
			}
			const long double rel = (dist - reach) / reach;
			if (rel < -1e-9L && !has) {
				char buf[200];
				std::snprintf(buf, sizeof buf, "graph: pair %zu,%zu with gap %.3Lg < tolerance %.3g is missing (reach %.3Lg)", i, j, dist - reach + tol, tol, reach);
				ctx.fail(buf);
			}
			if (rel > 1e-9L && has) ctx.fail("graph: pair " + std::to_string(i) + "," + std::to_string(j) + " beyond the tolerance is a neighbour");
		}
	return gc;
}

// Distance from p to segment ab, long double.
long double segDist(long double px, long double py, long double ax, long double ay, long double bx, long double by)
{
	const long double vx = bx - ax, vy = by - ay, wx = px - ax, wy = py - ay, vv = vx * vx + vy * vy;
	long double       t = vv > 0 ? (wx * vx + wy * vy) / vv : 0;
	t                   = std::min<long double>(1, std::max<long double>(0, t));
	const long double ex = wx - t * vx, ey = wy - t * vy;
	return std::sqrt(ex * ex + ey * ey);
}

// -1: clearly outside the closed contour, +1: clearly inside, 0: within `band` of it.
int sideOf(const bnd::Disks& d, const Idx& c, std::size_t p, long double band)
{
	const std::size_t n  = c.size();
	const long double px = d.x[p], py = d.y[p];
	int               winding = 0;
	for (std::size_t k = 0; k < n; ++k) {
		const long double ax = d.x[size_t(c[k])], ay = d.y[size_t(c[k])], bx = d.x[size_t(c[(k + 1) % n])], by = d.y[size_t(c[(k + 1) % n])];
		if (segDist(px, py, ax, ay, bx, by) <= band) return 0;
		const long double o = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
		if (ay <= py && by > py && o > 0) ++winding;
		else if (by <= py && ay > py && o < 0)
			--winding;
	}
	return winding != 0 ? 1 : -1;
}

bool properCross(const bnd::Disks& d, std::int32_t a, std::int32_t b, std::int32_t p, std::int32_t q)
{
	auto o = [&](std::int32_t u, std::int32_t v, std::int32_t w) {
		const long double r = ((long double)d.x[size_t(v)] - d.x[size_t(u)]) * ((long double)d.y[size_t(w)] - d.y[size_t(u)])
		        - ((long double)d.y[size_t(v)] - d.y[size_t(u)]) * ((long double)d.x[size_t(w)] - d.x[size_t(u)]);
		return r;
	};
	const long double o1 = o(a, b, p), o2 = o(a, b, q), o3 = o(p, q, a), o4 = o(p, q, b);
	// a clear crossing only: every orientation well away from zero relative to the segment lengths
	auto len2 = [&](std::int32_t u, std::int32_t v) {
		const long double dx = (long double)d.x[size_t(v)] - d.x[size_t(u)], dy = (long double)d.y[size_t(v)] - d.y[size_t(u)];
		return dx * dx + dy * dy;
	};
	const long double eps = 1e-9L * std::sqrt(len2(a, b) * len2(p, q));
	return ((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) && ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps));
}

bool inRange(const Idx& v, std::size_t n)
{
	for (auto i : v)
		if (i < 0 || std::size_t(i) >= n) return false;
	return true;
}

bool unique(Idx v)
{
	std::sort(v.begin(), v.end());
	return std::adjacent_find(v.begin(), v.end()) == v.end();
}

bool disjoint(const Idx& a, const Idx& b, std::size_t n)
{
	std::vector<char> in(n, 0);
	for (auto i : a)
		in[size_t(i)] = 1;
	for (auto i : b)
		if (in[size_t(i)]) return false;
	return true;
}

std::string optName(const bnd::Options& o)
{
	std::string s = bnd::methodName(o.method);
	if (o.useFallback) s += std::string("+fb:") + bnd::methodName(o.fallback);
	return s;
}

void checkResult(const bnd::Disks& d, const bnd::Options& o, const bnd::Result& r, const GraphCheck& gc, bool moderate, CaseCtx& ctx)
{
	const std::size_t n  = d.size();
	const std::string on = optName(o) + ": ";
	const int         f = int(r.failure), pf = int(r.primaryFailure);
	ctx.check(f >= 0 && f < bnd::kFailureKinds && pf >= 0 && pf < bnd::kFailureKinds, on + "failure outside the enum");
	if (!(f >= 0 && f < bnd::kFailureKinds)) return;
	ctx.st.outcomes[on + bnd::failureName(r.failure)]++;
	ctx.check(r.fallbackUsed == (o.useFallback && o.fallback != o.method && r.primaryFailure != bnd::Failure::none), on + "fallbackUsed inconsistent");
	ctx.check(r.usedMethod == (r.fallbackUsed ? o.fallback : o.method), on + "usedMethod inconsistent");
	if (!r.fallbackUsed) ctx.check(r.failure == r.primaryFailure, on + "failure differs from primaryFailure without fallback");
	if (n == 0) {
		ctx.check(r.failure == bnd::Failure::none && r.contour.empty() && r.excluded.empty() && r.detached.empty() && r.neighbourPairs == 0,
		          on + "empty input gives a non-empty result");
		return;
	}
	ctx.check(r.start >= 0 && std::size_t(r.start) < n, on + "start out of range");
	ctx.check(!r.contour.empty(), on + "empty contour for non-empty input");
	ctx.check(inRange(r.contour, n), on + "contour index out of range");
	ctx.check(inRange(r.excluded, n), on + "excluded index out of range");
	ctx.check(inRange(r.detached, n), on + "detached index out of range");
	if (!inRange(r.contour, n) || !inRange(r.excluded, n) || !inRange(r.detached, n) || r.start < 0 || std::size_t(r.start) >= n) return;
	if (!r.contour.empty()) ctx.check(r.contour[0] == r.start, on + "contour does not begin at start");
	ctx.check(r.contour.size() <= bnd::kStepBoundFactor * r.neighbourPairs + 4, on + "contour longer than the step bound");
	ctx.check(unique(r.excluded), on + "excluded has duplicates");
	ctx.check(unique(r.detached), on + "detached has duplicates");
	ctx.check(disjoint(r.contour, r.excluded, n), on + "excluded overlaps the contour");
	ctx.check(disjoint(r.contour, r.detached, n), on + "detached overlaps the contour");
	ctx.check(disjoint(r.excluded, r.detached, n), on + "detached overlaps excluded");
	const bool ok = r.failure == bnd::Failure::none;
	if (ok && r.usedMethod == bnd::Method::mostRight) ctx.check(r.excluded.empty(), on + "mostRight ok with excluded particles");
	// segments: for ok a partition of the contour's particles, else empty
	const auto& sg  = r.segments;
	Idx         all = sg.left;
	for (const Idx* s : { &sg.bottom, &sg.right, &sg.top })
		all.insert(all.end(), s->begin(), s->end());
	if (ok) {
		ctx.check(inRange(all, n) && unique(all), on + "segments overlap or hold bad indices");
		std::set<std::int32_t> cs(r.contour.begin(), r.contour.end()), ss(all.begin(), all.end());
		ctx.check(cs == ss, on + "segments are not a partition of the contour's particles");
	} else
		ctx.check(all.empty(), on + "segments filled for a failed walk");
	if (!gc.ok || gc.n != n) return;
	// contour steps run along graph edges (closed for ok)
	const std::size_t nc = r.contour.size();
	for (std::size_t k = 0; k + 1 < nc + (ok && nc > 1 ? 1 : 0); ++k) {
		const auto a = r.contour[k], b = r.contour[(k + 1) % nc];
		if (!gc.has(size_t(a), b)) {
			ctx.fail(on + "contour step " + std::to_string(a) + "->" + std::to_string(b) + " is not a neighbour pair");
			break;
		}
	}
	// groups: detached = everything outside start's group, which is a largest group and holds its left-most particle
	std::vector<std::int32_t> grp(n, -1);
	std::vector<std::size_t>  size;
	for (std::size_t s = 0; s < n; ++s) {
		if (grp[s] >= 0) continue;
		const std::int32_t id = std::int32_t(size.size());
		size.push_back(0);
		Idx stack{ std::int32_t(s) };
		grp[s] = id;
		while (!stack.empty()) {
			const auto i = stack.back();
			stack.pop_back();
			++size.back();
			for (auto j : gc.row(size_t(i)))
				if (grp[size_t(j)] < 0) {
					grp[size_t(j)] = id;
					stack.push_back(j);
				}
		}
	}
	const std::int32_t sg0 = grp[size_t(r.start)];
	ctx.check(size[size_t(sg0)] == *std::max_element(size.begin(), size.end()), on + "start's group is not a largest one");
	Idx det;
	for (std::size_t i = 0; i < n; ++i)
		if (grp[i] != sg0) det.push_back(std::int32_t(i));
	Idx rd = r.detached;
	std::sort(rd.begin(), rd.end());
	ctx.check(rd == det, on + "detached differs from the particles outside start's group");
	for (std::size_t i = 0; i < n; ++i)
		if (grp[i] == sg0) {
			const double li = d.x[i] - d.r[i], ls = d.x[size_t(r.start)] - d.r[size_t(r.start)];
			if (li < ls) {
				ctx.fail(on + "particle " + std::to_string(i) + " of start's group lies further left than start");
				break;
			}
		}
	for (auto i : r.contour)
		if (grp[size_t(i)] != sg0) {
			ctx.fail(on + "contour leaves start's group");
			break;
		}
	for (auto i : r.excluded)
		if (grp[size_t(i)] != sg0) {
			ctx.fail(on + "excluded particle outside start's group");
			break;
		}
	// geometry of an ok contour, where long double arithmetic can judge it
	if (!ok || !moderate || nc > 2000) return;
	long double area = 0, L = 0;
	for (std::size_t k = 0; k < nc; ++k) {
		const auto a = size_t(r.contour[k]), b = size_t(r.contour[(k + 1) % nc]);
		area += 0.5L * ((long double)d.x[a] * d.y[b] - (long double)d.x[b] * d.y[a]);
	}
	for (std::size_t i = 0; i < n; ++i)
		L = std::max<long double>(L, std::max(std::fabs(d.x[i]), std::fabs(d.y[i])) + d.r[i]);
	ctx.check(area >= -1e-9L * L * L, on + "ok contour is clockwise");
	if (nc <= 400)
		for (std::size_t s = 0; s < nc && !ctx.failedHere; ++s)
			for (std::size_t t = s + 1; t < nc; ++t) {
				const auto a = r.contour[s], b = r.contour[(s + 1) % nc], p = r.contour[t], q = r.contour[(t + 1) % nc];
				if (a == p || a == q || b == p || b == q) continue;
				if (properCross(d, a, b, p, q)) {
					ctx.fail(on + "ok contour crosses itself");
					break;
				}
			}
	if (nc < 3) return;
	std::vector<char> onC(n, 0), exc(n, 0);
	for (auto i : r.contour)
		onC[size_t(i)] = 1;
	for (auto i : r.excluded)
		exc[size_t(i)] = 1;
	const long double band = 1e-9L * L;
	for (std::size_t i = 0; i < n; ++i) {
		if (grp[i] != sg0 || onC[i]) continue;
		const int side = sideOf(d, r.contour, i, band);
		if (!exc[i] && side < 0) {
			ctx.fail(on + "group particle " + std::to_string(i) + " lies outside an ok contour and is not excluded");
			break;
		}
		if (exc[i] && side > 0) {
			ctx.fail(on + "excluded particle " + std::to_string(i) + " lies inside the contour");
			break;
		}
		if (exc[i]) {
			bool touches = false;
			for (auto j : gc.row(i))
				touches = touches || onC[size_t(j)];
			ctx.check(touches, on + "excluded particle without a contour neighbour in an ok result");
		}
	}
}

// relocateExcluded must never turn a gap >= 0 into an overlap, must move only listed particles and keep them finite.
void checkRelocate(const bnd::Disks& d0, const Idx& excluded, const Idx& contour, bool moderate, CaseCtx& ctx, const char* what)
{
	bnd::Disks        d     = d0;
	const std::size_t moved = bnd::relocateExcluded(d, excluded, contour);
	ctx.st.outcomes[std::string("relocate: ") + (moved ? "moved" : "none")]++;
	ctx.check(moved <= excluded.size(), std::string(what) + ": moved more particles than listed");
	std::vector<char> listed(d.size(), 0);
	for (auto i : excluded)
		listed[size_t(i)] = 1;
	std::size_t changed = 0;
	for (std::size_t i = 0; i < d.size(); ++i) {
		const bool same = d.x[i] == d0.x[i] && d.y[i] == d0.y[i];
		if (!same) ++changed;
		if (!same && !listed[i]) ctx.fail(std::string(what) + ": moved particle " + std::to_string(i) + " that was not listed");
		if (!std::isfinite(d.x[i]) || !std::isfinite(d.y[i])) ctx.fail(std::string(what) + ": particle " + std::to_string(i) + " moved to a non-finite position");
		if (d.r[i] != d0.r[i] && !(std::isnan(d.r[i]) && std::isnan(d0.r[i]))) ctx.fail(std::string(what) + ": radius changed");
	}
	ctx.check(changed <= moved, std::string(what) + ": more particles changed than reported moved");
	if (!moderate || !changed) return;
	for (std::size_t i = 0; i < d.size(); ++i) {
		if (!listed[i]) continue;
		for (std::size_t j = 0; j < d.size(); ++j) {
			if (j == i) continue;
			const double R = d0.r[i] + d0.r[j], before = std::hypot(d0.x[i] - d0.x[j], d0.y[i] - d0.y[j]);
			if (before < R) continue; // overlapping already: allowed to stay so
			const double after = std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]);
			const double scale = std::max({ R, std::fabs(d0.x[i]), std::fabs(d0.y[i]), std::fabs(d0.x[j]), std::fabs(d0.y[j]), 1e-300 });
			if (after - R < -1e-9 * scale) {
				char buf[200];
				std::snprintf(buf, sizeof buf, "%s: particles %zu,%zu overlap by %.3g after relocation (gap before %.3g)", what, i, j, R - after, before - R);
				ctx.fail(buf);
				return;
			}
		}
	}
}

void fuzzBoundary(Rng& g, CaseCtx& ctx)
{
	bnd::Disks   d   = makeDisks(g, ctx.family);
	const double tol = drawTolerance(g, d);
	ctx.st.families[ctx.family]++;
	const bool valid = inputValid(d, tol);
	if (ctx.st.verbose) {
		std::printf("set %zu: %s, n=%zu, tolerance %.17g\n", ctx.set, ctx.family.c_str(), d.x.size(), tol);
		for (std::size_t i = 0; i < d.x.size() && i < d.y.size() && i < d.r.size(); ++i)
			std::printf("  %zu: %.17g %.17g %.17g\n", i, d.x[i], d.y[i], d.r[i]);
	}
	// moderate: long double brute force is reliable, squares neither overflow nor underflow in double
	const bool moderate = valid && magnitude(d, tol) < 1e100 && smallestNonZero(d) > 1e-100 && (tol == 0 || tol > 1e-100);

	std::vector<bnd::Options> opts;
	for (auto m : { bnd::Method::mostRight, bnd::Method::smallestDeviation })
		for (bool fb : { false, true }) {
			bnd::Options o;
			o.method             = m;
			o.useFallback        = fb;
			o.fallback           = m == bnd::Method::mostRight ? bnd::Method::smallestDeviation : bnd::Method::mostRight;
			o.neighbourTolerance = tol;
			opts.push_back(o);
		}
	if (g.chance(0.05)) { // fallback to the same method: must not count as a fallback
		bnd::Options o = opts[1];
		o.fallback     = o.method;
		opts.push_back(o);
	}

	if (!valid) {
		for (const auto& o : opts) {
			try {
				(void)bnd::identify(d, o);
				ctx.fail(optName(o) + ": invalid input accepted");
			} catch (const std::invalid_argument&) {
				ctx.st.outcomes["boundary: invalid_argument"]++;
			} catch (const std::exception& e) {
				ctx.fail(optName(o) + ": invalid input threw a non-invalid_argument: " + e.what());
			} catch (...) {
				ctx.fail(optName(o) + ": invalid input threw a non-exception");
			}
		}
		try {
			bnd::validate(d, tol);
			ctx.fail("validate() accepted invalid input");
		} catch (const std::invalid_argument&) {
		}
		return;
	}
	GraphCheck gc;
	try {
		gc = checkGraph(d, tol, bnd::buildNeighbourGraph(d, tol), ctx, d.size() <= 400);
	} catch (const std::exception& e) {
		ctx.fail(std::string("buildNeighbourGraph threw on valid input: ") + e.what());
	}
	for (const auto& o : opts) {
		bnd::Result r;
		try {
			r = bnd::identify(d, o);
		} catch (const std::exception& e) {
			ctx.fail(optName(o) + ": valid input threw: " + e.what());
			continue;
		} catch (...) {
			ctx.fail(optName(o) + ": valid input threw a non-exception");
			continue;
		}
		if (ctx.st.verbose)
			std::printf("%s: %s (primary %s), contour %zu, excluded %zu, detached %zu, pairs %zu\n", optName(o).c_str(), bnd::failureName(r.failure),
			            bnd::failureName(r.primaryFailure), r.contour.size(), r.excluded.size(), r.detached.size(), r.neighbourPairs);
		checkResult(d, o, r, gc, valid && magnitude(d, tol) < 1e300, ctx);
		if (ctx.failedHere) continue;
		if (gc.ok) ctx.check(r.neighbourPairs == gc.g.edgeCount(), optName(o) + ": neighbourPairs differs from the graph");
		if (!r.excluded.empty() && !r.contour.empty()) checkRelocate(d, r.excluded, r.contour, moderate, ctx, "relocate(result)");
	}
	// relocateExcluded with an arbitrary list: any in-range particles, any in-range "contour"
	if (d.size() && g.chance(0.3)) {
		Idx ex, co;
		for (std::size_t i = 0; i < d.size(); ++i) {
			if (g.chance(0.3)) ex.push_back(std::int32_t(i));
			else if (g.chance(0.5))
				co.push_back(std::int32_t(i));
		}
		if (g.chance(0.2)) co.push_back(co.empty() ? 0 : co[0]); // repeated contour entries are allowed
		checkRelocate(d, ex, co, moderate, ctx, "relocate(random lists)");
	}
}

// ---------------------------------------------------------------- weak periodic coupling

wpbc::Side makeSide(Rng& g, bool& moderate)
{
	wpbc::Side  s;
	std::size_t n = g.chance(0.1) ? g.below(3) : g.below(41);
	const int   kind = int(g.below(5));
	double      ys = g.chance(0.8) ? 1.0 : g.pick({ 1e-300, 1e-150, 1e-10, 1e10, 1e150, 1e300 });
	double      vs = g.chance(0.8) ? 1.0 : g.pick({ 0.0, 1e-300, 1e-150, 1e10, 1e150, 1e300 });
	if (ys > 1e100 || vs > 1e100 || ys < 1e-100) moderate = false;
	const double v0 = g.chance(0.2) ? g.uniform(-1e6, 1e6) * vs : 0; // common offset: residuals cancel
	for (std::size_t i = 0; i < n; ++i) {
		double y;
		switch (kind) {
			case 0: y = g.uniform(0, 10); break;                                    // random
			case 1: y = double(i % 3);                                              // many duplicate heights
				break;
			case 2: y = 5.0; break;                                                 // all at one height
			case 3: y = double(i) * 0.5; break;                                     // ordered
			default: y = double(n - i) + (g.chance(0.3) ? 1e-15 * g.uniform(-1, 1) : 0.0); // reversed, near ties
		}
		s.y.push_back(y * ys);
		s.v.push_back(v0 + g.uniform(-1, 1) * vs);
	}
	if (g.chance(0.03)) {
		s.y.push_back(g.pick({ kMax, -kMax, kDenorm }));
		s.v.push_back(g.pick({ kMax, -kMax, 0.0 }));
		moderate = false;
	}
	if (s.y.size() && g.chance(0.05)) (g.chance(0.5) ? s.y : s.v)[g.below(s.y.size())] = g.pick({ kNaN, kInf, -kInf });
	if (s.y.size() && g.chance(0.02)) (g.chance(0.5) ? s.y : s.v).pop_back();
	return s;
}

bool sideValid(const wpbc::Side& s)
{
	if (s.y.size() != s.v.size() || s.y.size() < 2) return false;
	for (std::size_t i = 0; i < s.y.size(); ++i)
		if (!std::isfinite(s.y[i]) || !std::isfinite(s.v[i])) return false;
	return true;
}

bool allFinite(const std::vector<double>& v)
{
	for (double x : v)
		if (!std::isfinite(x)) return false;
	return true;
}

// Forces sum to zero, power is -2W: checked relative to the magnitudes involved.
void checkForces(const wpbc::Side& L, const wpbc::Side& R, double K, const wpbc::Evaluation& e, const std::vector<double>& fL, const std::vector<double>& fR,
                 bool moderate, CaseCtx& ctx, const char* what)
{
	const std::string w = what;
	ctx.check(fL.size() == L.y.size() && fR.size() == R.y.size(), w + ": force vectors have the wrong size");
	if (fL.size() != L.y.size() || fR.size() != R.y.size()) return;
	ctx.check(!(e.work < 0) && !(e.mismatch < 0), w + ": negative work or mismatch");
	if (!moderate) return;
	ctx.check(allFinite(fL) && allFinite(fR) && std::isfinite(e.work) && std::isfinite(e.mismatch) && std::isfinite(e.meanResidualLeft)
	                  && std::isfinite(e.meanResidualRight),
	          w + ": non-finite output for moderate input");
	double vmin = kInf, vmax = -kInf;
	for (const auto* s : { &L, &R })
		for (double v : s->v) {
			vmin = std::min(vmin, v);
			vmax = std::max(vmax, v);
		}
	long double sum = 0, power = 0, powerAbs = 0, vAbs = 0;
	for (std::size_t i = 0; i < fL.size(); ++i) {
		sum += fL[i];
		power += (long double)fL[i] * L.v[i];
		powerAbs += std::fabs((long double)fL[i] * L.v[i]);
		vAbs = std::max<long double>(vAbs, std::fabs(L.v[i]));
	}
	for (std::size_t i = 0; i < fR.size(); ++i) {
		sum += fR[i];
		power += (long double)fR[i] * R.v[i];
		powerAbs += std::fabs((long double)fR[i] * R.v[i]);
		vAbs = std::max<long double>(vAbs, std::fabs(R.v[i]));
	}
	// each term adds -K r, +K r wa, +K r wb with |r| <= 2 (vmax - vmin): the rounding of the sum scales with that
	const long double terms = (long double)(L.y.size() + R.y.size());
	const long double scale = 4.0L * K * terms * ((long double)vmax - vmin) + 1e-300L;
	ctx.check(std::fabs(sum) <= 1e-12L * scale * terms, w + ": forces do not sum to zero");
	// the velocities' rounding (|v| up to vAbs) enters each residual
	const long double pscale = powerAbs + 2 * (long double)e.work + 1e-15L * K * terms * vAbs * vAbs * terms + 1e-300L;
	ctx.check(std::fabs(power + 2 * (long double)e.work) <= 1e-9L * pscale, w + ": power differs from -2W");
}

void fuzzCoupling(Rng& g, CaseCtx& ctx)
{
	bool         moderate = true;
	wpbc::Side   L = makeSide(g, moderate), R = makeSide(g, moderate);
	const double u = g.unit();
	double       K = u < 0.7 ? g.uniform(0, 1e3) : u < 0.8 ? 0.0 : u < 0.88 ? g.pick({ 1e-300, 1e150, 1e300, kMax }) : u < 0.94 ? -1.0 : kNaN;
	if (std::fabs(K) > 1e100) moderate = false;
	const bool valid = sideValid(L) && sideValid(R) && std::isfinite(K) && K >= 0;
	moderate         = moderate && valid;
	wpbc::Coupling c;
	if (g.chance(0.1)) { // reevaluate before any evaluate: must refuse
		try {
			(void)c.reevaluate(L, R, 1.0, nullptr, nullptr);
			ctx.fail("coupling: reevaluate before evaluate accepted");
		} catch (const std::invalid_argument&) {
			ctx.st.outcomes["coupling: invalid_argument"]++;
		} catch (const std::exception& e) {
			ctx.fail(std::string("coupling: reevaluate before evaluate threw ") + e.what());
		}
		std::vector<double> gl, gr;
		c.weightedGradient(1, 1, gl, gr); // nothing evaluated: empty
		ctx.check(gl.empty() && gr.empty(), "coupling: weightedGradient before evaluate is not empty");
	}
	std::vector<double> fL, fR;
	wpbc::Evaluation    e;
	try {
		e = c.evaluate(L, R, K, &fL, &fR);
		if (!valid) {
			ctx.fail("coupling: invalid input accepted");
			return;
		}
	} catch (const std::invalid_argument&) {
		ctx.st.outcomes["coupling: invalid_argument"]++;
		if (valid) ctx.fail("coupling: valid input refused");
		return;
	} catch (const std::exception& ex) {
		ctx.fail(std::string("coupling: threw a non-invalid_argument: ") + ex.what());
		return;
	}
	ctx.st.outcomes[moderate ? "coupling: evaluated (moderate)" : "coupling: evaluated (extreme)"]++;
	checkForces(L, R, K, e, fL, fR, moderate, ctx, "evaluate");
	// reevaluate with other values at the same heights equals a fresh evaluate of them, bit for bit
	wpbc::Side L2 = L, R2 = R;
	for (auto* s : { &L2, &R2 })
		for (auto& v : s->v)
			v = g.uniform(-1, 1) * (moderate ? 1.0 : g.pick({ 1.0, 1e300 }));
	const bool corrupt = g.chance(0.1);
	if (corrupt) {
		if (g.chance(0.5)) L2.v[g.below(L2.v.size())] = kNaN;
		else
			R2.v.push_back(0.0);
	}
	try {
		std::vector<double> gL, gR, hL, hR;
		const auto          e2 = c.reevaluate(L2, R2, K, &gL, &gR);
		if (corrupt) ctx.fail("coupling: reevaluate accepted invalid values");
		wpbc::Coupling fresh;
		const auto     e3 = fresh.evaluate(L2, R2, K, &hL, &hR);
		const bool     same = (e2.work == e3.work || (std::isnan(e2.work) && std::isnan(e3.work))) && gL.size() == hL.size() && gR.size() == hR.size()
		        && std::equal(gL.begin(), gL.end(), hL.begin(), [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); })
		        && std::equal(gR.begin(), gR.end(), hR.begin(), [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); });
		ctx.check(same, "coupling: reevaluate differs from a fresh evaluate at the same heights");
		checkForces(L2, R2, K, e2, gL, gR, moderate, ctx, "reevaluate");
	} catch (const std::invalid_argument&) {
		if (!corrupt) ctx.fail("coupling: reevaluate refused valid values");
	} catch (const std::exception& ex) {
		ctx.fail(std::string("coupling: reevaluate threw ") + ex.what());
	}
	// weighted gradient: each term's coefficients sum to zero
	{
		std::vector<double> gl, gr;
		const double        wl = g.uniform(-2, 2), wr = g.uniform(-2, 2);
		c.weightedGradient(wl, wr, gl, gr);
		ctx.check(gl.size() == L.y.size() && gr.size() == R.y.size(), "coupling: weightedGradient sizes");
		long double s = 0, a = 0;
		for (double x : gl) {
			s += x;
			a += std::fabs(x);
		}
		for (double x : gr) {
			s += x;
			a += std::fabs(x);
		}
		ctx.check(allFinite(gl) && allFinite(gr), "coupling: weightedGradient not finite"); // weights in [0, 1] for any finite heights
		if (!(std::fabs(s) <= 1e-12L * (a + 4 * (std::fabs(wl) + std::fabs(wr)) * (L.y.size() + R.y.size())))) {
			char buf[160];
			std::snprintf(buf, sizeof buf, "coupling: weightedGradient sums to %.3Lg (sum of |g| %.3Lg, moderate %d)", s, a, int(moderate));
			ctx.fail(buf);
		}
	}
	// stability bound: masses valid or not, dt anything
	{
		std::vector<double> mL(L.y.size()), mR(R.y.size());
		for (auto& m : mL)
			m = g.uniform(0.1, 10);
		for (auto& m : mR)
			m = g.uniform(0.1, 10);
		const int bad = int(g.below(10)); // 0: zero mass, 1: NaN mass, 2: wrong size
		if (bad == 0) mL[g.below(mL.size())] = 0;
		if (bad == 1) mR[g.below(mR.size())] = kNaN;
		if (bad == 2) mR.pop_back();
		const double dt = g.chance(0.9) ? g.uniform(0, 1e-3) : g.pick({ 0.0, 1e300, kMax });
		try {
			const double b = c.stabilityBound(mL, mR, K, dt);
			if (bad <= 2) ctx.fail("coupling: stabilityBound accepted bad masses");
			if (moderate && dt < 1) ctx.check(std::isfinite(b) && b >= 0, "coupling: stabilityBound not finite and >= 0 for moderate input");
			ctx.st.outcomes["coupling: stabilityBound"]++;
		} catch (const std::invalid_argument&) {
			if (bad > 2) ctx.fail("coupling: stabilityBound refused valid masses");
		} catch (const std::exception& ex) {
			ctx.fail(std::string("coupling: stabilityBound threw ") + ex.what());
		}
	}
}

// ---------------------------------------------------------------- driver

constexpr int           kMaxJobs = 16;
std::atomic<long long> gCaseStartMs[kMaxJobs]; // per worker: start of its current set [ms], -1 when idle
std::atomic<long long> gCaseIndex[kMaxJobs];

long long nowMs() { return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch()).count(); }

std::uint64_t caseSeed(std::uint64_t seed, std::size_t k)
{
	Rng g(seed ^ (0xa0761d6478bd642fULL * (std::uint64_t(k) + 1)));
	g.next();
	return g.next();
}

constexpr double kCaseLimit = 2.0; // [s] a set slower than this fails

// Sets tid, tid + jobs, ...: each set's generator depends on (seed, k) only, so results do not depend on jobs.
void worker(int tid, int jobs, std::size_t sets, std::uint64_t seed, long long only, Stats& st, std::size_t& passed)
{
	for (std::size_t k = std::size_t(tid); k < sets; k += std::size_t(jobs)) {
		if (only >= 0 && k != std::size_t(only)) continue;
		CaseCtx ctx{ st, k, seed, "" };
		Rng     g(caseSeed(seed, k));
		gCaseIndex[tid]   = (long long)k;
		gCaseStartMs[tid] = nowMs();
		const auto c0     = Clock::now();
		try {
			fuzzBoundary(g, ctx);
			const std::string fam = ctx.family;
			ctx.family            = fam + "+coupling";
			fuzzCoupling(g, ctx);
			ctx.family = fam;
		} catch (const std::exception& e) {
			ctx.fail(std::string("uncaught exception: ") + e.what());
		} catch (...) {
			ctx.fail("uncaught non-exception");
		}
		const double dt = std::chrono::duration<double>(Clock::now() - c0).count();
		if (dt > st.slowest) {
			st.slowest    = dt;
			st.slowestSet = k;
		}
		if (dt > kCaseLimit) ctx.fail("took " + std::to_string(dt) + " s (limit " + std::to_string(kCaseLimit) + " s)");
		if (ctx.failedHere) ++st.failed;
		else
			++passed;
	}
	gCaseStartMs[tid] = -1;
}

} // namespace

int main(int argc, char** argv)
{
	std::size_t   sets = 100000;
	std::uint64_t seed = 1;
	long long     only = -1;
	bool          verbose = false;
	int           jobs    = int(std::min(2u, std::max(1u, std::thread::hardware_concurrency())));
	for (int i = 1; i < argc; ++i) {
		const std::string a = argv[i];
		if (a == "--sets" && i + 1 < argc) sets = std::size_t(std::strtoull(argv[++i], nullptr, 10));
		else if (a == "--seed" && i + 1 < argc)
			seed = std::strtoull(argv[++i], nullptr, 10);
		else if (a == "--only" && i + 1 < argc)
			only = std::strtoll(argv[++i], nullptr, 10);
		else if (a == "--jobs" && i + 1 < argc)
			jobs = std::max(1, std::min(kMaxJobs, std::atoi(argv[++i])));
		else if (a == "--verbose")
			verbose = true;
		else {
			std::fprintf(stderr, "usage: %s [--sets N] [--seed S] [--only K] [--jobs J] [--verbose]\n", argv[0]);
			return 2;
		}
	}
	if (only >= 0) jobs = 1;
	constexpr long long kHangMs = 30000; // a set this slow is a hang: abort with its replay command
	for (int t = 0; t < kMaxJobs; ++t)
		gCaseStartMs[t] = -1;
	std::atomic<bool> done{ false };
	std::thread       watchdog([&] {
                while (!done) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(200));
                        for (int t = 0; t < jobs; ++t) {
                                const long long t0 = gCaseStartMs[t].load();
                                if (t0 >= 0 && nowMs() - t0 > kHangMs) {
                                        std::printf("FAIL hang: set %lld runs for more than %lld s (replay: --seed %llu --only %lld)\nfuzz: 0 passed, 1 failed\n",
                                                    gCaseIndex[t].load(), kHangMs / 1000, (unsigned long long)seed, gCaseIndex[t].load());
                                        std::fflush(stdout);
                                        std::_Exit(3);
                                }
                        }
                }
        });
	const auto               t0 = Clock::now();
	std::vector<Stats>       st(static_cast<std::size_t>(jobs));
	std::vector<std::size_t> passed(std::size_t(jobs), std::size_t(0));
	std::vector<std::thread> pool;
	for (int t = 0; t < jobs; ++t) {
		st[std::size_t(t)].verbose = verbose;
		pool.emplace_back(worker, t, jobs, sets, seed, only, std::ref(st[std::size_t(t)]), std::ref(passed[std::size_t(t)]));
	}
	for (auto& th : pool)
		th.join();
	done = true;
	watchdog.join();
	Stats       all;
	std::size_t pass = 0;
	for (int t = 0; t < jobs; ++t) {
		const Stats& s = st[std::size_t(t)];
		all.failed += s.failed;
		pass += passed[std::size_t(t)];
		for (const auto& kv : s.outcomes)
			all.outcomes[kv.first] += kv.second;
		for (const auto& kv : s.families)
			all.families[kv.first] += kv.second;
		if (s.slowest > all.slowest) {
			all.slowest    = s.slowest;
			all.slowestSet = s.slowestSet;
		}
	}
	const double total = std::chrono::duration<double>(Clock::now() - t0).count();
	std::printf("families:");
	for (const auto& kv : all.families)
		std::printf(" %s=%zu", kv.first.c_str(), kv.second);
	std::printf("\noutcomes:\n");
	for (const auto& kv : all.outcomes)
		std::printf("  %-48s %zu\n", kv.first.c_str(), kv.second);
	std::printf("seed %llu, %zu sets in %.1f s on %d thread(s); slowest set %zu took %.3f s\n", (unsigned long long)seed, pass + all.failed, total, jobs,
	            all.slowestSet, all.slowest);
	std::printf("fuzz: %zu passed, %zu failed\n", pass, all.failed);
	return all.failed ? 1 : 0;
}
