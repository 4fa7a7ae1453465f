#include "contour.hpp"

#include <cmath>
#include <stdexcept>

namespace bnd {

void loadVector(const std::vector<double>& x, const std::vector<double>& y, std::size_t k, double& ax, double& ay)
{
	const std::size_t n = x.size();
	if (k >= n || y.size() != n) throw std::invalid_argument("loadVector: entry out of range or x, y of different lengths");
	const std::size_t prev = (k + n - 1) % n, next = (k + 1) % n;
	ax                     = 0.5 * (y[next] - y[prev]);
	ay                     = -0.5 * (x[next] - x[prev]);
}

ContourGeometry contourGeometry(const std::vector<double>& x, const std::vector<double>& y)
{
	if (x.size() != y.size()) throw std::invalid_argument("contourGeometry: x and y must have the same length");
	const std::size_t n = x.size();
	ContourGeometry   g;
	g.nx.assign(n, 0);
	g.ny.assign(n, 0);
	g.weight.assign(n, 0);
	double twiceArea = 0;
	for (std::size_t k = 0; k < n; ++k) {
		const std::size_t prev = (k + n - 1) % n, next = (k + 1) % n;
		twiceArea += x[k] * y[next] - x[next] * y[k];
		g.perimeter += std::hypot(x[next] - x[k], y[next] - y[k]);
		double ax, ay;
		loadVector(x, y, k, ax, ay);
		const double w = std::hypot(ax, ay);
		if (w > 0) {
			g.weight[k] = w;
			g.nx[k]     = ax / w;
			g.ny[k]     = ay / w;
		} else {
			const double ex = x[k] - x[prev], ey = y[k] - y[prev], e = std::hypot(ex, ey);
			if (e > 0) {
				g.nx[k] = ex / e;
				g.ny[k] = ey / e;
			}
		}
	}
	g.area = 0.5 * twiceArea;
	return g;
}

void segmentRanges(const std::vector<std::int8_t>& code, int start[kSegments], int end[kSegments])
{
	const int n = int(code.size());
	for (int s = 0; s < kSegments; ++s) {
		start[s] = end[s] = -1;
		// the range is the complement of the longest cyclic run of entries not in s
		int first = -1;
		for (int k = 0; k < n && first < 0; ++k)
			if (code[size_t(k)] == s) first = k;
		if (first < 0) continue;
		int bestGap = 0, gapEnd = first; // gap of length bestGap ends just before gapEnd
		int run     = 0;
		for (int step = 1; step <= n; ++step) {
			const int k = (first + step) % n;
			if (code[size_t(k)] == s) {
				if (run > bestGap) {
					bestGap = run;
					gapEnd  = k;
				}
				run = 0;
			} else
				++run;
		}
		start[s] = gapEnd;
		end[s]   = (gapEnd - bestGap - 1 + 2 * n) % n;
	}
}

} // namespace bnd
