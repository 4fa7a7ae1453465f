// Unit tests of the weak periodic coupling core (yade_ext/core/weak_periodic.hpp).
#include "weak_periodic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

using wpbc::Coupling;
using wpbc::Side;

namespace {

Side randomSide(std::mt19937& rng, std::size_t n, double height, double vScale)
{
	std::uniform_real_distribution<double> u(0, 1);
	Side                                   s;
	for (std::size_t i = 0; i < n; ++i) {
		s.y.push_back(height * u(rng));
		s.v.push_back(vScale * (2 * u(rng) - 1));
	}
	return s;
}

double workOf(const Side& L, const Side& R, double K)
{
	Coupling c;
	return c.evaluate(L, R, K, nullptr, nullptr).work;
}

} // namespace

TEST(WeakPeriodic, InterpolationByHeightAndFlatEnds)
{
	// right line: v = 1 at y = 0, v = 3 at y = 2; left particles at y = 0.5 (inside), -1 (below), 5 (above)
	Side L{ { 0.5, -1.0, 5.0 }, { 0, 0, 0 } }, R{ { 2.0, 0.0 }, { 3.0, 1.0 } };
	Coupling c;
	const auto e = c.evaluate(L, R, 2.0, nullptr, nullptr);
	// left residuals: 0 - 1.5, 0 - 1, 0 - 3; right residuals against the left line (all left v = 0): 3, 1
	const double r2 = 1.5 * 1.5 + 1 + 9 + 9 + 1;
	EXPECT_NEAR(e.work, 0.5 * 2.0 * r2, 1e-12);
	EXPECT_NEAR(e.mismatch, std::sqrt(r2 / 5), 1e-12);
}

TEST(WeakPeriodic, GradientMatchesFiniteDifferencesOfW)
{
	std::mt19937 rng(7);
	for (int trial = 0; trial < 50; ++trial) {
		Side         L = randomSide(rng, 2 + trial % 9, 1.0, 0.3), R = randomSide(rng, 2 + (trial * 7) % 11, 1.0, 0.3);
		const double K = 0.5 + trial;
		Coupling     c;
		std::vector<double> fL, fR;
		c.evaluate(L, R, K, &fL, &fR);
		const double h = 1e-6;
		for (int side = 0; side < 2; ++side) {
			Side&                      s = side ? R : L;
			const std::vector<double>& f = side ? fR : fL;
			for (std::size_t i = 0; i < s.v.size(); ++i) {
				const double v0 = s.v[i];
				s.v[i]          = v0 + h;
				const double wp = workOf(L, R, K);
				s.v[i]          = v0 - h;
				const double wm = workOf(L, R, K);
				s.v[i]          = v0;
				const double dW = (wp - wm) / (2 * h); // W is quadratic: central differences are exact to round-off
				EXPECT_NEAR(f[i], -dW, 1e-6 * K) << "trial " << trial << " side " << side << " particle " << i;
			}
		}
	}
}

TEST(WeakPeriodic, ForcesSumToZeroAndPowerIsMinusTwoW)
{
	std::mt19937 rng(11);
	for (int trial = 0; trial < 100; ++trial) {
		const Side L = randomSide(rng, 2 + trial % 13, 2.0, 1.0), R = randomSide(rng, 2 + trial % 5, 2.0, 1.0);
		Coupling   c;
		std::vector<double> fL, fR;
		const auto e   = c.evaluate(L, R, 3.0, &fL, &fR);
		double     sum = 0, scale = 0, power = 0;
		for (std::size_t i = 0; i < fL.size(); ++i) {
			sum += fL[i];
			scale += std::fabs(fL[i]);
			power += fL[i] * L.v[i];
		}
		for (std::size_t i = 0; i < fR.size(); ++i) {
			sum += fR[i];
			scale += std::fabs(fR[i]);
			power += fR[i] * R.v[i];
		}
		EXPECT_LE(std::fabs(sum), 1e-14 * std::max(1.0, scale));
		EXPECT_NEAR(power, -2 * e.work, 1e-12 * std::max(1.0, e.work));
	}
}

TEST(WeakPeriodic, UniformVelocityGivesNoForce)
{
	// W depends on velocity differences only: a common velocity of both sides is not penalised
	Side L{ { 0, 1, 2 }, { 4.5, 4.5, 4.5 } }, R{ { 0.3, 1.7 }, { 4.5, 4.5 } };
	Coupling c;
	std::vector<double> fL, fR;
	EXPECT_EQ(c.evaluate(L, R, 10, &fL, &fR).work, 0.0);
	for (double f : fL)
		EXPECT_EQ(f, 0.0);
	for (double f : fR)
		EXPECT_EQ(f, 0.0);
}

TEST(WeakPeriodic, IndependentOfInputOrder)
{
	std::mt19937 rng(3);
	for (int trial = 0; trial < 20; ++trial) {
		const Side L = randomSide(rng, 9, 1.0, 1.0), R = randomSide(rng, 7, 1.0, 1.0);
		Coupling   c;
		std::vector<double> fL, fR;
		const double w = c.evaluate(L, R, 2.0, &fL, &fR).work;
		std::vector<std::size_t> pl(L.y.size()), pr(R.y.size());
		std::iota(pl.begin(), pl.end(), 0);
		std::iota(pr.begin(), pr.end(), 0);
		std::shuffle(pl.begin(), pl.end(), rng);
		std::shuffle(pr.begin(), pr.end(), rng);
		Side L2, R2;
		for (auto i : pl) {
			L2.y.push_back(L.y[i]);
			L2.v.push_back(L.v[i]);
		}
		for (auto i : pr) {
			R2.y.push_back(R.y[i]);
			R2.v.push_back(R.v[i]);
		}
		std::vector<double> gL, gR;
		EXPECT_NEAR(c.evaluate(L2, R2, 2.0, &gL, &gR).work, w, 1e-13);
		for (std::size_t k = 0; k < pl.size(); ++k)
			EXPECT_NEAR(gL[k], fL[pl[k]], 1e-12);
		for (std::size_t k = 0; k < pr.size(); ++k)
			EXPECT_NEAR(gR[k], fR[pr[k]], 1e-12);
	}
}

TEST(WeakPeriodic, ExplicitUpdateWithinBoundNeverIncreasesWAndConverges)
{
	// v += dt F / m, the update YADE's integrator makes, on contact-free particles: below the stability
	// bound W must never increase and the two sides' velocities converge
	std::mt19937 rng(5);
	std::uniform_real_distribution<double> u(0.5, 1.5);
	Side L = randomSide(rng, 12, 1.0, 0.0), R = randomSide(rng, 10, 1.0, 0.0);
	for (auto& v : L.v)
		v = 1.0;
	for (auto& v : R.v)
		v = -1.0;
	std::vector<double> mL(L.y.size()), mR(R.y.size());
	for (auto& m : mL)
		m = u(rng);
	for (auto& m : mR)
		m = u(rng);
	const double dt = 1e-3, meanMass = 1.0, stiffness = 0.05, K = stiffness * meanMass / dt;
	Coupling     c;
	std::vector<double> fL, fR;
	double       w0 = c.evaluate(L, R, K, &fL, &fR).work, wPrev = w0;
	const double bound = c.stabilityBound(mL, mR, K, dt);
	ASSERT_LE(bound, 2.0);
	double momentum0 = 0;
	for (std::size_t i = 0; i < mL.size(); ++i)
		momentum0 += mL[i] * L.v[i];
	for (std::size_t i = 0; i < mR.size(); ++i)
		momentum0 += mR[i] * R.v[i];
	for (int step = 0; step < 5000; ++step) {
		const double w = c.evaluate(L, R, K, &fL, &fR).work;
		EXPECT_LE(w, wPrev * (1 + 1e-12)) << "step " << step;
		wPrev = w;
		for (std::size_t i = 0; i < mL.size(); ++i)
			L.v[i] += dt * fL[i] / mL[i];
		for (std::size_t i = 0; i < mR.size(); ++i)
			R.v[i] += dt * fR[i] / mR[i];
	}
	// W only penalises differences between the sides: fields linear in height are (nearly) free, so the
	// decay is not to zero velocity differences within a side but to agreement between the sides
	EXPECT_LT(wPrev, 1e-5 * w0);
	// each particle's velocity approaches the opposite side's interpolated velocity (initially 2 apart)
	EXPECT_LT(c.evaluate(L, R, K, nullptr, nullptr).mismatch, 1e-2 * 2.0);
	double momentum = 0;
	for (std::size_t i = 0; i < mL.size(); ++i)
		momentum += mL[i] * L.v[i];
	for (std::size_t i = 0; i < mR.size(); ++i)
		momentum += mR[i] * R.v[i];
	EXPECT_NEAR(momentum, momentum0, 1e-9); // internal forces: momentum conserved
}

TEST(WeakPeriodic, StabilityBoundIsExactForTwoParticlesAndUnstableAboveIt)
{
	// one particle per side is refused, so two per side at equal heights: the pair modes decouple
	Side L{ { 0, 1 }, { 1, 1 } }, R{ { 0, 1 }, { -1, -1 } };
	std::vector<double> m{ 1, 1 };
	Coupling c;
	const double dt = 1.0;
	c.evaluate(L, R, 1.0, nullptr, nullptr);
	// each particle: own term (|c| sum |c| = 2) and node of one term (2): row sum 4 K / m
	EXPECT_NEAR(c.stabilityBound(m, m, 1.0, dt), 4.0, 1e-12);
	for (double stiffness : { 0.45, 0.55 }) {
		Side l = L, r = R;
		std::vector<double> fL, fR;
		double w0 = c.evaluate(l, r, stiffness, &fL, &fR).work, w = w0;
		for (int step = 0; step < 200; ++step) {
			w = c.evaluate(l, r, stiffness, &fL, &fR).work;
			for (int i = 0; i < 2; ++i) {
				l.v[size_t(i)] += dt * fL[size_t(i)];
				r.v[size_t(i)] += dt * fR[size_t(i)];
			}
		}
		if (stiffness < 0.5) EXPECT_LT(w, 1e-6 * w0);
		else EXPECT_GT(w, w0); // beyond 4 * stiffness = 2 the explicit update diverges
	}
}

TEST(WeakPeriodic, BadInputIsAClearError)
{
	Coupling c;
	Side     one{ { 0 }, { 1 } }, two{ { 0, 1 }, { 1, 2 } }, nan{ { 0, NAN }, { 1, 2 } }, ragged{ { 0, 1 }, { 1 } };
	EXPECT_THROW(c.evaluate(one, two, 1, nullptr, nullptr), std::invalid_argument);
	EXPECT_THROW(c.evaluate(two, one, 1, nullptr, nullptr), std::invalid_argument);
	EXPECT_THROW(c.evaluate(two, nan, 1, nullptr, nullptr), std::invalid_argument);
	EXPECT_THROW(c.evaluate(ragged, two, 1, nullptr, nullptr), std::invalid_argument);
	EXPECT_THROW(c.evaluate(two, two, -1, nullptr, nullptr), std::invalid_argument);
	try {
		c.evaluate(one, two, 1, nullptr, nullptr);
	} catch (const std::invalid_argument& e) {
		EXPECT_NE(std::string(e.what()).find("left side has 1 particle"), std::string::npos) << e.what();
	}
}

TEST(WeakPeriodic, ReevaluateAtTheSameHeightsEqualsEvaluate)
{
	std::mt19937 rng(21);
	Side         L = randomSide(rng, 9, 1.0, 1.0), R = randomSide(rng, 6, 1.0, 1.0);
	Coupling     c;
	c.evaluate(L, R, 1.5, nullptr, nullptr);
	Side L2 = randomSide(rng, 9, 1.0, 2.0), R2 = randomSide(rng, 6, 1.0, 2.0);
	L2.y = L.y;
	R2.y = R.y;
	std::vector<double> fL, fR, gL, gR;
	const auto          a = c.reevaluate(L2, R2, 1.5, &fL, &fR);
	Coupling            fresh;
	const auto          b = fresh.evaluate(L2, R2, 1.5, &gL, &gR);
	EXPECT_DOUBLE_EQ(a.work, b.work);
	EXPECT_DOUBLE_EQ(a.meanResidualLeft, b.meanResidualLeft);
	for (std::size_t i = 0; i < fL.size(); ++i)
		EXPECT_DOUBLE_EQ(fL[i], gL[i]);
	for (std::size_t i = 0; i < fR.size(); ++i)
		EXPECT_DOUBLE_EQ(fR[i], gR[i]);
	L2.v[3] = NAN;
	EXPECT_THROW(c.reevaluate(L2, R2, 1.5, &fL, &fR), std::invalid_argument);
	Side shorter{ { 0, 1 }, { 0, 0 } };
	EXPECT_THROW(c.reevaluate(shorter, R2, 1.5, nullptr, nullptr), std::invalid_argument);
}

TEST(WeakPeriodic, HeightsFurtherApartThanDblMax)
{
	// regression (fuzz test): y1 - y0 overflowed to inf and the interpolation weight came out 0 (or NaN)
	const double M = std::numeric_limits<double>::max();
	Side         L{ { -0.9 * M, 0.9 * M }, { 0, 2 } }, R{ { 0, 0.1 }, { 1, 1 } };
	Coupling     c;
	std::vector<double> fL, fR;
	const auto          e = c.evaluate(L, R, 1.0, &fL, &fR);
	// the right particles sit half-way up the left line: v~ = 1, residual 0
	EXPECT_EQ(e.meanResidualRight, 0);
	for (double f : fL)
		EXPECT_TRUE(std::isfinite(f));
	for (double f : fR)
		EXPECT_TRUE(std::isfinite(f));
	EXPECT_DOUBLE_EQ(e.work, 1.0); // the left ends see the flat continuation: residuals -1 and +1
}
