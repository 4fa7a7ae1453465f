#include "seam_layers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "num_format.hpp"

namespace wpbc {

namespace {
	// points for the queries "is any point within d of (x, y)", sorted along the longer side of their bounding box:
	// the points of a layer lie in a band along its side, so the query scans the few points level with it, and a
	// point outside the box (most candidates) is answered at once
	class Near {
		std::vector<double> us, vs; // the coordinate along the sorted axis, the other one
		bool                byY  = false;
		double              x0 = 0, x1 = -1, y0 = 0, y1 = -1; // the bounding box (empty while x1 < x0)

	public:
		void add(double x, double y) { us.push_back(x), vs.push_back(y); }
		void sort()
		{
			if (us.empty()) return;
			x0 = *std::min_element(us.begin(), us.end()), x1 = *std::max_element(us.begin(), us.end());
			y0 = *std::min_element(vs.begin(), vs.end()), y1 = *std::max_element(vs.begin(), vs.end());
			byY = y1 - y0 > x1 - x0;
			if (byY) us.swap(vs);
			std::vector<std::size_t> order(us.size());
			for (std::size_t k = 0; k < order.size(); ++k)
				order[k] = k;
			std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return us[i] < us[j]; });
			std::vector<double> u(order.size()), v(order.size());
			for (std::size_t k = 0; k < order.size(); ++k)
				u[k] = us[order[k]], v[k] = vs[order[k]];
			us.swap(u);
			vs.swap(v);
		}
		bool any(double x, double y, double d) const
		{
			// the box and the scanned range are widened by a relative 1e-9: the distance test alone decides
			const double m = d * (1 + 1e-9);
			if (us.empty() || x < x0 - m || x > x1 + m || y < y0 - m || y > y1 + m) return false;
			const double d2 = d * d, u = byY ? y : x;
			for (auto k = std::size_t(std::lower_bound(us.begin(), us.end(), u - m) - us.begin()); k < us.size() && us[k] <= u + m; ++k) {
				const double px = byY ? vs[k] : us[k], py = byY ? us[k] : vs[k];
				if ((x - px) * (x - px) + (y - py) * (y - py) < d2) return true;
			}
			return false;
		}
	};

	void checkFinite(const std::vector<LayerPoint>& pts, const char* what)
	{
		for (const LayerPoint& p : pts)
			if (!std::isfinite(p.x) || !std::isfinite(p.y))
				throw std::invalid_argument(std::string("seamLayers: ") + what + " disk " + std::to_string(p.id) + " has a non-finite position");
	}

	std::vector<std::int64_t> sortedUnique(std::vector<std::int64_t> ids)
	{
		std::sort(ids.begin(), ids.end());
		ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
		return ids;
	}
} // namespace

void seamLayers(const std::vector<LayerPoint>& candidates, const std::vector<LayerPoint>& left, const std::vector<LayerPoint>& right,
                const std::vector<LayerPoint>& ring, const std::vector<std::int64_t>& keptLeft, const std::vector<std::int64_t>& keptRight,
                const LayerSpec& spec, std::vector<std::int64_t>& leftLayer, std::vector<std::int64_t>& rightLayer)
{
	for (double v : { spec.period, spec.depth, spec.reach })
		if (!(v >= 0) || !std::isfinite(v))
			throw std::invalid_argument("seamLayers: period, depth and reach must be finite and >= 0 [m], got " + numfmt::g(spec.period) + ", "
			                            + numfmt::g(spec.depth) + ", " + numfmt::g(spec.reach));
	checkFinite(candidates, "candidate");
	checkFinite(left, "left side");
	checkFinite(right, "right side");
	checkFinite(ring, "ring");
	std::vector<std::int64_t> l, r;
	for (const LayerPoint& p : left)
		l.push_back(p.id);
	for (const LayerPoint& p : right)
		r.push_back(p.id);
	if (spec.depth == 0) {
		leftLayer  = sortedUnique(l);
		rightLayer = sortedUnique(r);
		return;
	}
	const double P = spec.period;
	// The left layer's disks touch the images (x - P) of the right layer's, which lie along the left side:
	// its seeds are the points near the left line (the left side and the right side's images at -P), taken
	// from the sides, the ring and their images at -P. The right layer likewise with +P.
	std::vector<LayerPoint> all(left);
	all.insert(all.end(), right.begin(), right.end());
	all.insert(all.end(), ring.begin(), ring.end());
	auto grow = [&](const std::vector<LayerPoint>& own, const std::vector<LayerPoint>& other, double shift, std::vector<std::int64_t> ids,
	                const std::vector<std::int64_t>& kept, std::vector<std::int64_t>& layer) {
		Near line; // the line of this layer's side: its own side and the other side's images
		for (const LayerPoint& p : own)
			line.add(p.x, p.y);
		for (const LayerPoint& p : other)
			line.add(p.x + shift, p.y);
		line.sort();
		Near seeds;
		for (const LayerPoint& p : all)
			for (double dx : { 0., shift })
				if (line.any(p.x + dx, p.y, spec.reach)) seeds.add(p.x + dx, p.y);
		seeds.sort();
		ids.insert(ids.end(), kept.begin(), kept.end());
		for (const LayerPoint& c : candidates)
			if (seeds.any(c.x, c.y, spec.depth)) ids.push_back(c.id);
		layer = sortedUnique(ids);
	};
	grow(left, right, -P, l, keptLeft, leftLayer);
	grow(right, left, P, r, keptRight, rightLayer);
}

} // namespace wpbc
