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

void Coupling::sortByHeight(const Side& side, std::vector<std::size_t>& order)
{
	// starting from last call's order: between two steps particles barely move, so insertion sort is
	// O(n) and allocates nothing. Results do not depend on input order, except through exact height ties.
	const std::size_t n = side.y.size();
	if (order.size() != n) {
		order.resize(n);
		for (std::size_t i = 0; i < n; ++i)
			order[i] = i;
	}
	for (std::size_t i = 1; i < n; ++i) {
		const std::size_t cur = order[i];
		std::size_t       j   = i;
		for (; j > 0 && side.y[order[j - 1]] > side.y[cur]; --j)
			order[j] = order[j - 1];
		order[j] = cur;
	}
}

void Coupling::addTerms(const Side& own, const std::vector<std::size_t>& ownOrder, std::size_t ownOffset, const Side& other,
                        const std::vector<std::size_t>& otherOrder, std::size_t otherOffset)
{
	// both sides sorted by height: one merge sweep finds each own particle's bracket on the other side
	const std::size_t n  = other.y.size();
	std::size_t       up = 0; // first other particle strictly above the current height
	for (std::size_t k : ownOrder) {
		const double y = own.y[k];
		while (up < n && other.y[otherOrder[up]] <= y)
			++up;
		Term t;
		t.real = ownOffset + k;
		if (up == 0 || up == n) { // below the lowest or at/above the highest: flat continuation
			t.a = t.b = otherOffset + otherOrder[up == 0 ? 0 : n - 1];
			t.wa      = 1;
			t.wb      = 0;
		} else {
			const double y0 = other.y[otherOrder[up - 1]], y1 = other.y[otherOrder[up]]; // y0 <= y < y1
			t.a             = otherOffset + otherOrder[up - 1];
			t.b             = otherOffset + otherOrder[up];
			double span = y1 - y0, rise = y - y0;
			// heights more than DBL_MAX apart: the same ratio at half scale (exact), not inf/inf = NaN weights
			if (!std::isfinite(span)) {
				span = y1 / 2 - y0 / 2;
				rise = y / 2 - y0 / 2;
			}
			t.wb = rise / span;
			t.wa = 1 - t.wb;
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
	sortByHeight(left, orderLeft);
	sortByHeight(right, orderRight);
	addTerms(left, orderLeft, 0, right, orderRight, nLeft);
	addTerms(right, orderRight, nLeft, left, orderLeft, 0);
	return reevaluate(left, right, K, fLeft, fRight);
}

Evaluation Coupling::reevaluate(const Side& left, const Side& right, double K, std::vector<double>* fLeft, std::vector<double>* fRight)
{
	if (left.v.size() != nLeft || right.v.size() != nRight || terms.empty())
		throw std::invalid_argument("reevaluate: sides differ from the last evaluate()");
	if (!std::isfinite(K) || K < 0) throw std::invalid_argument("coupling coefficient K must be finite and >= 0");
	for (const Side* s : { &left, &right })
		for (std::size_t i = 0; i < s->v.size(); ++i)
			if (!std::isfinite(s->v[i]))
				throw std::invalid_argument(std::string(s == &left ? "left" : "right") + " side: particle " + std::to_string(i) + " has a non-finite value");
	joinedV.resize(nLeft + nRight);
	std::copy(left.v.begin(), left.v.end(), joinedV.begin());
	std::copy(right.v.begin(), right.v.end(), joinedV.begin() + std::ptrdiff_t(nLeft));
	joinedF.assign(nLeft + nRight, 0.0);
	double sumR2 = 0, sumL = 0, sumR = 0;
	for (const Term& t : terms) {
		// written as differences so that a uniform velocity gives exactly r = 0
		const double r = (joinedV[t.real] - joinedV[t.a]) - t.wb * (joinedV[t.b] - joinedV[t.a]);
		sumR2 += r * r;
		(t.real < nLeft ? sumL : sumR) += r;
		joinedF[t.real] -= K * r;
		joinedF[t.a] += K * r * t.wa;
		joinedF[t.b] += K * r * t.wb;
	}
	if (fLeft) fLeft->assign(joinedF.begin(), joinedF.begin() + std::ptrdiff_t(nLeft));
	if (fRight) fRight->assign(joinedF.begin() + std::ptrdiff_t(nLeft), joinedF.end());
	Evaluation e;
	e.work     = 0.5 * K * sumR2;
	e.mismatch = std::sqrt(sumR2 / double(terms.size()));
	e.meanResidualLeft  = sumL / double(nLeft);
	e.meanResidualRight = sumR / double(nRight);
	return e;
}

void Coupling::weightedGradient(double weightLeft, double weightRight, std::vector<double>& gLeft, std::vector<double>& gRight)
{
	joinedF.assign(nLeft + nRight, 0.0);
	for (const Term& t : terms) {
		const double s = t.real < nLeft ? weightLeft : weightRight;
		joinedF[t.real] += s;
		joinedF[t.a] -= s * t.wa;
		joinedF[t.b] -= s * t.wb;
	}
	gLeft.assign(joinedF.begin(), joinedF.begin() + std::ptrdiff_t(nLeft));
	gRight.assign(joinedF.begin() + std::ptrdiff_t(nLeft), joinedF.end());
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
