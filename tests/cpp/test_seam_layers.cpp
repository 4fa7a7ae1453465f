// Unit tests of the seam's layers (yade_ext/core/seam_layers.hpp) and of the candidate list with a skin
// (SeamContacts::setSkin).
#include "seam_contact.hpp"
#include "seam_layers.hpp"
#include "test_rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using wpbc::LayerPoint;
using wpbc::LayerSpec;
using wpbc::SeamContacts;
using wpbc::SeamDisk;
using wpbc::SeamForce;

namespace {

// a jittered lattice of disks of radius 0.8-1.2 in a box of nx x ny cells of width 2.1, one period wide
struct Box {
	std::vector<SeamDisk> disks;
	double                period = 0;
};

Box jittered(testutil::Rng& rng, int nx, int ny)
{
	Box b;
	b.period = 2.1 * nx;
	for (int i = 0; i < nx; ++i)
		for (int j = 0; j < ny; ++j) {
			SeamDisk d;
			d.id            = 1000 + i * ny + j;
			d.x             = 2.1 * (i + 0.5) + rng.uniform(-0.15, 0.15);
			d.y             = 2.1 * (j + 0.5) + rng.uniform(-0.15, 0.15);
			d.r             = rng.uniform(0.8, 1.2);
			d.young         = 1e6;
			d.poisson       = 0.5;
			d.frictionAngle = 0.5;
			b.disks.push_back(d);
		}
	return b;
}

LayerPoint point(const SeamDisk& d)
{
	LayerPoint p;
	p.id = d.id, p.x = d.x, p.y = d.y;
	return p;
}

bool has(const std::vector<std::int64_t>& v, std::int64_t id) { return std::binary_search(v.begin(), v.end(), id); }

} // namespace

TEST(SeamLayers, HoldEveryPairThatTouchesAcrossTheSeamAndNoMoreThanABand)
{
	testutil::Rng rng(3);
	for (int trial = 0; trial < 20; ++trial) {
		const int nx = 24, ny = 10;
		Box       box = jittered(rng, nx, ny);
		// the sides: the first and the last column; the ring: the top and bottom rows
		std::vector<LayerPoint> all, left, right, ring;
		for (const SeamDisk& d : box.disks) {
			const int i = int((d.id - 1000) / ny), j = int((d.id - 1000) % ny);
			all.push_back(point(d));
			if (i == 0) left.push_back(point(d));
			else if (i == nx - 1) right.push_back(point(d));
			else if (j == 0 || j == ny - 1) ring.push_back(point(d));
		}
		LayerSpec spec;
		spec.period = box.period;
		spec.depth  = 2 * 2.4; // 2 largest diameters
		spec.reach  = spec.depth;
		std::vector<std::int64_t> L, R;
		wpbc::seamLayers(all, left, right, ring, {}, {}, spec, L, R);
		ASSERT_TRUE(std::is_sorted(L.begin(), L.end()));
		// every pair that touches across the seam (by brute force over all disks) is in the layers
		int touching = 0;
		for (const SeamDisk& a : box.disks)
			for (const SeamDisk& b : box.disks) {
				const double dx = b.x - box.period - a.x, dy = b.y - a.y, s = a.r + b.r;
				if (dx * dx + dy * dy < s * s) {
					++touching;
					EXPECT_TRUE(has(L, a.id)) << a.id;
					EXPECT_TRUE(has(R, b.id)) << b.id;
				}
			}
		EXPECT_GT(touching, 0);
		for (const LayerPoint& p : left)
			EXPECT_TRUE(has(L, p.id));
		for (const LayerPoint& p : right)
			EXPECT_TRUE(has(R, p.id));
		// a band along the seam: disks far from the sides (the middle columns) are in neither layer
		for (const SeamDisk& d : box.disks)
			if (std::abs(d.x - 0.5 * box.period) < 0.2 * box.period) {
				EXPECT_FALSE(has(L, d.id));
				EXPECT_FALSE(has(R, d.id));
			}
		EXPECT_LT(L.size(), box.disks.size() / 2);
	}
}

TEST(SeamLayers, KeepThePairsTouchingNowAndTheSidesAtDepthZero)
{
	std::vector<LayerPoint> all, left, right;
	for (int k = 0; k < 5; ++k) {
		LayerPoint p;
		p.id = k, p.x = 10.0 * k, p.y = 0;
		all.push_back(p);
	}
	left  = { all[0], all[0] };
	right = { all[4] };
	LayerSpec spec;
	spec.period = 50;
	std::vector<std::int64_t> L, R;
	wpbc::seamLayers(all, left, right, {}, {}, {}, spec, L, R); // depth 0
	EXPECT_EQ(L, std::vector<std::int64_t>({ 0 }));
	EXPECT_EQ(R, std::vector<std::int64_t>({ 4 }));
	spec.depth = spec.reach = 1;
	wpbc::seamLayers(all, left, right, {}, { 2 }, { 3 }, spec, L, R);
	EXPECT_EQ(L, std::vector<std::int64_t>({ 0, 2 }));
	EXPECT_EQ(R, std::vector<std::int64_t>({ 3, 4 }));
	spec.depth = -1;
	EXPECT_THROW(wpbc::seamLayers(all, left, right, {}, {}, {}, spec, L, R), std::invalid_argument);
	spec.depth   = 1;
	all[1].x     = NAN;
	EXPECT_THROW(wpbc::seamLayers(all, left, right, {}, {}, {}, spec, L, R), std::invalid_argument);
}

TEST(SeamNeighbourList, GivesBitForBitTheForcesOfASearchEveryStep)
{
	testutil::Rng rng(8);
	Box           box = jittered(rng, 10, 8);
	for (SeamDisk& d : box.disks) {
		d.x *= 1e-3, d.y *= 1e-3, d.r *= 1.02e-3; // metres, slightly overlapping neighbours
		d.vx = rng.uniform(-0.05, 0.05), d.vy = rng.uniform(-0.05, 0.05), d.w = rng.uniform(-20, 20);
	}
	const double          P = box.period * 1e-3, dt = 2e-5;
	std::vector<SeamDisk> L, R;
	for (const SeamDisk& d : box.disks)
		(d.x < 0.3 * P ? L : d.x > 0.7 * P ? R : L).push_back(d);
	R.insert(R.end(), L.begin(), L.begin() + 3); // a disk in both layers is never paired with itself
	SeamContacts every, listed;
	listed.setSkin(0.5e-3);
	std::vector<SeamForce> fL1, fR1, fL2, fR2;
	std::size_t            contacts = 0, changes = 0, last = 0;
	for (int step = 0; step < 2000; ++step) {
		const auto a = every.step(L, R, P, dt, fL1, fR1);
		const auto b = listed.step(L, R, P, dt, fL2, fR2);
		ASSERT_EQ(a.contacts, b.contacts);
		ASSERT_EQ(a.lost, b.lost);
		for (std::size_t k = 0; k < L.size(); ++k)
			ASSERT_TRUE(fL1[k].fx == fL2[k].fx && fL1[k].fy == fL2[k].fy && fL1[k].t == fL2[k].t) << step << " " << k;
		for (std::size_t k = 0; k < R.size(); ++k)
			ASSERT_TRUE(fR1[k].fx == fR2[k].fx && fR1[k].fy == fR2[k].fy && fR1[k].t == fR2[k].t) << step << " " << k;
		contacts += a.contacts;
		changes += a.contacts != last;
		last = a.contacts;
		for (std::vector<SeamDisk>* layer : { &L, &R }) // the disks wander; the velocities turn now and then
			for (SeamDisk& d : *layer) {
				d.x += d.vx * dt, d.y += d.vy * dt;
				if (rng.chance(0.002)) d.vx = -d.vx;
			}
		if (step == 1000) R.pop_back(); // the layers change: the list is rebuilt
	}
	EXPECT_GT(contacts, 0u);
	EXPECT_GT(changes, 5u);                        // pairs were made and broken
	EXPECT_EQ(every.searches(), 2000u);
	EXPECT_LT(listed.searches(), 200u);            // the list was reused
	EXPECT_GT(listed.searches(), 2u);              // and rebuilt as the disks moved
	EXPECT_THROW(listed.setSkin(-1), std::invalid_argument);
}
