// Unit tests of the contact coupling across the seam (yade_ext/core/seam_contact.hpp).
#include "seam_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using wpbc::SeamContacts;
using wpbc::SeamDisk;
using wpbc::SeamForce;

namespace {

SeamDisk disk(std::int64_t id, double x, double y, double r)
{
	SeamDisk d;
	d.id            = id;
	d.x             = x;
	d.y             = y;
	d.r             = r;
	d.young         = 1e8;
	d.poisson       = 0.3;
	d.frictionAngle = std::atan(0.5);
	return d;
}

// a plain vector implementation of the linear Cundall-Strack pair, independent of the core's code:
// tangential displacement accumulated in the tangent plane, spring ks, Coulomb cap
struct ReferencePair {
	double fsx = 0, fsy = 0, nx = 0, ny = 0;
	bool   touching = false;
};

} // namespace

TEST(SeamContact, PairStiffnessIsTheHarmonicMeanOfYadesFrictPhys)
{
	SeamDisk a = disk(1, 0, 0, 1e-3), b = disk(2, 0, 0, 2e-3);
	b.young = 3e8;
	b.frictionAngle = 0.2;
	double kn, ks, tanPhi;
	wpbc::seamPairStiffness(a, b, kn, ks, tanPhi);
	const double ka = 1e8 * 1e-3, kb = 3e8 * 2e-3;
	EXPECT_NEAR(kn, 2 * ka * kb / (ka + kb), 1e-9 * kn);
	EXPECT_NEAR(ks, 0.3 * kn, 1e-9 * kn);
	EXPECT_NEAR(tanPhi, std::tan(0.2), 1e-15);
}

TEST(SeamContact, NormalForceAcrossTheSeamIsKnTimesOverlap)
{
	// a at x = 0.1; b at x = 1.0 + 0.1 + 1.9e-3 - P with P = 1: image 1.9e-3 m away, overlap 1e-4 m
	const double P = 1.0, r = 1e-3;
	std::vector<SeamDisk> L{ disk(0, 0.1, 0.5, r) }, R{ disk(1, 0.1 + 1.9e-3 + P, 0.5, r) };
	SeamContacts          c;
	std::vector<SeamForce> fL, fR;
	const auto             s = c.step(L, R, P, 1e-6, fL, fR);
	double                 kn, ks, tp;
	wpbc::seamPairStiffness(L[0], R[0], kn, ks, tp);
	ASSERT_EQ(s.contacts, 1u);
	EXPECT_EQ(s.created, 1u);
	EXPECT_NEAR(fL[0].fx, -kn * 1e-4, 1e-6 * kn * 1e-4); // pushed to -x, away from the image on its right
	EXPECT_NEAR(fR[0].fx, kn * 1e-4, 1e-6 * kn * 1e-4);  // the right disk is pushed to +x, away from a's image
	EXPECT_DOUBLE_EQ(fL[0].fy, 0);
	EXPECT_DOUBLE_EQ(fL[0].fx + fR[0].fx, 0);
	EXPECT_NEAR(s.elasticEnergy, 0.5 * kn * 1e-8, 1e-6 * kn * 1e-8);
}

TEST(SeamContact, PairAcrossTheSeamGivesExactlyTheForceOfTheDirectPair)
{
	// the same motion across seams of two periods: the pair's force depends on the image only, over a
	// sliding, rolling, loading and unloading history (the exact comparison with YADE's own contact law
	// is in tests/yade/test_seam_contact.py)
	const double P1 = 1.0, P2 = 1.0 / 64, r = 1e-3, dt = 1e-6;
	SeamContacts c1, c2;
	SeamDisk     a = disk(3, 0.25, 0.5, r), b = disk(8, 0.25 + 1.95e-3, 0.5 + 3e-4, 1.2e-3);
	a.vx = 0.01, a.vy = -0.02, a.w = 3.0;
	b.vx = -0.03, b.vy = 0.05, b.w = -7.0;
	for (int step = 0; step < 400; ++step) {
		SeamDisk b1 = b, b2 = b;
		b1.x += P1;
		b2.x += P2;
		std::vector<SeamForce> f1L, f1R, f2L, f2R;
		const auto             s1 = c1.step({ a }, { b1 }, P1, dt, f1L, f1R);
		const auto             s2 = c2.step({ a }, { b2 }, P2, dt, f2L, f2R);
		ASSERT_EQ(s1.contacts, s2.contacts);
		// x + P - P is not x in floating point: a relative tolerance
		EXPECT_NEAR(f1L[0].fx, f2L[0].fx, 1e-9 * (std::abs(f2L[0].fx) + 1e-9));
		EXPECT_NEAR(f1L[0].fy, f2L[0].fy, 1e-9 * (std::abs(f2L[0].fy) + 1e-9));
		EXPECT_NEAR(f1R[0].t, f2R[0].t, 1e-9 * (std::abs(f2R[0].t) + 1e-12));
		// move as an explicit integrator would (no coupling back: prescribed motion)
		a.x += a.vx * dt, a.y += a.vy * dt;
		b.x += b.vx * dt, b.y += b.vy * dt;
		if (step == 200) b.vx = +0.04, b.vy = -0.06; // unload and part
	}
}

TEST(SeamContact, ForcesSumToZeroOnRandomLayers)
{
	std::mt19937                           rng(11);
	std::uniform_real_distribution<double> u(0, 1);
	for (int trial = 0; trial < 20; ++trial) {
		const double          P = 0.02;
		std::vector<SeamDisk> L, R;
		for (int k = 0; k < 30; ++k) {
			SeamDisk a = disk(k, 0.0005 * u(rng), 0.002 * k + 0.001 * u(rng), 1e-3 * (0.7 + 0.6 * u(rng)));
			SeamDisk b = disk(100 + k, P + 0.0005 * u(rng) + 0.0013, 0.002 * k + 0.001 * u(rng), 1e-3 * (0.7 + 0.6 * u(rng)));
			a.vx = u(rng) - 0.5, a.w = 10 * (u(rng) - 0.5);
			b.vy = u(rng) - 0.5, b.w = 10 * (u(rng) - 0.5);
			L.push_back(a);
			R.push_back(b);
		}
		SeamContacts           c;
		std::vector<SeamForce> fL, fR;
		for (int s = 0; s < 3; ++s) {
			const auto sum = c.step(L, R, P, 1e-6, fL, fR);
			ASSERT_GT(sum.contacts, 0u);
			double fx = 0, fy = 0, scale = 0;
			for (const auto& f : fL)
				fx += f.fx, fy += f.fy, scale += std::abs(f.fx) + std::abs(f.fy);
			for (const auto& f : fR)
				fx += f.fx, fy += f.fy;
			EXPECT_NEAR(fx, 0, 1e-12 * scale);
			EXPECT_NEAR(fy, 0, 1e-12 * scale);
			double fxL = 0;
			for (const auto& f : fL)
				fxL += f.fx;
			EXPECT_NEAR(sum.fx, fxL, 1e-12 * scale);
			for (auto& d : L)
				d.x += 1e-6 * d.vx, d.y += 1e-6 * d.vy;
		}
	}
}

TEST(SeamContact, SlidingPairReachesTheCoulombCap)
{
	// constant overlap, the right disk sliding upwards: the tangential force grows by ks*v*dt per step
	// until it reaches tan(phi)*Fn and stays there
	const double P = 0.5, r = 1e-3, dt = 1e-6, v = 0.1;
	SeamDisk     a = disk(0, 0.1, 0.3, r), b = disk(1, 0.1 + 1.99e-3 + P, 0.3, r);
	b.vy = v;
	SeamContacts c;
	double       kn, ks, tp;
	wpbc::seamPairStiffness(a, b, kn, ks, tp);
	std::vector<SeamForce> fL, fR;
	c.step({ a }, { b }, P, dt, fL, fR);
	const double alpha = 2 * r / 1.99e-3; // YADE's non-ratcheting factor (r_a + r_b) / distance
	EXPECT_NEAR(fL[0].fy, ks * alpha * v * dt, 1e-9 * ks * v * dt); // the spring stretched by alpha v dt pulls a up
	EXPECT_DOUBLE_EQ(fR[0].t, fL[0].t); // equal radii: equal branch lengths
	EXPECT_GT(fL[0].t, 0);              // a is pulled up on its right side: counter-clockwise torque
	for (int s = 0; s < 2000; ++s)
		c.step({ a }, { b }, P, dt, fL, fR); // b kept at the same place: only its velocity slides
	const double fn = kn * 1e-5;
	EXPECT_NEAR(std::hypot(fL[0].fx + fn, fL[0].fy), tp * fn, 1e-9 * fn);
	const auto st = c.state();
	ASSERT_EQ(st.size(), 1u);
	EXPECT_NEAR(std::hypot(st[0].fsx, st[0].fsy), tp * fn, 1e-9 * fn);
}

TEST(SeamContact, TangentialHistorySurvivesReidentificationOfPersistingPairs)
{
	// one run with fixed layers, one in which the layers are rebuilt (other disks added and removed, order
	// changed) every 10 steps: the persisting pair's forces are the same
	const double P = 0.5, r = 1e-3, dt = 1e-6;
	SeamDisk     a = disk(4, 0.1, 0.3, r), b = disk(9, 0.1 + 1.99e-3 + P, 0.3, r);
	b.vy = 0.02;
	SeamDisk     far1 = disk(5, 0.1, 0.9, r), far2 = disk(7, 0.2 + P, 0.7, r);
	SeamContacts plain, rebuilt;
	std::vector<SeamForce> f1L, f1R, f2L, f2R;
	for (int s = 0; s < 100; ++s) {
		plain.step({ a }, { b }, P, dt, f1L, f1R);
		const bool odd = (s / 10) % 2;
		std::vector<SeamDisk> L = odd ? std::vector<SeamDisk>{ far1, a } : std::vector<SeamDisk>{ a };
		std::vector<SeamDisk> R = odd ? std::vector<SeamDisk>{ b, far2 } : std::vector<SeamDisk>{ far2, b };
		const auto            sum = rebuilt.step(L, R, P, dt, f2L, f2R);
		EXPECT_EQ(sum.lost, 0u);
		EXPECT_EQ(sum.created, s == 0 ? 1u : 0u);
		const std::size_t ia = odd ? 1 : 0;
		EXPECT_DOUBLE_EQ(f2L[ia].fy, f1L[0].fy);
		EXPECT_DOUBLE_EQ(f2L[ia].t, f1L[0].t);
	}
	EXPECT_GT(std::abs(f1L[0].fy), 0);
}

TEST(SeamContact, ContactOfADiskThatLeftItsLayerIsCountedLost)
{
	const double P = 0.5, r = 1e-3;
	SeamDisk     a = disk(0, 0.1, 0.3, r), b = disk(1, 0.1 + 1.99e-3 + P, 0.3, r), c = disk(2, 0.1, 0.6, r);
	SeamContacts sc;
	std::vector<SeamForce> fL, fR;
	EXPECT_EQ(sc.step({ a }, { b }, P, 1e-6, fL, fR).contacts, 1u);
	const auto s = sc.step({ c }, { b }, P, 1e-6, fL, fR); // a dropped from the left layer while touching
	EXPECT_EQ(s.lost, 1u);
	EXPECT_EQ(sc.size(), 0u);
	// parting is not a loss, also when the disks part beyond the height search in one step
	SeamDisk bFar = b;
	bFar.y += 5e-3;
	sc.step({ a }, { b }, P, 1e-6, fL, fR);
	const auto parted = sc.step({ a }, { bFar }, P, 1e-6, fL, fR);
	EXPECT_EQ(parted.lost, 0u);
	EXPECT_EQ(parted.contacts, 0u);
	EXPECT_EQ(sc.size(), 0u);
}

TEST(SeamContact, TouchingPeriodMakesTheImagesJustTouch)
{
	std::mt19937                           rng(3);
	std::uniform_real_distribution<double> u(0, 1);
	std::vector<SeamDisk>                  L, R;
	for (int k = 0; k < 20; ++k) {
		L.push_back(disk(k, 0.001 * u(rng), 0.002 * k, 1e-3 * (0.7 + 0.6 * u(rng))));
		R.push_back(disk(50 + k, 0.03 + 0.001 * u(rng), 0.002 * k + 0.001, 1e-3 * (0.7 + 0.6 * u(rng))));
	}
	const double P = wpbc::touchingPeriod(L, R);
	EXPECT_GT(P, 0.03);
	SeamContacts           c;
	std::vector<SeamForce> fL, fR;
	const auto             s = c.step(L, R, P, 1e-6, fL, fR);
	EXPECT_LE(s.contacts, 2u); // the pair that set P (and an exact tie)
	EXPECT_LT(s.elasticEnergy, 1e-20);
	EXPECT_EQ(c.step(L, R, P * (1 + 1e-9), 1e-6, fL, fR).contacts, 0u);
	EXPECT_GT(c.step(L, R, P * (1 - 1e-3), 1e-6, fL, fR).contacts, 0u);
	EXPECT_THROW(wpbc::touchingPeriod({ disk(0, 0, 0, 1e-3) }, { disk(1, 0.1, 1.0, 1e-3) }), std::invalid_argument);
}

TEST(SeamContact, BadInputThrows)
{
	SeamContacts           c;
	std::vector<SeamForce> fL, fR;
	const SeamDisk         a = disk(0, 0, 0, 1e-3), b = disk(1, 1.0, 0, 1e-3);
	EXPECT_THROW(c.step({ a }, { b }, 0.0, 1e-6, fL, fR), std::invalid_argument);
	EXPECT_THROW(c.step({ a }, { b }, NAN, 1e-6, fL, fR), std::invalid_argument);
	EXPECT_THROW(c.step({ a }, { b }, 1.0, 0.0, fL, fR), std::invalid_argument);
	SeamDisk bad = b;
	bad.r        = 0;
	EXPECT_THROW(c.step({ a }, { bad }, 1.0, 1e-6, fL, fR), std::invalid_argument);
	bad   = b;
	bad.x = INFINITY;
	EXPECT_THROW(c.step({ a }, { bad }, 1.0, 1e-6, fL, fR), std::invalid_argument);
	bad         = b;
	bad.poisson = 0;
	EXPECT_THROW(c.step({ a }, { bad }, 1.0, 1e-6, fL, fR), std::invalid_argument);
	EXPECT_THROW(c.step({ a }, { b }, 1.5e-3, 1e-6, fL, fR), std::invalid_argument); // period below a diameter
	// one disk in both layers: never paired with itself
	const SeamDisk mid = disk(2, 0.5, 0, 1e-3);
	EXPECT_EQ(c.step({ a, mid }, { a, mid }, 1.0, 1e-6, fL, fR).contacts, 0u);
}
