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
		"Weak (force-only) periodic condition between the left and right boundaries of a 2D assembly (Živković et al. 2014, section 3), with which no particle crosses: with :yref:`coupling` ``'velocity'`` it is the velocity penalty W = sum 1/2 K (v - v~)^2 of eq. (7), v~ the velocity interpolated linearly in height on the opposite boundary line, each particle in W getting F = -dW/dv derived from eq. (7) (the printed eq. 8 is not its derivative); with ``'contact'`` each side's boundary layer touches the images of the other side's layer, shifted by :yref:`period`, through the scene's FrictMat/FrictPhys contact law; the sides come from :yref:`identifier` or from :yref:`leftIds` and :yref:`rightIds`; it runs every step, after InteractionLoop and before NewtonIntegrator in O.engines (it raises otherwise); docs/weak-periodic.md gives the details, the stability limit and the cost.",
		((shared_ptr<BoundaryIdentifier>, identifier, , , "BoundaryIdentifier whose ``left`` and ``right`` segments are coupled (None: use :yref:`leftIds` and :yref:`rightIds`) [-]."))
		((std::vector<int>, leftIds, , , "Ids of the left boundary particles, used when :yref:`identifier` is None [-]."))
		((std::vector<int>, rightIds, , , "Ids of the right boundary particles, used when :yref:`identifier` is None [-]."))
		((Real, stiffness, 0.05, Attr::triggerPostLoad, "Dimensionless penalty, K = stiffness * mean coupled mass / dt, in [0, :yref:`maxStiffness`] [-]."))
		((Real, maxStiffness, 0.25, Attr::triggerPostLoad, "Largest accepted :yref:`stiffness`, below the stability limit measured in docs/weak-periodic.md (raise it at your own risk) [-]."))
		((bool, vertical, false, Attr::triggerPostLoad, "Also couple the vertical velocity by the same rule (the paper couples the horizontal one only; refused with :yref:`coupling` ``'contact'``) [-]."))
		((Real, positionStiffness, 0, Attr::triggerPostLoad, "Stiffness of an optional spring E = 1/2 k (w - :yref:`targetWidth`)^2 on the mean :yref:`width` w, k = positionStiffness * (sum of the coupled masses) / dt^2, in [0, 0.25] (0, the paper's formulation: off) [-]."))
		((Real, targetWidth, NaN, , "Width held by the position term, shifted by the measured width's jump whenever the sides change (NaN: the width at the first step with :yref:`positionStiffness` > 0) [m]."))
		((Real, width, 0, Attr::readonly, "Mean horizontal distance between the right and the left boundary lines at equal heights, at step :yref:`diagnosticIter` [m]."))
		((int, diagnosticPeriod, 10, Attr::triggerPostLoad, "Steps between two evaluations of :yref:`mismatch`, :yref:`work`, :yref:`width`, :yref:`nLeft` and :yref:`nRight` when they act on nothing (:yref:`coupling` ``'contact'`` and :yref:`positionStiffness` 0; every step otherwise, and whenever the sides change), >= 1 [steps]."))
		((long, diagnosticIter, -1, Attr::readonly, "Step (O.iter) at which :yref:`mismatch`, :yref:`work` and :yref:`width` were last evaluated, -1 before the first [-]."))
		((Real, springEnergy, 0, Attr::readonly, "Energy stored in the position term in the last step, also O.energy['weakPeriodicSpring'] when O.trackEnergy is on [J]."))
		((Real, work, 0, Attr::readonly, "W of eq. (7) at step :yref:`diagnosticIter`, summed over both components with :yref:`vertical`, a rate despite the paper's name since K is in kg/s [W]."))
		((Real, mismatch, 0, Attr::readonly, "RMS of the differences between each coupled particle's velocity and the one interpolated on the opposite side at step :yref:`diagnosticIter`, of the horizontal component or, with :yref:`vertical` and a velocity term, of both [m/s]."))
		((Real, dissipatedPower, 0, Attr::readonly, "Power removed by the coupling forces over the last step under YADE's leapfrog update, (2 W dt - sum F^2 dt^2 / 2m) / dt [W]."))
		((Real, dissipatedEnergy, 0, Attr::readonly, "Cumulative energy removed by the coupling, the sum of dissipatedPower*dt, also O.energy['weakPeriodic'] when O.trackEnergy is on [J]."))
		((Real, K, 0, Attr::readonly, "Penalty coefficient of the last step [kg/s]."))
		((Real, lastStabilityBound, 0, Attr::readonly, "Gershgorin upper bound of dt*lambda_max(M^-1 H), H = d2W/dv2, refreshed when the sides change and every 100 steps, <= 2 being stable [-]."))
		((int, nLeft, 0, Attr::readonly, "Left particles coupled in the last step [-]."))
		((int, nRight, 0, Attr::readonly, "Right particles coupled in the last step [-]."))
		((long, nUnstableSteps, 0, Attr::readonly, "Steps in which :yref:`lastStabilityBound` exceeded 2, the first one logged as a warning [-]."))
		((long, nKeptSides, 0, Attr::readonly, "Steps in which the identifier's left or right segment had fewer than 2 particles, or shared one, and the sides of the previous step were coupled instead [-]."))
		((std::string, coupling, "velocity", Attr::triggerPostLoad, "Coupling law across the seam: ``'velocity'`` (eq. 7, the default), ``'contact'`` (contacts with the opposite layer's images) or ``'contact+velocity'`` (both, the penalty then damping the left/right mismatch) [-]."))
		((Real, period, NaN, Attr::triggerPostLoad, "Horizontal period of the images, the cell width for a box cut from a periodic packing (NaN: computed at the first step so that the images just touch, and stored) [m]."))
		((Real, layerDepth, NaN, Attr::triggerPostLoad, "Depth of the boundary layers that get images, from the seam line (NaN: twice the largest diameter of the spheres considered; 0: the sides only) [m]."))
		((Real, skin, NaN, Attr::triggerPostLoad, "Skin of the seam's candidate-pair list, which is rebuilt once a layer disk has moved more than skin/2 (NaN: half the mean radius of the candidate spheres; 0: search the whole layers every step) [m]."))
		((long, nSeamSearches, 0, Attr::readonly, "Searches of the layers for seam pairs so far, one per step with :yref:`skin` 0 and one per rebuild of the candidate list otherwise [-]."))
		((int, nSeamCandidates, 0, Attr::readonly, "Candidate pairs in the seam's list in the last step, those within the skin (with :yref:`skin` 0, within contact distance) [-]."))
		((int, layerMask, 0, , "Spheres that may belong to a layer, ``groupMask & layerMask`` (0: the identifier's mask if it has one, otherwise every sphere) [-]."))
		((std::vector<int>, leftLayer, , Attr::readonly, "Ids of the left boundary layer coupled by contacts, the left side and the disks within :yref:`layerDepth` of it [-]."))
		((std::vector<int>, rightLayer, , Attr::readonly, "Ids of the right boundary layer coupled by contacts, the right side and the disks within :yref:`layerDepth` of it [-]."))
		((int, nSeamContacts, 0, Attr::readonly, "Contacts across the seam in the last step [-]."))
		((long, nLostContacts, 0, Attr::readonly, "Cumulative number of seam contacts dropped while touching because a disk left its layer, 0 while :yref:`layerDepth` is deep enough [-]."))
		((Vector3r, seamForce, Vector3r::Zero(), Attr::readonly, "Total force of the seam contacts on the left layer in the last step, the right layer getting the opposite [N]."))
		((Real, seamEnergy, 0, Attr::readonly, "Elastic energy stored in the seam contacts in the last step, the sum of kn un^2/2 + |Fs|^2/(2 ks) [J]."))
		((std::vector<Real>, seamHistory, , Attr::hidden, "The seam contacts' state written when the scene is saved, so that a resumed run keeps each contact's history, 10 numbers per contact: left and right id [-], normal x, y [-], tangential force x, y [N], kn, ks [N/m], tan(phi) [-] and overlap [m]."))
		((std::vector<int>, lastLeft, , Attr::hidden, "Left ids of the previous step, saved so that a resumed run continues exactly (a change re-bases targetWidth) [-]."))
		((std::vector<int>, lastRight, , Attr::hidden, "Right ids of the previous step [-]."))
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
