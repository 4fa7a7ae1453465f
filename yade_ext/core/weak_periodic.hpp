// Weak periodic boundary condition (Živković et al. 2014, section 3, eq. 6-7), YADE-independent.
//
// Left particles k (heights y_k, horizontal velocities v_k) and right particles m are coupled by the
// penalty of eq. (7):
//     W = sum_L 1/2 K (v_k - vR~(y_k))^2 + sum_R 1/2 K (v_m - vL~(y_m))^2,
// where vR~(y) is the velocity interpolated linearly in height on the right boundary line between the
// two right particles whose heights bracket y (and likewise vL~ on the left line). Above the highest
// and below the lowest particle of the opposite side the line is continued flat: the end particle's
// velocity is used (weight 1).
//
// Every term is 1/2 K r^2 with r = sum_j c_j v_j: c = +1 on the real particle and -w_a, -w_b on the two
// interpolation nodes (w_a + w_b = 1), the heights held fixed. Hence
//     F_j = -dW/dv_j = -K sum_terms c_j r,
// which reaches each particle both as a real particle and as a node of the other side's interpolation.
// (Equation (8) as printed mixes node indices and is not the derivative of (7).) Since sum_j c_j = 0 in
// every term, the forces sum to zero, and the power they deliver is sum_j F_j v_j = -K sum r^2 = -2 W.
// With K in kg/s, W is a rate (watts) despite the paper's name "work".
#pragma once

#include <cstddef>
#include <vector>

namespace wpbc {

struct Side {
	std::vector<double> y; // heights [m]
	std::vector<double> v; // velocities along the coupled axis [m/s]
};

struct Evaluation {
	double work     = 0; // W of eq. (7) [W]
	double mismatch = 0; // RMS of the residuals r over all terms of both sides [m/s]
	double meanResidualLeft = 0, meanResidualRight = 0; // signed mean of r over each side's own terms
};

// Reusable evaluator: buffers are kept between calls, so that evaluating each step allocates nothing
// once the sides have stopped growing. Each side's height order is kept and re-sorted by insertion, so a
// step costs O(B) for B particles while particles keep their order (at worst O(B^2) after a reshuffle).
class Coupling {
public:
	// Evaluates W and, if fLeft/fRight are given, writes F = -dW/dv for every particle (same order as
	// the input; the vectors are resized). K [kg/s]. Throws std::invalid_argument when a side has fewer
	// than 2 particles, sizes differ, or a value is not finite.
	Evaluation evaluate(const Side& left, const Side& right, double K, std::vector<double>* fLeft, std::vector<double>* fRight);

	// Like evaluate(), for other values at the same heights as the last call (for example the vertical
	// component, or x positions): reuses the sorting and brackets, so it costs one pass over the terms.
	Evaluation reevaluate(const Side& left, const Side& right, double K, std::vector<double>* fLeft, std::vector<double>* fRight);

	// sum over the last evaluation's terms of weight * c_j (c = +1 on the real particle, -w on the nodes),
	// with weightLeft on the left side's own terms and weightRight on the right's: the gradient of any
	// weighted sum of residuals. Written into gLeft/gRight (resized).
	void weightedGradient(double weightLeft, double weightRight, std::vector<double>& gLeft, std::vector<double>& gRight);

	// Upper bound (Gershgorin) of dt * lambda_max(M^-1 H), H = d2W/dv2, for masses mLeft, mRight [kg]
	// and step dt [s]. The explicit velocity update v += dt F/m is stable (W never increases) while it
	// is <= 2. Uses the term structure of the last evaluate().
	double stabilityBound(const std::vector<double>& mLeft, const std::vector<double>& mRight, double K, double dt) const;

private:
	struct Term {
		std::size_t real, a, b; // indices in the joined list: left 0..nL-1, right nL..nL+nR-1
		double      wa, wb;
	};
	std::vector<Term>        terms;
	std::vector<std::size_t> orderRight, orderLeft; // each side sorted by height, kept from the last call
	std::vector<double>      joinedV, joinedF;
	mutable std::vector<double> rowAbs;
	std::size_t              nLeft = 0, nRight = 0;
	static void sortByHeight(const Side& side, std::vector<std::size_t>& order);
	void        addTerms(const Side& own, const std::vector<std::size_t>& ownOrder, std::size_t ownOffset, const Side& other,
	                     const std::vector<std::size_t>& otherOrder, std::size_t otherOffset);
};

} // namespace wpbc
