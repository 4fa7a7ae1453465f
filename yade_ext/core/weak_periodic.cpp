#include "weak_periodic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wpbc {

namespace {
	void checkSide(const Side& s, const char* name)
	{
		if (s.y.size() != s.v.size()) throw std::invalid_argument(std::string(name) + " side: heights and velocities differ in length");
		if (s.y.size() < 2)
			throw std::invalid_argument(std::string(name) + " side has " + std::to_string(s.y.size()) + " particle(s); the weak periodic condition needs at least 2 per side");
		for (std::size_t i = 0; i < s.y.size(); ++i)
			if (!std::isfinite(s.y[i]) || !std::isfinite(s.v[i]))
				throw std::invalid_argument(std::string(name) + " side: particle " + std::to_string(i) + " has a non-finite height or velocity");
	}
} // namespace

void Coupling::addTerms(const Side& own, std::size_t ownOffset, const Side& other, std::size_t otherOffset)
{
	// the other side's particles sorted by height; equal heights keep input order (stable), so the
	// result does not depend on how particles are listed except through exact ties of height
	const std::size_t n = other.y.size();
	order.resize(n);
	for (std::size_t i = 0; i < n; ++i)
		order[i] = i;
	std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return other.y[p] < other.y[q]; });
	sortedY.resize(n);
	for (std::size_t i = 0; i < n; ++i)
		sortedY[i] = other.y[order[i]];
	for (std::size_t k = 0; k < own.y.size(); ++k) {
		const double y  = own.y[k];
		const auto   up = std::size_t(std::upper_bound(sortedY.begin(), sortedY.end(), y) - sortedY.begin()); // first above y
		Term         t;
		t.real = ownOffset + k;
		if (up == 0 || up == n) { // below the lowest or at/above the highest: flat continuation
			const std::size_t end = order[up == 0 ? 0 : n - 1];
			t.a = t.b = otherOffset + end;
			t.wa      = 1;
			t.wb      = 0;
		} else {
			const double y0 = sortedY[up - 1], y1 = sortedY[up]; // y0 <= y < y1
			t.a             = otherOffset + order[up - 1];
			t.b             = otherOffset + order[up];
			t.wb            = (y - y0) / (y1 - y0);
			t.wa            = 1 - t.wb;
		}
		terms.push_back(t);
	}
}

Evaluation Coupling::evaluate(const Side& left, const Side& right, double K, std::vector<double>* fLeft, std::vector<double>* fRight)
{
	checkSide(left, "left");
	checkSide(right, "right");
	if (!std::isfinite(K) || K < 0) throw std::invalid_argument("coupling coefficient K must be finite and >= 0");
	nLeft  = left.y.size();
	nRight = right.y.size();
	terms.clear();
	addTerms(left, 0, right, nLeft);
	addTerms(right, nLeft, left, 0);
	joinedV.resize(nLeft + nRight);
	std::copy(left.v.begin(), left.v.end(), joinedV.begin());
	std::copy(right.v.begin(), right.v.end(), joinedV.begin() + std::ptrdiff_t(nLeft));
	joinedF.assign(nLeft + nRight, 0.0);
	double sumR2 = 0;
	for (const Term& t : terms) {
		// written as differences so that a uniform velocity gives exactly r = 0
		const double r = (joinedV[t.real] - joinedV[t.a]) - t.wb * (joinedV[t.b] - joinedV[t.a]);
		sumR2 += r * r;
		joinedF[t.real] -= K * r;
		joinedF[t.a] += K * r * t.wa;
		joinedF[t.b] += K * r * t.wb;
	}
	if (fLeft) fLeft->assign(joinedF.begin(), joinedF.begin() + std::ptrdiff_t(nLeft));
	if (fRight) fRight->assign(joinedF.begin() + std::ptrdiff_t(nLeft), joinedF.end());
	Evaluation e;
	e.work     = 0.5 * K * sumR2;
	e.mismatch = std::sqrt(sumR2 / double(terms.size()));
	return e;
}

double Coupling::stabilityBound(const std::vector<double>& mLeft, const std::vector<double>& mRight, double K, double dt) const
{
	if (mLeft.size() != nLeft || mRight.size() != nRight) throw std::invalid_argument("stabilityBound: masses do not match the last evaluation");
	// row sums of |H| with H = K sum_terms c c^T, then scaled by dt / m_j
	rowAbs.assign(nLeft + nRight, 0.0);
	for (const Term& t : terms) {
		const std::size_t idx[3] = { t.real, t.a, t.b };
		const double      c[3]   = { 1.0, -t.wa, -t.wb };
		for (int p = 0; p < 3; ++p)
			for (int q = 0; q < 3; ++q)
				rowAbs[idx[p]] += K * std::fabs(c[p] * c[q]);
	}
	double bound = 0;
	for (std::size_t j = 0; j < rowAbs.size(); ++j) {
		const double m = j < nLeft ? mLeft[j] : mRight[j - nLeft];
		if (!(m > 0)) throw std::invalid_argument("stabilityBound: masses must be > 0");
		bound = std::max(bound, dt * rowAbs[j] / m);
	}
	return bound;
}

} // namespace wpbc
