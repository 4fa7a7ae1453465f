// YADE adapter of the weak periodic coupling core (../core/weak_periodic.hpp).
#pragma once

#include <core/GlobalEngine.hpp>
#include <core/Scene.hpp>

#include "../core/seam_contact.hpp"
#include "../core/seam_layers.hpp"
#include "../core/weak_periodic.hpp"
#include "BoundaryIdentifier.hpp"
#include "EngineOrder.hpp"
#include "Format.hpp"

#include <set>
#include <string>

namespace yade {

class WeakPeriodicEngine : public GlobalEngine {
	// per-step buffers, reused (no allocation once the boundary has stopped growing)
	wpbc::Coupling      penalty; // the velocity coupling of eq. (7)
	wpbc::Side          sideL, sideR;
	std::vector<double> massL, massR, forceL, forceR, forceLy, forceRy, forceLp, forceRp;
	int                 energyIndex = -1, springEnergyIndex = -1, seamEnergyIndex = -1;
	std::vector<double> xL, xR; // x positions gathered with the rest
	void                fillX(const std::vector<double>& xs, wpbc::Side& side, double offset);
	bool                warnedUnstable = false;
	EngineOrderCheck    engineOrder;
	void gatherSide(const std::vector<int>& ids, const char* name, wpbc::Side& side, std::vector<double>& mass, std::vector<double>& xs, bool checkShapes);
	// contact coupling across the seam
	wpbc::SeamContacts          seam;
	std::vector<wpbc::SeamDisk> seamL, seamR; // the layers' disks (materials cached when the layers are built)
	std::vector<wpbc::SeamForce> seamFL, seamFR;
	// each layer disk's body (held, so that a deleted one is told from a new body at its id) and state, cached when
	// the layers are built: a step reads the states through these, without the body container's lookups
	struct LayerRef {
		shared_ptr<Body> body;
		const State*     state = nullptr;
	};
	std::vector<LayerRef>       refsL, refsR;
	void                        readLayer(const std::vector<int>& ids, const char* name, std::vector<LayerRef>& refs, std::vector<wpbc::SeamDisk>& disks);
	long                        layersIdentify = -1; // identifier->nIdentify when the layers were built
	void                        buildLayers(const std::vector<int>& L, const std::vector<int>& R);
	void layerDisks(const std::vector<int>& ids, const char* name, std::vector<wpbc::SeamDisk>& out, std::vector<LayerRef>& refs) const;
	void                        checkBody(int id, const char* name) const;
	// the parts of a step
	bool   keepPreviousSides(); // the identifier's sides are unusable this step: couple the previous ones (nKeptSides)
	double velocityPenalty(const std::vector<int>& L, const std::vector<int>& R, bool sidesChanged); // eq. (7); returns the coupled mass
	bool   widthSpring(const std::vector<int>& L, const std::vector<int>& R, bool sidesChanged, double msum); // width; true if the spring is on
	void   accountEnergy(const std::vector<int>& L, const std::vector<int>& R); // dissipated power and the stability warning
	void                        contactStep(bool sidesChanged, const std::vector<int>& L, const std::vector<int>& R);
	// the coupling law, parsed from `coupling` when it is set
	enum class Mode { velocity, contact, both };
	Mode                        mode = Mode::velocity;
	bool                        velocityTerm() const { return mode != Mode::contact; }
	bool                        contactTerm() const { return mode != Mode::velocity; }
	// the checked settings: the last accepted values (a refused value is put back to them)
	struct Settings {
		Real                  stiffness, maxStiffness, positionStiffness, period, layerDepth, skin;
		std::string           coupling;
		bool                  vertical;
		int                   diagnosticPeriod;
		std::set<std::string> changedFrom(const Settings& other) const;
	};
	Settings                    settings() const;
	void                        restore(const Settings& s);
	Settings                    accepted;
	bool                        settingsFresh = false;
	boost::python::list         seamContactsPy() const;
	boost::python::list         seamStatePy() const;
	void                        setSeamStatePy(const boost::python::list& pairs);
	void                        measurePy();
	bool diagnosticOnly() const { return mode == Mode::contact && !(positionStiffness > 0); } // the penalty acts on nothing

public:
	void action() override;
	void checkSettings(const std::set<std::string>* changed) const;
	void postLoad(WeakPeriodicEngine&);
	void preSave(WeakPeriodicEngine&);
	void postSave(WeakPeriodicEngine&) { seamHistory.clear(); }
	DECLARE_LOGGER;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(WeakPeriodicEngine, GlobalEngine,
		"Weak (force-only) periodic condition between the left and right boundaries of a 2D assembly "
		"(paper: Živković et al. 2014, section 3, eq. 6-7). No particle crosses; each left particle's horizontal "
		"velocity is compared with the velocity interpolated linearly in height on the right boundary line (and each "
		"right particle with the left line), giving the penalty W = sum 1/2 K (v - v~)^2 of eq. (7). Every particle that "
		"enters W, as a real particle or as an interpolation node, receives F = -dW/dv (derived from eq. (7); the "
		"printed eq. (8) is not its derivative). Above the highest and below the lowest particle of the opposite side "
		"the line is continued flat (the end particle's velocity). The forces sum to zero.\n\n"
		"K = :yref:`stiffness` * (mean mass of the coupled particles) / dt. Sides come from :yref:`identifier` "
		"(its ``left`` and ``right`` segments, so they follow re-identification; while a segment has fewer than 2 particles the previous sides are kept, see :yref:`nKeptSides`) or, if no identifier is set, from "
		":yref:`leftIds` and :yref:`rightIds`. Runs every step; place it after InteractionLoop and before "
		"NewtonIntegrator (it raises otherwise). A body on both sides is refused (:yref:`leftIds`/:yref:`rightIds`: ValueError; from the identifier: the previous sides are kept and counted in :yref:`nKeptSides`, or ValueError at the first step). Cost O(B log B) for B coupled particles, no scan of the scene.\n\n"
		"Stability with YADE's explicit integrator: the velocity update is stable while dt*lambda_max(M^-1 H) <= 2 "
		"(H = d2W/dv2); :yref:`lastStabilityBound` gives a Gershgorin upper bound of it (refreshed when the sides change and every 100 steps) and a warning is "
		"logged once when it exceeds 2 (the bound is conservative: runs with bounds up to 2.9 stayed stable). For two "
		"columns of equal masses at equal heights the exact limit is stiffness = 0.5. Measured over 1e5 steps on "
		"contact-free polydisperse columns (5, 20 and 60 disks per side, masses differing up to 2.9x, "
		"studies/weak_periodic_stability.py, results in studies/results/weak-periodic-stability/weak-periodic-stability.csv) the largest stable "
		"stiffness was 0.30 to 0.40, 0.30 in the worst case; values above :yref:`maxStiffness` (0.25) are rejected, and "
		"the default 0.05 keeps a factor 6 from the worst measured limit while damping a left/right mismatch within "
		"a few tens of steps.\n\n"
		"Contact coupling (:yref:`coupling` ``'contact'``): the velocity penalty cannot carry a static stress (it is a drag that vanishes in "
		"slow steady flow), so this law couples the sides by real contacts instead. Each disk of the left boundary layer interacts with the "
		"images of the right layer's disks, shifted by -:yref:`period` along x, and touches them through the scene's kind of contact: "
		"the linear Cundall-Strack law of FrictMat/FrictPhys (normal stiffness 2 ka kb/(ka + kb), ka = E r; tangential stiffness from "
		"the materials' poisson the same way; friction angle the smaller one; tangential force history per pair, kept across "
		"re-identification for the pairs that persist). Each pair is one contact, counted once, its force equal and opposite on the "
		"two real disks (the forces sum to zero); torques as in the direct contact. No particle moves across: the seam is a material "
		"line that tilts with the layer, the images stay offset horizontally. The layers are the sides plus the disks within "
		":yref:`layerDepth` of them. In this mode :yref:`stiffness` and the position term act only with ``'contact+velocity'`` / "
		":yref:`positionStiffness` > 0; :yref:`mismatch` and :yref:`width` are measured in every mode (with ``'contact'`` alone every :yref:`diagnosticPeriod` steps).",
		((shared_ptr<BoundaryIdentifier>, identifier, , , "BoundaryIdentifier whose ``left`` and ``right`` segments are coupled (None: use :yref:`leftIds`, :yref:`rightIds`)."))
		((std::vector<int>, leftIds, , , "Ids of the left boundary particles, used when :yref:`identifier` is None."))
		((std::vector<int>, rightIds, , , "Ids of the right boundary particles, used when :yref:`identifier` is None."))
		((Real, stiffness, 0.05, Attr::triggerPostLoad, "Dimensionless penalty: K = stiffness * mean coupled mass / dt [-]; 0 <= stiffness <= maxStiffness."))
		((Real, maxStiffness, 0.25, Attr::triggerPostLoad, "Largest accepted :yref:`stiffness` [-] (measured stability limit, see the class doc); raise it at your own risk."))
		((bool, vertical, false, Attr::triggerPostLoad, "Also couple the vertical velocity component with the same rule (the paper couples the horizontal one only). Only with a velocity term (:yref:`coupling` ``'velocity'`` or ``'contact+velocity'``): with ``'contact'`` it is refused."))
		((Real, positionStiffness, 0, Attr::triggerPostLoad, "Optional width-holding term, off (0) by default so that the paper's formulation stays available: a spring E = 1/2 k (w - targetWidth)^2 on the mean width w (see :yref:`width`), k = positionStiffness * (sum of coupled masses) / dt^2 [N/m], its force distributed over the coupled particles by dw/dx (like a cell of fixed width). The velocity penalty holds the width only in rate, so a residual mismatch integrates into a drift; this term stops it. 0 <= positionStiffness <= 0.25 [-]."))
		((Real, targetWidth, NaN, , "Width held by the position term [m]; NaN: taken from the geometry at the first step in which :yref:`positionStiffness` > 0. When the coupled sides change (re-identification) it is shifted by the jump of the measured width, so that the spring does not kick."))
		((Real, width, 0, Attr::readonly, "Mean horizontal distance between the right and the left boundary lines at equal heights, at step :yref:`diagnosticIter` [m] (computed whether or not the position term is on)."))
		((int, diagnosticPeriod, 10, Attr::triggerPostLoad, "With :yref:`coupling` ``'contact'`` and :yref:`positionStiffness` 0, the velocity penalty and the width act on nothing and are only measured: then :yref:`mismatch`, :yref:`work`, :yref:`width` and :yref:`nLeft`/:yref:`nRight` are evaluated every diagnosticPeriod steps and whenever the sides change (the step is :yref:`diagnosticIter`), which leaves the mechanics unchanged bit for bit and saves the side gathering of the other steps [steps]; 1: every step. Every other set-up evaluates them every step, as its forces need them. >= 1."))
		((long, diagnosticIter, -1, Attr::readonly, "Step (O.iter) at which :yref:`mismatch`, :yref:`work` and :yref:`width` were last evaluated [-]; -1: not yet."))
		((Real, springEnergy, 0, Attr::readonly, "Energy stored in the position term, last step [J]; in O.energy['weakPeriodicSpring'] when O.trackEnergy is on."))
		((Real, work, 0, Attr::readonly, "W of eq. (7) at step :yref:`diagnosticIter` [W]; with K in kg/s it is a rate despite the paper's name. Sum over both components when :yref:`vertical`."))
		((Real, mismatch, 0, Attr::readonly, "RMS of the differences between each coupled particle's velocity and the velocity interpolated on the opposite side, at step :yref:`diagnosticIter` [m/s]: of the horizontal component, or with :yref:`vertical` (and a velocity term) of the vector of both components, as in :yref:`work`."))
		((Real, dissipatedPower, 0, Attr::readonly, "Power removed by the coupling forces over the last step under YADE's leapfrog update: (2 W dt - sum F^2 dt^2 / 2m) / dt [W] (2 W at the start of the step, less the second-order term)."))
		((Real, dissipatedEnergy, 0, Attr::readonly, "Cumulative energy removed by the coupling, sum of dissipatedPower*dt [J]; also in O.energy['weakPeriodic'] when O.trackEnergy is on."))
		((Real, K, 0, Attr::readonly, "Penalty coefficient of the last step [kg/s]."))
		((Real, lastStabilityBound, 0, Attr::readonly, "Gershgorin bound of dt*lambda_max(M^-1 H) in the last step [-]; <= 2 is stable."))
		((int, nLeft, 0, Attr::readonly, "Left particles coupled in the last step [-]."))
		((int, nRight, 0, Attr::readonly, "Right particles coupled in the last step [-]."))
		((long, nUnstableSteps, 0, Attr::readonly, "Steps in which :yref:`lastStabilityBound` exceeded 2 [-]."))
		((long, nKeptSides, 0, Attr::readonly, "Steps in which the identifier's left or right segment had fewer than 2 particles and the sides of the previous step were used instead [-]."))
		((std::string, coupling, "velocity", Attr::triggerPostLoad, "Coupling law across the seam: ``'velocity'`` (the paper's eq. 7, the default), ``'contact'`` (contacts with the opposite layer's images, see the class doc) or ``'contact+velocity'`` (both: the velocity penalty then acts as a damping of the left/right mismatch)."))
		((Real, period, NaN, Attr::triggerPostLoad, "Horizontal period of the images [m] (``coupling`` with contacts): a disk of the right layer has its image at x - period next to the left side. For a box cut from a periodic packing, the cell width. NaN: computed at the first step from the layers so that the images just touch (the smallest period without overlap), and stored here."))
		((Real, layerDepth, NaN, Attr::triggerPostLoad, "Depth of the boundary layers that get images [m]. A left disk touches the images (x - period) of right disks only along the left line (the left side and the right side's images), and a right disk the images of left disks along the right line. The left layer's seeds are the points within layerDepth of the left line among the sides, the boundary ring (with an identifier: its contour, the spheres it excluded and the detached ones within layerDepth of the contour, such as a rattler at an acute corner) and their images at x - period; the left layer is every sphere within layerDepth of a seed, and its own side. The right layer likewise with the right line and the images at x + period. A sphere deeper than 2 d_max (d_max the largest diameter) from every seed is more than d_max from the seam line, whose contour edges are at most d_max + tolerance long, so it cannot touch an image: the default (NaN) is 2 d_max of the spheres considered. The layers are a band along the seam, not the whole ring (their sizes: :yref:`leftLayer`, :yref:`rightLayer`); only pairs that overlap across the seam become contacts (a candidate list with a :yref:`skin` finds them). The spheres of the contacts that touch when the layers are rebuilt stay in them, so a rebuild never drops a touching pair. With 0 the layers are the sides themselves. A sphere may be in both layers; it is never paired with itself. Layers are rebuilt whenever the sides change and after every identification; a contact dropped because one of its spheres left a layer while touching is counted in :yref:`nLostContacts`."))
		((Real, skin, NaN, Attr::triggerPostLoad, "Skin of the seam's candidate-pair list [m]: the pairs closer than r_a + r_b + skin across the seam are listed, and the steps that follow test only those until a layer disk has moved more than skin/2 or the layers change (YADE's collider does the same with its bounding boxes); the forces are the same as with a search every step, bit for bit. NaN: half the mean radius of the candidate spheres, set when the layers are built; 0: search the whole layers every step."))
		((long, nSeamSearches, 0, Attr::readonly, "Searches of the layers for seam pairs so far [-]: one per step with :yref:`skin` 0, one per rebuild of the candidate list otherwise."))
		((int, nSeamCandidates, 0, Attr::readonly, "Candidate pairs of the seam's list in the last step [-] (the pairs within the skin; with :yref:`skin` 0 those within contact distance)."))
		((int, layerMask, 0, , "Spheres that may belong to a layer: ``groupMask & layerMask`` (0: the identifier's mask if there is an identifier and it has one, otherwise every sphere) [-]."))
		((std::vector<int>, leftLayer, , Attr::readonly, "Ids of the left boundary layer coupled by contacts (the left side and the disks within :yref:`layerDepth` of it)."))
		((std::vector<int>, rightLayer, , Attr::readonly, "Ids of the right boundary layer coupled by contacts."))
		((int, nSeamContacts, 0, Attr::readonly, "Contacts across the seam in the last step [-]."))
		((long, nLostContacts, 0, Attr::readonly, "Cumulative number of seam contacts dropped while touching because a disk left its layer [-]; stays 0 when :yref:`layerDepth` is deep enough."))
		((Vector3r, seamForce, Vector3r::Zero(), Attr::readonly, "Total force of the seam contacts on the left layer in the last step [N]; the right layer gets the opposite."))
		((Real, seamEnergy, 0, Attr::readonly, "Elastic energy stored in the seam contacts, last step [J]: sum of kn un^2/2 + |Fs|^2/(2 ks)."))
		((std::vector<Real>, seamHistory, , Attr::hidden, "The seam contacts' state, flattened (left id, right id, normal x, y, tangential force x, y, kn, ks, tan(phi), overlap per contact), written when the scene is saved so that a resumed run keeps each contact's history."))
		((std::vector<int>, lastLeft, , Attr::hidden, "Left ids of the previous step (a change re-bases targetWidth); saved so that a resumed run continues exactly."))
		((std::vector<int>, lastRight, , Attr::hidden, "Right ids of the previous step."))
		((Real, lastWidth, NaN, Attr::hidden, "Width of the previous step [m]."))
		, /*ctor*/ accepted = settings();
		, /*py*/
		.def("seamState", &WeakPeriodicEngine::seamStatePy, "The seam contacts' whole state after the last step, a list of tuples (left id, right id, normal x, normal y, tangential force x [N], y [N], kn [N/m], ks [N/m], tan(friction angle) [-], overlap [m]) sorted by ids: the normal points from the left disk to the right disk's image, the tangential force is the one on that image (YADE's FrictPhys.shearForce convention for an interaction with id1 = left, id2 = right). With :yref:`setSeamState` a script can move pairs between the seam and direct contacts without losing their history (the shear box's re-cut).")
		.def("setSeamState", &WeakPeriodicEngine::setSeamStatePy, (boost::python::arg("pairs")), "Replace the seam contacts by ``pairs`` (tuples as :yref:`seamState` gives). Each pair keeps its history only if its disks overlap across the seam at the next step; the layers are rebuilt at the next step and hold the pairs' disks. ValueError for a tuple of the wrong length, a body id that does not exist, a pair of a disk with itself, a non-finite value, or kn, ks <= 0.")
		.def("measure", &WeakPeriodicEngine::measurePy, "Evaluate :yref:`mismatch`, :yref:`work` and :yref:`width` now, from the bodies' current state and the sides of the last step, and set :yref:`diagnosticIter` to O.iter: for a recorder that reads them between the steps at which they are measured (:yref:`diagnosticPeriod`). Changes no force and no other state; does nothing before the first step and in set-ups that measure them every step.")
		.def("seamContacts", &WeakPeriodicEngine::seamContactsPy, "The seam contacts after the last step, a list of tuples (left id, right id, overlap [m], normal force [N], tangential force x [N], y [N]) sorted by ids; the tangential force is the one on the right disk's image (YADE's FrictPhys.shearForce convention).")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(WeakPeriodicEngine);

} // namespace yade
