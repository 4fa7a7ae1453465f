// A uniform pressure on the contour found by BoundaryIdentifier (a flexible membrane in 2D).
#pragma once

#include <core/GlobalEngine.hpp>
#include <core/Scene.hpp>

#include "BoundaryIdentifier.hpp"
#include "EngineOrder.hpp"
#include "Format.hpp"

#include <set>

namespace yade {

class BoundaryPressure : public GlobalEngine {
	std::vector<double> x, y;         // current centres of the contour entries (buffer)
	std::vector<char>   loaded;       // per segment code + 1 (none, left, bottom, right, top): loaded?
	std::vector<std::string> checkedSegments; // the segments value `loaded` was built from
	std::vector<int>    liveIds, liveCodes;   // contour entries whose bodies exist (buffer)
	EngineOrderCheck    engineOrder;
	Real                checkedPressure = NaN, checkedThickness = NaN; // the values checkSettings last accepted
	const BoundaryIdentifier* seenIdentifier = nullptr;              // the identifier of seenIdentify (null after a load)
	void                parseSegments();
	void                checkThickness() const; // against the identifier's mean radius, once it is known
	void                checkResultant();       // after an identification: counts and warns about a non-zero resultant
	void                load(bool newLoads);    // the loads of this step, on a non-empty contour
	void                emptyPeriod(long steps, long iterPeriod); // counts and warns about a period with nothing loaded (iterPeriod 0: between identifications)

public:
	void action() override;
	void checkSettings() const; // the whole set
	void checkSegments() const;
	void checkSettings(const std::set<std::string>* changed) const; // the rules of the changed attributes (null: all)
	std::set<std::string> changedSettings() const; // against the last accepted values
	Real                     acceptedPressure = 0, acceptedThickness = 0; // the last accepted values (the defaults, set in the constructor)
	std::vector<std::string> acceptedSegments;
	void postLoad(BoundaryPressure&);
	DECLARE_LOGGER;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(BoundaryPressure, GlobalEngine,
		"Uniform pressure on the boundary found by a :yref:`BoundaryIdentifier` (2D): the flexible membrane of a biaxial test, or "
		"a confining pressure on a free packing. Each step, contour entry k of a loaded segment receives the force "
		"-:yref:`pressure` * :yref:`thickness` * a_k, a_k = 1/2 rot(p[k+1] - p[k-1]) from the *current* centres of its two "
		"contour neighbours (rot(x, y) = (y, -x), outward for the counter-clockwise contour): the pressure on the polygon of "
		"centres, each edge's share split half to each end. At an identification this is exactly -p t weights[k] normals[k] of the "
		"identifier; between identifications the load follows the contour spheres as they move. Loading the whole contour "
		"(``segments=['all']``) puts no resultant force on the assembly (the a_k of a closed polygon sum to zero) and, in static "
		"equilibrium, an internal Love-Weber stress of -p times the identity over the polygon's area times the thickness. Loads on "
		"some segments only generally have a resultant [N], which accelerates the whole assembly unless driven or fixed bodies "
		"(platens) hold it: after each identification where it exceeds 1e-6 of |p| t :yref:`loadedLength`, "
		":yref:`nUnbalancedIdentifications` counts it, and the first time a warning is logged (and kept in :yref:`lastWarning`).\n\n"
		"Between identifications only the spheres of the last contour are loaded: a sphere that becomes exposed is loaded from the "
		"next identification on (its neighbours on the contour carry the pressure meanwhile, the polygon spanning it), and one that "
		"goes inside keeps its load until then; choose the identifier's iterPeriod short against the time the contour takes to "
		"change by one sphere. A contour entry whose body has been erased is skipped, with its neighbours' loads computed from the "
		"remaining positions, until the next identification. While the identifier holds no boundary (a failed identification with "
		"keepOnFailure=False) nothing is loaded and :yref:`nUnloadedSteps` counts the steps. When nothing is loaded for a whole "
		"identifier period (identifier.iterPeriod consecutive steps, or, for an identifier without an iterPeriod, all the steps between "
		"two identifications), for example because the "
		"contour was identified before the bodies were added, :yref:`nEmptyPeriods` counts it and the first time a warning is "
		"logged (and kept in :yref:`lastWarning`). Runs every step; place it after "
		"InteractionLoop and before NewtonIntegrator (it raises otherwise). Cost O(B) for B contour entries.\n\n"
		"A :yref:`thickness` above 10 mean radii of the identifier's spheres (:yref:`BoundaryIdentifier.meanRadius`) is refused "
		"(ValueError, from the constructor or setter once the identifier has run, otherwise at the first step): it is almost "
		"always a value in millimetres given for a scene in metres, and would drive the contour at absurd velocities.",
		((shared_ptr<BoundaryIdentifier>, identifier, , , "The BoundaryIdentifier whose contour is loaded (required)."))
		((Real, pressure, 0, Attr::triggerPostLoad, "Pressure on the contour [Pa]; > 0 pushes inwards (compression), < 0 pulls outwards."))
		((Real, thickness, 0, Attr::triggerPostLoad, "Out-of-plane thickness of the 2D assembly [m], > 0: the force per unit contour length is pressure * thickness. Use the thickness the scene's stresses are referred to (e.g. the mean diameter). A thickness above 10 mean radii of the identifier's spheres is refused (ValueError): it is almost always millimetres given as metres."))
		((std::vector<std::string>, segments, std::vector<std::string>({ "all" }), Attr::triggerPostLoad, "Which entries are loaded: ``['all']`` (every contour entry, including those in no segment) or any of ``'left'``, ``'bottom'``, ``'right'``, ``'top'`` (the identifier's :yref:`segmentOf`; with ``segmentMode='drivenLayers'`` and platens as the driven bodies, ``['left', 'right']`` is a lateral membrane)."))
		((Vector3r, totalForce, Vector3r::Zero(), Attr::readonly, "Sum of the forces applied in the last step [N]; zero for the whole closed contour."))
		((int, nLoaded, 0, Attr::readonly, "Contour entries loaded in the last step [-]."))
		((Real, loadedLength, 0, Attr::readonly, "Sum of |a_k| over the loaded entries in the last step [m]."))
		((long, nUnloadedSteps, 0, Attr::readonly, "Steps in which the identifier held no boundary and nothing was loaded [-]."))
		((long, nUnbalancedIdentifications, 0, Attr::readonly, "Identifications (or changes of :yref:`segments`) after which the resultant of the loads, :yref:`totalForce` of the first step after it, exceeded 1e-6 of |pressure| * thickness * loadedLength [-]: loads on part of the contour that do not cancel, which accelerate the whole assembly unless driven or fixed bodies hold it. The first one is logged as a warning (once per engine) and kept in :yref:`lastWarning`."))
		((std::string, lastWarning, "", Attr::readonly, "Text of the last warning this engine logged (each kind is logged once per engine); empty if none."))
		((long, nEmptyPeriods, 0, Attr::readonly, "Periods in which nothing was loaded (:yref:`nLoaded` 0 in every step) [-]: identifier.iterPeriod consecutive steps when the identifier has an iterPeriod, otherwise all the steps between two identifications; for example a contour identified before the bodies were added. The first one is logged as a warning (once per engine) and kept in :yref:`lastWarning`. (:yref:`nUnloadedSteps` counts single steps, and only those where the identifier held no boundary.)"))
		((long, stepsSinceIdentification, 0, Attr::hidden, "Steps of this engine since it saw the last identification (saved for an exact resume)."))
		((long, unloadedRun, 0, Attr::hidden, "Consecutive steps with nothing loaded, since the last loaded step or counted empty period (saved for an exact resume)."))
		((long, seenIdentify, -1, Attr::hidden, "The identifier's nIdentify when this engine last saw a new identification (saved, so that a resumed run does not take the current one for new)."))
		, /*ctor*/ acceptedPressure = pressure; acceptedThickness = thickness; acceptedSegments = segments;
		, /*py*/
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(BoundaryPressure);

} // namespace yade
