#include "boundary.hpp"
#include "num_format.hpp"
#include "contour.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace bnd {

namespace {

	// Threads for a loop over n items: OpenMP's (YADE's -j) from kParallelFrom items up, else 1. The loops that use
	// it split their range into one contiguous block per thread and join the blocks' results in order, so the
	// result is the serial one, whatever the thread count.
	constexpr std::size_t kParallelFrom = 1000;
	int                   loopThreads(std::size_t n)
	{
#ifdef _OPENMP
		return n >= kParallelFrom && !omp_in_parallel() ? std::max(1, omp_get_max_threads()) : 1;
#else
		(void)n;
		return 1;
#endif
	}

	// body(t, from, to) for block t of [0, n) in nth blocks, in parallel; the first exception (in block order) is rethrown
	template <class F> void inBlocks(std::int64_t n, int nth, F body)
	{
		std::vector<std::exception_ptr> err(static_cast<size_t>(nth));
#ifdef _OPENMP
#pragma omp parallel for num_threads(nth) schedule(static, 1) if (nth > 1)
#endif
		for (int t = 0; t < nth; ++t) {
			try {
				body(t, n * t / nth, n * (t + 1) / nth);
			} catch (...) {
				err[size_t(t)] = std::current_exception();
			}
		}
		for (const auto& e : err)
			if (e) std::rethrow_exception(e);
	}

	constexpr double kPi = 3.14159265358979323846;

	// Uniform grid over the disks' centres, particles sorted by cell (counting sort).
	// Cell size is at least `minCell` in both directions; the cell count is capped near 4N so that
	// extreme coordinates or tolerances cannot allocate without bound.
	struct Grid {
		double                    x0 = 0, y0 = 0, hx = 1, hy = 1;
		std::int64_t              nx = 1, ny = 1;
		std::vector<std::int64_t> cellStart; // size nx*ny+1
		std::vector<std::int32_t> items;     // particle indices grouped by cell

		std::int64_t col(double x) const { return clampIndex((x - x0) / hx, nx); }
		std::int64_t row(double y) const { return clampIndex((y - y0) / hy, ny); }
		static std::int64_t clampIndex(double q, std::int64_t n)
		{
			if (!(q > 0)) return 0; // also catches NaN from inf/inf
			if (q >= double(n - 1)) return n - 1;
			return std::int64_t(q);
		}
	};

	Grid makeGrid(const Disks& d, double minCell)
	{
		Grid         g;
		const size_t n = d.size();
		double       xmin = d.x[0], xmax = d.x[0], ymin = d.y[0], ymax = d.y[0];
		for (size_t i = 1; i < n; ++i) {
			xmin = std::min(xmin, d.x[i]);
			xmax = std::max(xmax, d.x[i]);
			ymin = std::min(ymin, d.y[i]);
			ymax = std::max(ymax, d.y[i]);
		}
		const double w = xmax - xmin, h = ymax - ymin; // may overflow to inf for extreme coordinates
		const double cap = std::sqrt(4.0 * double(n) + 16.0);
		g.x0 = xmin;
		g.y0 = ymin;
		g.hx = std::max({ minCell, w / cap, std::numeric_limits<double>::min() });
		g.hy = std::max({ minCell, h / cap, std::numeric_limits<double>::min() });
		const double qx = w / g.hx, qy = h / g.hy;
		g.nx = std::isfinite(qx) ? std::int64_t(std::min(qx, cap)) + 1 : 1;
		g.ny = std::isfinite(qy) ? std::int64_t(std::min(qy, cap)) + 1 : 1;
		if (!std::isfinite(g.hx)) g.nx = 1;
		if (!std::isfinite(g.hy)) g.ny = 1;
		std::vector<std::int64_t> cellOf(n);
		g.cellStart.assign(size_t(g.nx * g.ny + 1), 0);
		for (size_t i = 0; i < n; ++i) {
			cellOf[i] = g.row(d.y[i]) * g.nx + g.col(d.x[i]);
			++g.cellStart[size_t(cellOf[i] + 1)];
		}
		std::partial_sum(g.cellStart.begin(), g.cellStart.end(), g.cellStart.begin());
		g.items.resize(n);
		std::vector<std::int64_t> fill(g.cellStart.begin(), g.cellStart.end() - 1);
		for (size_t i = 0; i < n; ++i)
			g.items[size_t(fill[size_t(cellOf[i])]++)] = std::int32_t(i);
		return g;
	}

	// |(dx,dy)| < reach, i.e. gap < tolerance with reach = r_i + r_j + tolerance. Squared distances avoid
	// hypot (most of the graph's cost); hypot only where squaring could overflow, or underflow: below
	// reach ~1e-154 both squares flush to 0 and overlapping disks would not be neighbours.
	inline bool closerThan(double dx, double dy, double reach)
	{
		if (!(reach > 0)) return false;
		if (reach > 1e-150 && reach < 1e150 && std::fabs(dx) < 1e150 && std::fabs(dy) < 1e150) return dx * dx + dy * dy < reach * reach;
		return std::hypot(dx, dy) < reach;
	}

	double maxRadius(const Disks& d)
	{
		double r = 0;
		for (double ri : d.r)
			r = std::max(r, ri);
		return r;
	}

	// Orientation of c relative to the directed line a->b (> 0: left).
	double orient(double ax, double ay, double bx, double by, double cx, double cy) { return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax); }

	struct Candidate {
		std::int32_t index = -1;
		std::int64_t edge = -1; // position in g.adj of the directed edge cur->index
	};

	// Picks the next particle after `cur`, arriving along direction (dx,dy), coming from `prev` (-1 at
	// the start). The previous particle is a candidate only when it is the only one: then the walk turns
	// back along a dangling chain. Candidates at the very position of `cur` carry no direction and are skipped;
	// a copy of `prev` (same position) is the way back as well, else mostRight takes it as a 180-degree turn.
	Candidate choose(const Disks& d, const NeighbourGraph& g, std::int32_t prev, std::int32_t cur, double dx, double dy, Method m)
	{
		Candidate    best, back;
		double       bestScore = -std::numeric_limits<double>::infinity(), bestLen = 0;
		const double inLen = std::hypot(dx, dy);
		for (std::int64_t e = g.start[size_t(cur)]; e < g.start[size_t(cur) + 1]; ++e) {
			const std::int32_t j = g.adj[size_t(e)];
			const double       rx = d.x[size_t(j)] - d.x[size_t(cur)], ry = d.y[size_t(j)] - d.y[size_t(cur)];
			const double       len = std::hypot(rx, ry);
			if (!(len > 0)) continue;
			if (j == prev || (prev >= 0 && d.x[size_t(j)] == d.x[size_t(prev)] && d.y[size_t(j)] == d.y[size_t(prev)])) {
				if (j == prev || back.index < 0) back = { j, e };
				continue;
			}
			const double dot = dx * rx + dy * ry, cross = dx * ry - dy * rx;
			double       score;
			if (m == Method::mostRight) {
				// eq. (1): cosine of the angle between r1 and r2; eq. (2): fold left turns below all right turns,
				// so that the maximum is the most clockwise continuation.
				const double c = dot / (inLen * len);
				score          = (cross > 0) ? c - 2 : -c;
			} else {
				// eq. (3)-(5) with atan2: the turn angle from the straight continuation, minimised in absolute
				// value; on a tie the right (clockwise) turn wins, which keeps the walk on the outside.
				const double turn = std::atan2(cross, dot);
				score             = -std::fabs(turn) - (turn > 0 ? 1e-12 : 0);
			}
			const bool better = score > bestScore || (score == bestScore && (len < bestLen || (len == bestLen && j < best.index)));
			if (better) {
				best      = { j, e };
				bestScore = score;
				bestLen   = len;
			}
		}
		return best.index >= 0 ? best : back;
	}

	// Does any pair of contour segments cross properly (interiors intersect at a single point)?
	// Segments are binned in the grid cells their bounding boxes touch; only pairs sharing a cell are tested.
	bool contourCrossesItself(const Disks& d, const std::vector<std::int32_t>& c, double cell)
	{
		const size_t nseg = c.size();
		if (nseg < 4) return false;
		Disks pts;
		for (auto i : c) {
			pts.x.push_back(d.x[size_t(i)]);
			pts.y.push_back(d.y[size_t(i)]);
		}
		pts.r.assign(nseg, 0);
		Grid grid = makeGrid(pts, cell);
		std::vector<std::pair<std::int64_t, std::int32_t>> binned;
		binned.reserve(nseg * 4);
		for (size_t s = 0; s < nseg; ++s) {
			const size_t       t  = (s + 1) % nseg;
			const std::int64_t c0 = std::min(grid.col(pts.x[s]), grid.col(pts.x[t])), c1 = std::max(grid.col(pts.x[s]), grid.col(pts.x[t]));
			const std::int64_t r0 = std::min(grid.row(pts.y[s]), grid.row(pts.y[t])), r1 = std::max(grid.row(pts.y[s]), grid.row(pts.y[t]));
			for (std::int64_t rr = r0; rr <= r1; ++rr)
				for (std::int64_t cc = c0; cc <= c1; ++cc)
					binned.emplace_back(rr * grid.nx + cc, std::int32_t(s));
		}
		std::sort(binned.begin(), binned.end());
		for (size_t a = 0; a < binned.size();) {
			size_t b = a;
			while (b < binned.size() && binned[b].first == binned[a].first)
				++b;
			for (size_t i = a; i < b; ++i)
				for (size_t j = i + 1; j < b; ++j) {
					const size_t s = size_t(binned[i].second), t = size_t(binned[j].second);
					const size_t s1 = (s + 1) % nseg, t1 = (t + 1) % nseg;
					// segments that share a particle cannot cross properly
					if (c[s] == c[t] || c[s] == c[t1] || c[s1] == c[t] || c[s1] == c[t1]) continue;
					const double o1 = orient(pts.x[s], pts.y[s], pts.x[s1], pts.y[s1], pts.x[t], pts.y[t]);
					const double o2 = orient(pts.x[s], pts.y[s], pts.x[s1], pts.y[s1], pts.x[t1], pts.y[t1]);
					const double o3 = orient(pts.x[t], pts.y[t], pts.x[t1], pts.y[t1], pts.x[s], pts.y[s]);
					const double o4 = orient(pts.x[t], pts.y[t], pts.x[t1], pts.y[t1], pts.x[s1], pts.y[s1]);
					if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
				}
			a = b;
		}
		return false;
	}

	// Particles of the group whose centre has winding number 0 with respect to the contour (a centre on
	// a contour segment counts as inside). Contour segments are binned by grid row, so the cost is O(N).
	std::vector<std::int32_t>
	outsideParticles(const Disks& d, const std::vector<std::int32_t>& c, const std::vector<char>& inGroup, const std::vector<char>& onContour, double cell)
	{
		std::vector<std::int32_t> out;
		const size_t              nseg = c.size();
		if (nseg < 3) { // a point or a there-and-back chain encloses nothing: every other group particle is outside
			for (size_t i = 0; i < d.size(); ++i)
				if (inGroup[i] && !onContour[i]) out.push_back(std::int32_t(i));
			return out;
		}
		Grid                                               grid = makeGrid(d, cell);
		std::vector<std::pair<std::int64_t, std::int32_t>> byRow;
		for (size_t s = 0; s < nseg; ++s) {
			const size_t       t  = (s + 1) % nseg;
			const std::int64_t r0 = std::min(grid.row(d.y[size_t(c[s])]), grid.row(d.y[size_t(c[t])]));
			const std::int64_t r1 = std::max(grid.row(d.y[size_t(c[s])]), grid.row(d.y[size_t(c[t])]));
			for (std::int64_t rr = r0; rr <= r1; ++rr)
				byRow.emplace_back(rr, std::int32_t(s));
		}
		std::sort(byRow.begin(), byRow.end());
		std::vector<std::int64_t> rowStart(size_t(grid.ny + 1), 0);
		for (auto& p : byRow)
			++rowStart[size_t(p.first + 1)];
		std::partial_sum(rowStart.begin(), rowStart.end(), rowStart.begin());
		// the particles in blocks, one per thread, joined in order: the serial list
		const int                              nth = loopThreads(d.size());
		std::vector<std::vector<std::int32_t>> parts(static_cast<size_t>(nth));
		inBlocks(std::int64_t(d.size()), nth, [&](int th, std::int64_t from, std::int64_t to) {
			for (size_t i = size_t(from); i < size_t(to); ++i) {
				if (!inGroup[i] || onContour[i]) continue;
				const double       px = d.x[i], py = d.y[i];
				const std::int64_t rr = grid.row(py);
				int                winding = 0;
				bool               onEdge  = false;
				for (std::int64_t k = rowStart[size_t(rr)]; k < rowStart[size_t(rr + 1)] && !onEdge; ++k) {
					const size_t s = size_t(byRow[size_t(k)].second), t = (s + 1) % nseg;
					const double ax = d.x[size_t(c[s])], ay = d.y[size_t(c[s])], bx = d.x[size_t(c[t])], by = d.y[size_t(c[t])];
					const double o = orient(ax, ay, bx, by, px, py);
					if (o == 0 && px >= std::min(ax, bx) && px <= std::max(ax, bx) && py >= std::min(ay, by) && py <= std::max(ay, by)) onEdge = true;
					else if (ay <= py && by > py && o > 0) ++winding;
					else if (by <= py && ay > py && o < 0) --winding;
				}
				if (!onEdge && winding == 0) parts[size_t(th)].push_back(std::int32_t(i));
			}
		});
		for (const auto& part : parts)
			out.insert(out.end(), part.begin(), part.end());
		return out;
	}

} // namespace

const char* methodName(Method m) { return m == Method::mostRight ? "mostRight" : "smallestDeviation"; }

std::vector<std::string> methodNames() { return { "mostRight", "smallestDeviation" }; }

Method parseMethod(const std::string& s)
{
	if (s == "mostRight") return Method::mostRight;
	if (s == "smallestDeviation") return Method::smallestDeviation;
	throw std::invalid_argument("unknown boundary method '" + s + "' (allowed: 'mostRight', 'smallestDeviation')");
}

const char* failureName(Failure f)
{
	switch (f) {
		case Failure::none: return "ok";
		case Failure::deadEnd: return "deadEnd";
		case Failure::stepBound: return "stepBound";
		case Failure::cycleMissesStart: return "cycleMissesStart";
		case Failure::selfCrossing: return "selfCrossing";
		case Failure::particlesOutside: return "particlesOutside";
		case Failure::clockwise: return "clockwise";
	}
	return "?";
}

std::vector<std::string> failureNames()
{
	std::vector<std::string> v;
	for (int k = 0; k < kFailureKinds; ++k)
		v.emplace_back(failureName(Failure(k)));
	return v;
}

void validate(const Disks& d, double neighbourTolerance)
{
	if (d.y.size() != d.x.size() || d.r.size() != d.x.size()) throw std::invalid_argument("x, y and r must have the same length");
	if (!std::isfinite(neighbourTolerance) || neighbourTolerance < 0)
		throw std::invalid_argument("neighbourTolerance must be finite and >= 0, got " + numfmt::g(neighbourTolerance));
	for (size_t i = 0; i < d.size(); ++i) {
		if (!std::isfinite(d.x[i]) || !std::isfinite(d.y[i]) || !std::isfinite(d.r[i]))
			throw BadParticle(i, "has a non-finite position or radius");
		if (d.r[i] < 0) throw BadParticle(i, "has a negative radius");
	}
	if (d.size() > size_t(std::numeric_limits<std::int32_t>::max())) throw std::invalid_argument("too many particles");
}

NeighbourGraph buildNeighbourGraph(const Disks& d, double tol, std::size_t maxPairs)
{
	NeighbourGraph g;
	const size_t   n = d.size();
	g.start.assign(n + 1, 0);
	if (n == 0) return g;
	const Grid grid = makeGrid(d, 2 * maxRadius(d) + tol);
	// coordinates copied in cell order: the inner loops read contiguous memory
	std::vector<double> xs(n), ys(n), rs(n);
	for (size_t k = 0; k < n; ++k) {
		const size_t i = size_t(grid.items[k]);
		xs[k]          = d.x[i];
		ys[k]          = d.y[i];
		rs[k]          = d.r[i];
	}
	using Pairs  = std::vector<std::pair<std::int32_t, std::int32_t>>;
	auto tooMany = [&]() {
		return TooManyPairs(
		        "more than " + std::to_string(maxPairs) + " neighbour pairs among " + std::to_string(n) + " particles at neighbourTolerance "
		        + numfmt::g(tol) + " m: the tolerance is far too large for these particles (given in radii instead of metres?)");
	};
	auto scan = [&](Pairs& pairs, std::int64_t a, std::int64_t from, std::int64_t to) {
		const double xa = xs[size_t(a)], ya = ys[size_t(a)], reach = rs[size_t(a)] + tol;
		for (std::int64_t b = from; b < to; ++b) {
			const double dx = xa - xs[size_t(b)], dy = ya - ys[size_t(b)];
			// where the difference or its length could exceed DBL_MAX: compare at quarter scale (exact), not with an infinite distance
			const bool near = (std::fabs(dx) < 1e300 && std::fabs(dy) < 1e300)
			        ? closerThan(dx, dy, reach + rs[size_t(b)])
			        : closerThan(xa / 4 - xs[size_t(b)] / 4, ya / 4 - ys[size_t(b)] / 4, rs[size_t(a)] / 4 + tol / 4 + rs[size_t(b)] / 4);
			if (near) pairs.emplace_back(grid.items[size_t(a)], grid.items[size_t(b)]);
		}
		// a far too large tolerance stops before the list grows without bound
		if (maxPairs > 0 && pairs.size() > maxPairs) throw tooMany();
	};
	// half stencil: each pair of cells is visited once (same cell, then east, north-west, north, north-east);
	// the rows in blocks, one per thread, whose pairs are joined in row order: the serial list
	static const int stencil[4][2] = { { 1, 0 }, { -1, 1 }, { 0, 1 }, { 1, 1 } };
	const int        nth = loopThreads(n);
	std::vector<Pairs> parts(static_cast<size_t>(nth));
	inBlocks(grid.ny, nth, [&](int t, std::int64_t row0, std::int64_t row1) {
		Pairs& pairs = parts[size_t(t)];
		pairs.reserve(size_t(4 * n / size_t(nth)));
		for (std::int64_t rr = row0; rr < row1; ++rr)
			for (std::int64_t cc = 0; cc < grid.nx; ++cc) {
				const std::int64_t cell = rr * grid.nx + cc, s0 = grid.cellStart[size_t(cell)], s1 = grid.cellStart[size_t(cell + 1)];
				if (s0 == s1) continue;
				for (std::int64_t a = s0; a < s1; ++a)
					scan(pairs, a, a + 1, s1);
				for (const auto& st : stencil) {
					const std::int64_t c2 = cc + st[0], r2 = rr + st[1];
					if (c2 < 0 || c2 >= grid.nx || r2 >= grid.ny) continue;
					const std::int64_t other = r2 * grid.nx + c2;
					for (std::int64_t a = s0; a < s1; ++a)
						scan(pairs, a, grid.cellStart[size_t(other)], grid.cellStart[size_t(other + 1)]);
				}
			}
	});
	Pairs pairs = std::move(parts[0]);
	for (size_t t = 1; t < parts.size(); ++t)
		pairs.insert(pairs.end(), parts[t].begin(), parts[t].end());
	if (maxPairs > 0 && pairs.size() > maxPairs) throw tooMany();
	for (auto& p : pairs) {
		++g.start[size_t(p.first) + 1];
		++g.start[size_t(p.second) + 1];
	}
	std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
	g.adj.resize(pairs.size() * 2);
	std::vector<std::int64_t> fill(g.start.begin(), g.start.end() - 1);
	for (auto& p : pairs) {
		g.adj[size_t(fill[size_t(p.first)]++)]  = p.second;
		g.adj[size_t(fill[size_t(p.second)]++)] = p.first;
	}
	for (size_t i = 0; i < n; ++i)
		std::sort(g.adj.begin() + g.start[i], g.adj.begin() + g.start[i + 1]);
	return g;
}

WalkResult walk(const Disks& d, const NeighbourGraph& g, std::int32_t start, const std::vector<char>& inGroup, Method m)
{
	WalkResult res;
	res.method = m;
	res.contour.push_back(start);
	if (g.degree(size_t(start)) == 0) {
		size_t groupSize = size_t(std::count(inGroup.begin(), inGroup.end(), char(1)));
		if (d.size() > 1 || groupSize > 1) res.failure = Failure::deadEnd;
		return res;
	}
	std::vector<char> usedEdge(g.adj.size(), 0);
	const size_t      bound = kStepBoundFactor * g.edgeCount() + 4;
	std::int32_t      prev = -1, cur = start;
	// First step, the same for both methods: as if arriving heading east from a virtual predecessor on the
	// exterior side (due west), take the most-right candidate, i.e. the first neighbour met sweeping
	// counter-clockwise from due west. This is the first counter-clockwise edge from the left-most particle.
	double       dx = 1, dy = 0;
	std::int64_t startEdge = -1;
	for (;;) {
		if (++res.steps > bound) {
			res.failure = Failure::stepBound;
			return res;
		}
		const Candidate next = choose(d, g, prev, cur, dx, dy, startEdge < 0 ? Method::mostRight : m);
		if (next.index < 0) {
			res.failure = Failure::deadEnd;
			return res;
		}
		if (startEdge < 0) startEdge = next.edge;
		else if (next.edge == startEdge) break; // back on the first edge: the contour is closed
		if (usedEdge[size_t(next.edge)]) {
			res.failure = Failure::cycleMissesStart;
			return res;
		}
		usedEdge[size_t(next.edge)] = 1;
		dx                          = d.x[size_t(next.index)] - d.x[size_t(cur)];
		dy                          = d.y[size_t(next.index)] - d.y[size_t(cur)];
		prev                        = cur;
		cur                         = next.index;
		res.contour.push_back(cur);
	}
	res.contour.pop_back(); // the walk pushed `start` again just before taking the start edge
	// --- checks on the closed contour
	const size_t nc = res.contour.size();
	for (size_t s = 0; s < nc; ++s) {
		const size_t a = size_t(res.contour[s]), b = size_t(res.contour[(s + 1) % nc]);
		res.signedArea += 0.5 * (d.x[a] * d.y[b] - d.x[b] * d.y[a]);
	}
	const double cell = 2 * maxRadius(d) + 1e-300;
	if (contourCrossesItself(d, res.contour, cell)) {
		res.failure = Failure::selfCrossing;
		return res;
	}
	std::vector<char> onContour(d.size(), 0);
	for (auto i : res.contour)
		onContour[size_t(i)] = 1;
	res.excluded = outsideParticles(d, res.contour, inGroup, onContour, cell);
	if (!res.excluded.empty()) {
		if (m == Method::mostRight) res.failure = Failure::particlesOutside;
		else {
			// the straight walk may leave particles outside by design, but only a layer touching the contour:
			// an excluded particle with no contour particle among its neighbours means the walk cut through the bulk
			for (auto i : res.excluded) {
				bool touches = false;
				for (std::int64_t e = g.start[size_t(i)]; e < g.start[size_t(i) + 1] && !touches; ++e)
					touches = onContour[size_t(g.adj[size_t(e)])];
				if (!touches) {
					res.failure = Failure::particlesOutside;
					break;
				}
			}
		}
	}
	// A start whose x - r is smallest need not have the smallest centre x; with long edges the first step
	// can then leave the exterior on the left and the walk closes clockwise. Never report that as ok.
	if (res.failure == Failure::none && res.signedArea < 0) res.failure = Failure::clockwise;
	return res;
}

Segments splitSegments(const Disks& d, const std::vector<std::int32_t>& c)
{
	Segments     seg;
	const size_t n = c.size();
	if (n == 0) return seg;
	double xmin = d.x[size_t(c[0])], xmax = xmin, ymin = d.y[size_t(c[0])], ymax = ymin;
	for (auto i : c) {
		xmin = std::min(xmin, d.x[size_t(i)]);
		xmax = std::max(xmax, d.x[size_t(i)]);
		ymin = std::min(ymin, d.y[size_t(i)]);
		ymax = std::max(ymax, d.y[size_t(i)]);
	}
	const double w = (xmax > xmin) ? xmax - xmin : 1, h = (ymax > ymin) ? ymax - ymin : 1;
	auto         u = [&](size_t pos) { return (d.x[size_t(c[pos % n])] - xmin) / w; };
	auto         v = [&](size_t pos) { return (d.y[size_t(c[pos % n])] - ymin) / h; };
	// argmax of f over positions [from, to]; first occurrence wins
	auto argmax = [&](size_t from, size_t to, auto f) {
		size_t best = from;
		for (size_t p = from + 1; p <= to; ++p)
			if (f(p) > f(best)) best = p;
		return best;
	};
	const size_t bl = argmax(0, n - 1, [&](size_t p) { return -(u(p) + v(p)); });
	const size_t br = argmax(bl, n - 1, [&](size_t p) { return u(p) - v(p); });
	const size_t tr = argmax(br, n - 1, [&](size_t p) { return u(p) + v(p); });
	const size_t tl = argmax(tr, n, [&](size_t p) { return v(p) - u(p); }); // position n is the start again
	std::vector<char> taken(d.size(), 0);
	auto              collect = [&](std::vector<std::int32_t>& out, size_t from, size_t to) { // positions [from, to)
                for (size_t p = from; p < to; ++p) {
                        const std::int32_t i = c[p % n];
                        if (!taken[size_t(i)]) {
                                taken[size_t(i)] = 1;
                                out.push_back(i);
                        }
                }
	};
	collect(seg.bottom, bl, br + 1);
	collect(seg.top, tr, tl + 1);
	collect(seg.right, br + 1, tr);
	collect(seg.left, tl + 1, n + bl);
	// per position, in the same priority (a position in two ranges, the start at a corner, goes to the first)
	seg.code.assign(n, kNoSegment);
	auto mark = [&](std::int8_t s, size_t from, size_t to) {
		for (size_t p = from; p < to; ++p)
			if (seg.code[p % n] == kNoSegment) seg.code[p % n] = s;
	};
	mark(kBottom, bl, br + 1);
	mark(kTop, tr, tl + 1);
	mark(kRight, br + 1, tr);
	mark(kLeft, tl + 1, n + bl);
	return seg;
}

Result identify(const Disks& d, const Options& opt)
{
	validate(d, opt.neighbourTolerance);
	Result res;
	res.usedMethod = opt.method;
	const size_t n = d.size();
	if (n == 0) return res;
	const NeighbourGraph g = buildNeighbourGraph(d, opt.neighbourTolerance, opt.maxNeighbourPairs);
	res.neighbourPairs     = g.edgeCount();
	// connected groups (iterative flood fill)
	std::vector<std::int32_t> group(n, -1), stack;
	std::vector<size_t>       groupSize;
	for (size_t s = 0; s < n; ++s) {
		if (group[s] >= 0) continue;
		const std::int32_t gid = std::int32_t(groupSize.size());
		groupSize.push_back(0);
		group[s] = gid;
		stack.assign(1, std::int32_t(s));
		while (!stack.empty()) {
			const std::int32_t i = stack.back();
			stack.pop_back();
			++groupSize.back();
			for (std::int64_t e = g.start[size_t(i)]; e < g.start[size_t(i) + 1]; ++e) {
				const std::int32_t j = g.adj[size_t(e)];
				if (group[size_t(j)] < 0) {
					group[size_t(j)] = gid;
					stack.push_back(j);
				}
			}
		}
	}
	// left-most particle (smallest x - r; ties: smaller y, then smaller index) of the largest group;
	// among equally large groups the one holding the left-most such particle
	auto leftOf = [&](size_t a, size_t b) {
		const double la = d.x[a] - d.r[a], lb = d.x[b] - d.r[b];
		return la < lb || (la == lb && (d.y[a] < d.y[b] || (d.y[a] == d.y[b] && a < b)));
	};
	const size_t biggest = *std::max_element(groupSize.begin(), groupSize.end());
	size_t       start   = n;
	for (size_t i = 0; i < n; ++i)
		if (groupSize[size_t(group[i])] == biggest && (start == n || leftOf(i, start))) start = i;
	std::vector<char> inGroup(n, 0);
	for (size_t i = 0; i < n; ++i) {
		inGroup[i] = group[i] == group[start];
		if (!inGroup[i]) res.detached.push_back(std::int32_t(i));
	}
	res.start = std::int32_t(start);

	// The walk multiplies coordinate differences (turns, orientations, the area): far from unit scale these
	// underflow to 0 (below ~1e-154) or overflow (above ~1e154), and a clockwise contour of tiny disks would
	// pass as ok. Scaling by a power of two is exact and changes no decision otherwise, so extreme assemblies
	// are walked at unit scale; the neighbour graph and the start above use the input as given.
	double span = 0;
	for (size_t i = 0; i < n; ++i)
		span = std::max({ span, std::fabs(d.x[i]), std::fabs(d.y[i]) });
	Disks        unit;
	const Disks* geo = &d;
	if (span > 0 && std::abs(std::ilogb(span)) > 200) {
		const int e = -std::ilogb(span);
		for (size_t i = 0; i < n; ++i) {
			unit.x.push_back(std::ldexp(d.x[i], e));
			unit.y.push_back(std::ldexp(d.y[i], e));
			unit.r.push_back(std::ldexp(d.r[i], e));
		}
		geo = &unit;
	}

	WalkResult w       = walk(*geo, g, std::int32_t(start), inGroup, opt.method);
	res.primaryFailure = w.failure;
	if (w.failure != Failure::none && opt.useFallback && opt.fallback != opt.method) {
		w                = walk(*geo, g, std::int32_t(start), inGroup, opt.fallback);
		res.fallbackUsed = true;
	}
	res.failure    = w.failure;
	res.usedMethod = w.method;
	res.contour    = std::move(w.contour);
	res.excluded   = std::move(w.excluded);
	if (res.failure == Failure::none) res.segments = splitSegments(*geo, res.contour);
	return res;
}

std::size_t relocateExcluded(Disks& d, const std::vector<std::int32_t>& excluded, const std::vector<std::int32_t>& contour)
{
	if (contour.empty()) return 0;
	std::size_t moved = 0;
	for (auto e : excluded) {
		const size_t ie = size_t(e);
		// nearest contour particle
		size_t ic = size_t(contour[0]);
		double best = std::numeric_limits<double>::infinity();
		for (auto c : contour) {
			const double dist = std::hypot(d.x[size_t(c)] - d.x[ie], d.y[size_t(c)] - d.y[ie]);
			if (size_t(c) != ie && dist < best) {
				best = dist;
				ic   = size_t(c);
			}
		}
		if (ic == ie) continue;
		const double Dx = d.x[ic] - d.x[ie], Dy = d.y[ic] - d.y[ie], a = Dx * Dx + Dy * Dy;
		// near the ends of the double range the difference overflows: a step along it would put the particle at inf
		if (!std::isfinite(Dx) || !std::isfinite(Dy)) continue;
		if (!(a > 0)) continue;
		// first contact along p(t) = p_e + t D with any other disk, t in [0, 1]
		double tStop = 1;
		for (size_t j = 0; j < d.size() && tStop > 0; ++j) {
			if (j == ie) continue;
			const double ox = d.x[ie] - d.x[j], oy = d.y[ie] - d.y[j], R = d.r[ie] + d.r[j];
			const double b = 2 * (Dx * ox + Dy * oy), c = ox * ox + oy * oy - R * R;
			if (c <= 0) { // already touching or overlapping: moving closer is not allowed
				if (b < 0) tStop = 0;
				continue;
			}
			const double disc = b * b - 4 * a * c;
			if (disc < 0) continue;
			const double t1 = (-b - std::sqrt(disc)) / (2 * a);
			if (t1 >= 0) tStop = std::min(tStop, t1);
		}
		// the analytic stop can graze a disk within rounding: confirm every gap on the rounded new position,
		// halving the step until none that was >= 0 before turns negative
		double       t  = tStop * (1 - 1e-9);
		const double x0 = d.x[ie], y0 = d.y[ie];
		bool         ok = false;
		for (int k = 0; k < 30 && t > 0 && !ok; ++k) {
			const double nx = x0 + t * Dx, ny = y0 + t * Dy;
			ok              = true;
			for (size_t j = 0; j < d.size() && ok; ++j) {
				if (j == ie) continue;
				const double R = d.r[ie] + d.r[j];
				ok             = !(std::hypot(nx - d.x[j], ny - d.y[j]) < R) || std::hypot(x0 - d.x[j], y0 - d.y[j]) < R;
			}
			if (!ok) t *= 0.5;
		}
		if (ok && t > 0) {
			d.x[ie] = x0 + t * Dx;
			d.y[ie] = y0 + t * Dy;
			++moved;
		}
	}
	return moved;
}

void drivenSides(const std::vector<std::int32_t>& contour, const std::vector<char>& marks, std::vector<std::int32_t>& left,
                 std::vector<std::int32_t>& right, std::vector<std::int8_t>* code)
{
	left.clear();
	right.clear();
	if (marks.size() != contour.size()) throw std::invalid_argument("drivenSides: one mark per contour entry needed");
	const std::size_t n     = contour.size();
	if (code) {
		code->assign(n, kNoSegment);
		for (std::size_t k = 0; k < n; ++k)
			(*code)[k] = marks[k] == 'T' ? kTop : marks[k] == 'B' ? kBottom : kNoSegment;
	}
	std::vector<std::size_t> runPos; // positions of the current run
	auto              isRun = [&](std::size_t k) { return marks[k] == 'T' || marks[k] == 'B'; };
	std::size_t       first = 0;
	while (first < n && !isRun(first))
		++first;
	const bool hasT = std::find(marks.begin(), marks.end(), 'T') != marks.end();
	const bool hasB = std::find(marks.begin(), marks.end(), 'B') != marks.end();
	if (!hasT || !hasB) return;
	std::vector<std::int32_t> run;
	char                      prev = marks[first];
	auto addUnique = [](std::vector<std::int32_t>& to, const std::vector<std::int32_t>& from) {
		for (std::int32_t i : from)
			if (std::find(to.begin(), to.end(), i) == to.end()) to.push_back(i);
	};
	for (std::size_t step = 1; step <= n; ++step) {
		const std::size_t k = (first + step) % n;
		if (!isRun(k)) {
			run.push_back(contour[k]);
			runPos.push_back(k);
			continue;
		}
		const std::int8_t side = (prev == 'T' && marks[k] == 'B') ? kLeft : (prev == 'B' && marks[k] == 'T') ? kRight : kNoSegment;
		if (side == kLeft) addUnique(left, run);
		else if (side == kRight)
			addUnique(right, run);
		if (code && side != kNoSegment)
			for (std::size_t p : runPos)
				(*code)[p] = side;
		run.clear();
		runPos.clear();
		prev = marks[k];
	}
}

} // namespace bnd
