// Contact coupling across the seam of a weakly periodic 2D layer, YADE-independent.
//
// The left and right boundary layers of a box cut from a layer of horizontal period P are coupled by
// real contacts with each other's images: a disk a of the left layer touches the image b' of a disk b
// of the right layer, b' = b shifted by -P along x (equivalently a' = a + P touches b). No disk moves
// across; a pair (a, b) exists while the disks overlap across the seam, and is one contact, counted
// once: the force on a is the contact force of a with b', the force on b is its opposite, so the
// forces sum to zero, and each disk gets the torque it would get in the direct contact.
//
// The contact law is the linear Cundall-Strack law of YADE's FrictPhys family, written here for disks
// in the x-y plane so that a pair across the seam gets the force the same pair gets in direct contact:
//   kn = 2 ka kb / (ka + kb), ka = E_a r_a           (normal stiffness [N/m])
//   ks = 2 sa sb / (sa + sb), sa = E_a r_a nu_a      (tangential stiffness [N/m])
//   phi = min(phi_a, phi_b)                          (Coulomb friction angle)
//   overlap un = r_a + r_b - |d|, d = b' - a, n = d/|d|; normal force kn un (repulsive while un >= 0);
//   tangential force Fs: rotated with the normal by the linearised rotation Fs -= Fs x (n_old x n),
//   then Fs -= ks * dt * (tangential part of alpha (v_b - v_a) - (r_a w_a + r_b w_b) t), with
//   t = e_z x n and alpha = (r_a + r_b) / |d| (the non-ratcheting branch vectors), then capped at
//   tan(phi) kn un. Force on a: -kn un n - Fs; torque on a (r_a - un/2) (n x F_a), on b
//   (r_b - un/2) (n x F_a), both about z.
// A pair is created the first step its disks overlap (un >= 0) and removed the first step they part
// (un < 0); the tangential force is the pair's history, kept across calls for as long as the pair is
// found again, whatever else changed in the layers (re-identification of the boundary).
//
// Search: with skin 0 every step puts the right layer's images in a grid of cells 2 r_max wide and looks
// up each left disk's three columns of cells. With a skin s > 0 the grid search (cells 2 r_max + s) gives
// a list of candidate pairs closer than r_a + r_b + s, and the steps that follow test only those, until a
// disk has moved more than s/2 from where it was at the build, the layers' disks or their order differ, or
// the period or a radius changes: a pair that touches now was within the skin at the build (each of its
// disks moved at most s/2). The candidates are visited in the grid's order, so both searches add the same
// forces in the same order: the results are identical.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace wpbc {

struct SeamDisk {
	std::int64_t id = 0;      // the disk's identity (body id): the key of the contact history
	double       x = 0, y = 0; // centre [m]
	double       vx = 0, vy = 0; // velocity [m/s]
	double       w = 0;       // angular velocity about z [rad/s]
	double       r = 0;       // radius [m]
	double       young = 0;   // Young's modulus of its material [Pa]
	double       poisson = 0; // the tangential-to-normal stiffness ratio of its material [-] (YADE's FrictMat.poisson)
	double       frictionAngle = 0; // its material's friction angle [rad]
};

struct SeamForce {
	double fx = 0, fy = 0, t = 0; // force [N] and torque about z [N m] on the disk
};

struct SeamPairState {
	std::int64_t left = 0, right = 0; // ids of the left and the right disk
	double       nx = 0, ny = 0;      // unit normal of the last step, from the left disk to the right disk's image
	double       fsx = 0, fsy = 0;    // tangential force on the right disk's image [N] (YADE's shearForce)
	double       kn = 0, ks = 0, tanPhi = 0; // the pair's stiffnesses [N/m] and friction, set when it was created
	double       un = 0;              // overlap of the last step [m]
};

struct SeamSummary {
	std::size_t contacts = 0;      // pairs in contact after this step
	std::size_t created = 0;       // pairs created in this step
	std::size_t lost = 0;          // pairs in contact in the last step of which a disk is no longer in its layer
	double      fx = 0, fy = 0;    // total force on the left layer [N] (the right layer gets the opposite)
	double      elasticEnergy = 0; // sum of kn un^2/2 + |Fs|^2/(2 ks) over the pairs [J]
};

// Pair stiffnesses of two disks as in YADE's Ip2_FrictMat_FrictMat_FrictPhys.
void seamPairStiffness(const SeamDisk& a, const SeamDisk& b, double& kn, double& ks, double& tanPhi);

// The smallest period P at which no disk of `left` overlaps an image (shifted by -P) of a disk of
// `right`: the images of the two layers just touch. Throws std::invalid_argument if no pair of disks
// can touch at any period (no vertical overlap between the layers) or on non-finite input.
double touchingPeriod(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right);

class SeamContacts {
public:
	// One step: finds the pairs of the left layer with the right layer's images (right shifted by
	// -period along x), updates their forces, and writes the force and torque on every disk of both
	// layers (same order as the input; vectors resized). period [m] > the largest diameter, dt [s] > 0.
	// A disk may be in both layers (a thin, tilted layer): a disk is never paired with itself. A radius
	// <= 0, a material constant <= 0 or non-finite input throws std::invalid_argument.
	SeamSummary step(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period, double dt,
	                 std::vector<SeamForce>& fLeft, std::vector<SeamForce>& fRight);

	std::size_t size() const { return pairs.size(); }
	void        clear() { pairs.clear(); }
	// skin [m] >= 0 of the candidate list (0: search every step); a change rebuilds the list at the next step
	void        setSkin(double s);
	double      skin() const { return skin_; }
	// grid searches made so far (one per step with skin 0, one per rebuild of the list otherwise)
	std::size_t searches() const { return searches_; }
	// candidate pairs of the current list (0 with skin 0)
	std::size_t candidates() const { return cand.size(); }
	// every pair's state (for saving a scene and for diagnosis), sorted by (left, right) id
	std::vector<SeamPairState> state() const;
	// restores what state() gave (replacing the current pairs)
	void restore(const std::vector<SeamPairState>& s);

private:
	struct Pair {
		SeamPairState s;
		std::uint64_t stamp = 0;
	};
	std::unordered_map<std::uint64_t, Pair> pairs;
	std::uint64_t                           stamp = 0;
	std::vector<std::pair<std::uint64_t, std::size_t>> grid; // the right layer's images by cell
	std::vector<std::uint64_t>              stale;
	double                                  skin_ = 0;
	std::size_t                             searches_ = 0;
	// the candidate list (skin > 0): index pairs (left, right) and the state it was built from
	std::vector<std::pair<std::size_t, std::size_t>> cand;
	std::vector<std::int64_t>               builtIdsL, builtIdsR;
	std::vector<double>                     builtL, builtR; // x, y, r of each disk at the build
	double                                  builtPeriod = 0;
	bool                                    listValid = false;
	bool listCurrent(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period) const;
	void search(const std::vector<SeamDisk>& left, const std::vector<SeamDisk>& right, double period, double rmax, double reach,
	            std::vector<std::pair<std::size_t, std::size_t>>& out);
	static std::uint64_t key(std::int64_t l, std::int64_t r) { return (std::uint64_t(std::uint32_t(l)) << 32) | std::uint32_t(r); }
};

} // namespace wpbc
