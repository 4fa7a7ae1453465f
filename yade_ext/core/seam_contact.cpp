#include "seam_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "num_format.hpp"

namespace wpbc {

namespace {
	// the message for a disk that checkDisk refused (out of line: the check itself runs for every disk and step)
	[[noreturn]] __attribute__((noinline, cold)) void badDisk(const SeamDisk& d, const char* side)
	{
		const bool finite = std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.vx) && std::isfinite(d.vy) && std::isfinite(d.w);
		if (!finite) throw std::invalid_argument(std::string(side) + " layer: disk " + std::to_string(d.id) + " has a non-finite position or velocity");
		if (!(d.r > 0) || !std::isfinite(d.r))
			throw std::invalid_argument(std::string(side) + " layer: disk " + std::to_string(d.id) + " has radius " + numfmt::g(d.r) + " (> 0 needed)");
		throw std::invalid_argument(
		        std::string(side) + " layer: disk " + std::to_string(d.id)
		        + " needs a material with young > 0, poisson > 0 (the tangential stiffness ratio) and frictionAngle >= 0");
	}

	inline void checkDisk(const SeamDisk& d, const char* side)
	{
		// x - x is 0 for a finite x and NaN otherwise: one test for the five state values
		const double z  = (d.x - d.x) + (d.y - d.y) + (d.vx - d.vx) + (d.vy - d.vy) + (d.w - d.w);
		const bool   ok = z == 0 && d.r > 0 && d.r - d.r == 0 && d.young > 0 && d.young - d.young == 0 && d.poisson > 0
		        && d.poisson - d.poisson == 0 && d.frictionAngle >= 0;
		if (!ok) badDisk(d, side);
	}
} // namespace

void seamPairStiffness(const SeamDisk& a, const SeamDisk& b, double& kn, double& ks, double& tanPhi)
{
	// the harmonic means of YADE's Ip2_FrictMat_FrictMat_FrictPhys, in the same order of operations
	const double kna = a.young * a.r, knb = b.young * b.r;
	const double ksa = kna * a.poisson, ksb = knb * b.poisson;
	kn     = 2 * kna * knb / (kna + knb);
	ks     = 2 * ksa * ksb / (ksa + ksb);
	tanPhi = std::tan(std::min(a.frictionAngle, b.frictionAngle));
}

double touchingPeriod(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right)
{
	// b' = b - P e_x must not overlap a: P >= x_b - x_a + sqrt((r_a + r_b)^2 - dy^2) for every pair that
	// overlaps vertically; the largest such bound is the period at which the images just touch.
	double best  = -std::numeric_limits<double>::infinity();
	bool   found = false;
	for (const SeamDisk& a : left) {
		checkDisk(a, "left");
		for (const SeamDisk& b : right) {
			const double s = a.r + b.r, dy = b.y - a.y;
			if (std::abs(dy) >= s) continue;
			best  = std::max(best, b.x - a.x + std::sqrt(s * s - dy * dy));
			found = true;
		}
	}
	for (const SeamDisk& b : right)
		checkDisk(b, "right");
	if (!found) throw std::invalid_argument("touchingPeriod: no disk of the left layer is level with a disk of the right layer");
	return best;
}

SeamSummary SeamContacts::step(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period, double dt,
                               std::vector<SeamForce>& fLeft, std::vector<SeamForce>& fRight)
{
	if (!(period > 0) || !std::isfinite(period)) throw std::invalid_argument("seam period must be finite and > 0 [m], got " + numfmt::g(period));
	if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("time step must be finite and > 0 [s], got " + numfmt::g(dt));
	double rmax = 0;
	for (const SeamDisk& d : left) {
		checkDisk(d, "left");
		rmax = std::max(rmax, d.r);
	}
	for (const SeamDisk& d : right) {
		checkDisk(d, "right");
		rmax = std::max(rmax, d.r);
	}
	if (period <= 2 * rmax)
		throw std::invalid_argument("seam period " + numfmt::g(period) + " m is not larger than the largest diameter: a disk would touch its own image");
	fLeft.assign(left.size(), SeamForce());
	fRight.assign(right.size(), SeamForce());
	++stamp;
	SeamSummary sum;
	if (skin_ == 0) {
		search(left, right, period, rmax, 0., cand);
		listValid = false;
	} else if (!listCurrent(left, right, period)) {
		search(left, right, period, rmax, skin_, cand);
		builtIdsL.resize(left.size());
		builtIdsR.resize(right.size());
		builtL.resize(3 * left.size());
		builtR.resize(3 * right.size());
		for (std::size_t i = 0; i < left.size(); ++i)
			builtIdsL[i] = left[i].id, builtL[3 * i] = left[i].x, builtL[3 * i + 1] = left[i].y, builtL[3 * i + 2] = left[i].r;
		for (std::size_t i = 0; i < right.size(); ++i)
			builtIdsR[i] = right[i].id, builtR[3 * i] = right[i].x, builtR[3 * i + 1] = right[i].y, builtR[3 * i + 2] = right[i].r;
		builtPeriod = period;
		listValid   = true;
	}

	auto visit = [&](std::size_t ia, std::size_t ib) {
		const SeamDisk& a = left[ia];
		const SeamDisk& b = right[ib];
		if (a.id == b.id) return; // a disk in both layers (a thin, tilted layer) never touches its own image
		const double dx = (b.x - period) - a.x, dy = b.y - a.y;
		const double s  = a.r + b.r;
		// not touching: no force; a pair that existed is not visited and is removed below as parted
		if (s * s - (dx * dx + dy * dy) < 0) return;
		const double dist = std::sqrt(dx * dx + dy * dy);
		const double un   = s - dist;
		const std::uint64_t k     = key(a.id, b.id);
		auto                found = pairs.find(k);
		if (un < 0) { // touching by the squared test, parted by the rounded distance
			if (found != pairs.end()) pairs.erase(found);
			return;
		}
		const double nx = dx / dist, ny = dy / dist;
		const bool   isNew = found == pairs.end();
		if (isNew) {
			Pair p;
			p.s.left  = a.id;
			p.s.right = b.id;
			seamPairStiffness(a, b, p.s.kn, p.s.ks, p.s.tanPhi);
			found = pairs.emplace(k, p).first;
			++sum.created;
		}
		SeamPairState& ps = found->second.s;
		found->second.stamp = stamp;
		// tangential force: follow the normal's rotation (linearised), then add the shear increment
		double fsx = ps.fsx, fsy = ps.fsy;
		if (!isNew) {
			const double az = ps.nx * ny - ps.ny * nx; // z of n_old x n
			const double rx = fsx - fsy * az, ry = fsy + fsx * az;
			fsx = rx;
			fsy = ry;
		}
		const double alpha = s / (s - un);
		// relative velocity of b' against a at the contact: alpha (v_b - v_a) + w_b x (-r_b n) - w_a x (r_a n)
		const double mbx = -b.r * nx, mby = -b.r * ny, max_ = a.r * nx, may = a.r * ny;
		const double relx = (b.vx - a.vx) * alpha + (-(b.w * mby)) - (-(a.w * may));
		const double rely = (b.vy - a.vy) * alpha + b.w * mbx - a.w * max_;
		const double dot  = nx * relx + ny * rely;
		const double shx = (relx - dot * nx) * dt, shy = (rely - dot * ny) * dt;
		fsx -= ps.ks * shx;
		fsy -= ps.ks * shy;
		const double fn    = ps.kn * un;
		const double fnx   = fn * nx, fny = fn * ny;
		const double maxFs = (fnx * fnx + fny * fny) * (ps.tanPhi * ps.tanPhi);
		const double fs2   = fsx * fsx + fsy * fsy;
		if (fs2 > maxFs) {
			const double ratio = std::sqrt(maxFs) / std::sqrt(fs2);
			fsx *= ratio;
			fsy *= ratio;
		}
		ps.fsx = fsx;
		ps.fsy = fsy;
		ps.nx  = nx;
		ps.ny  = ny;
		ps.un  = un;
		// force on a; b gets the opposite; torques with the branch lengths r - un/2
		const double fx = -fnx - fsx, fy = -fny - fsy;
		const double tz = nx * fy - ny * fx;
		fLeft[ia].fx += fx;
		fLeft[ia].fy += fy;
		fLeft[ia].t += (a.r - 0.5 * un) * tz;
		fRight[ib].fx -= fx;
		fRight[ib].fy -= fy;
		fRight[ib].t += (b.r - 0.5 * un) * tz;
		sum.fx += fx;
		sum.fy += fy;
		sum.elasticEnergy += 0.5 * (fn * fn / ps.kn + (fsx * fsx + fsy * fsy) / ps.ks);
		++sum.contacts;
	};
	for (const auto& c : cand)
		visit(c.first, c.second);
	// pairs not met this step: they parted beyond the height search (both disks still in their layers), or
	// a disk left its layer while they touched (lost). Rare, so the membership is looked up linearly.
	stale.clear();
	for (const auto& kv : pairs)
		if (kv.second.stamp != stamp) stale.push_back(kv.first);
	for (std::uint64_t k : stale) {
		const SeamPairState& p      = pairs[k].s;
		auto                 inside = [](const std::vector<SeamDisk>& layer, std::int64_t id) {
                        return std::any_of(layer.begin(), layer.end(), [&](const SeamDisk& d) { return d.id == id; });
		};
		if (!inside(left, p.left) || !inside(right, p.right)) ++sum.lost;
		pairs.erase(k);
	}
	return sum;
}

void SeamContacts::setSkin(double s)
{
	if (!(s >= 0) || !std::isfinite(s)) throw std::invalid_argument("seam skin must be finite and >= 0 [m], got " + numfmt::g(s));
	skin_     = s;
	listValid = false;
}

bool SeamContacts::listCurrent(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period) const
{
	if (!listValid || period != builtPeriod || left.size() != builtIdsL.size() || right.size() != builtIdsR.size()) return false;
	const double lim = 0.25 * skin_ * skin_; // (s/2)^2
	auto         moved = [&](const std::vector<SeamDisk>& layer, const std::vector<std::int64_t>& ids, const std::vector<double>& at) {
                for (std::size_t i = 0; i < layer.size(); ++i) {
                        const SeamDisk& d  = layer[i];
                        const double    dx = d.x - at[3 * i], dy = d.y - at[3 * i + 1];
                        if (d.id != ids[i] || d.r != at[3 * i + 2] || dx * dx + dy * dy > lim) return true;
                }
                return false;
	};
	return !moved(left, builtIdsL, builtL) && !moved(right, builtIdsR, builtR);
}

void SeamContacts::search(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period, double rmax, double reach,
                          std::vector<std::pair<std::size_t, std::size_t>>& out)
{
	++searches_;
	out.clear();
	// the right layer's images in a grid of cells 2 r_max + reach wide: a pair closer than r_a + r_b + reach
	// lies in neighbouring cells
	const double cell   = 2 * rmax + reach;
	auto         cellOf = [&](double x, double y) {
                const double lim = 1e9; // cells beyond +-1e9 share the edge cell: correct, only slower
                const double ix = std::max(-lim, std::min(lim, std::floor(x / cell)));
                const double iy = std::max(-lim, std::min(lim, std::floor(y / cell)));
                return (std::uint64_t(std::int64_t(ix) + (1LL << 31)) << 32) | std::uint64_t(std::int64_t(iy) + (1LL << 31));
	};
	const std::size_t nR = right.size();
	grid.resize(nR);
	for (std::size_t i = 0; i < nR; ++i)
		grid[i] = { cellOf(right[i].x - period, right[i].y), i };
	std::sort(grid.begin(), grid.end());
	for (std::size_t ia = 0; ia < left.size(); ++ia) {
		const SeamDisk&     a  = left[ia];
		const std::uint64_t c0 = cellOf(a.x, a.y);
		const std::size_t   n0 = out.size();
		for (int dx = -1; dx <= 1; ++dx) { // the three cells of a column have consecutive keys: one search each
			const std::uint64_t first = c0 + (std::uint64_t(std::int64_t(dx)) << 32) - 1, last = first + 2;
			for (auto it = std::lower_bound(grid.begin(), grid.end(), std::make_pair(first, std::size_t(0))); it != grid.end() && it->first <= last; ++it) {
				const SeamDisk& b  = right[it->second];
				const double    ex = (b.x - period) - a.x, ey = b.y - a.y, s = a.r + b.r + reach;
				if (a.id != b.id && ex * ex + ey * ey <= s * s) out.emplace_back(ia, it->second);
			}
		}
		// one order whatever the cell size: the forces are added in the same order by both searches
		std::sort(out.begin() + std::ptrdiff_t(n0), out.end());
	}
}

std::vector<SeamPairState> SeamContacts::state() const
{
	std::vector<SeamPairState> out;
	out.reserve(pairs.size());
	for (const auto& kv : pairs)
		out.push_back(kv.second.s);
	std::sort(out.begin(), out.end(), [](const SeamPairState& a, const SeamPairState& b) {
		return a.left != b.left ? a.left < b.left : a.right < b.right;
	});
	return out;
}

void SeamContacts::restore(const std::vector<SeamPairState>& s)
{
	pairs.clear();
	for (const SeamPairState& p : s) {
		Pair q;
		q.s     = p;
		q.stamp = stamp;
		pairs[key(p.left, p.right)] = q;
	}
}

} // namespace wpbc
