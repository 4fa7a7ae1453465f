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
	int                 checkedUnitsChecked = -1;                         // and unitsChecked's (-1: none yet)
	const BoundaryIdentifier* seenIdentifier = nullptr;              // the identifier of seenIdentify (null after a load)
	void                parseSegments();
	void                checkThickness() const; // against the identifier's mean radius, once it is known
	void                checkUnits(const Scene* scene) const; // pressure against the loaded spheres' young, once the identifier has run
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
	bool                     acceptedUnitsChecked = true;
	std::vector<std::string> acceptedSegments;
	void postLoad(BoundaryPressure&);
	DECLARE_LOGGER;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(BoundaryPressure, GlobalEngine,
		"Uniform pressure on the contour that a :yref:`BoundaryIdentifier` finds in 2D, the flexible membrane of a biaxial test or a confining pressure on a free packing (no equation of the paper: it loads the boundary of section 2): each step, each entry k of a loaded segment gets the force -:yref:`pressure` * :yref:`thickness` * a_k, a_k = 1/2 rot(p[k+1] - p[k-1]) from the current centres of its two contour neighbours and rot(x, y) = (y, -x), which is the pressure on the polygon of centres with each edge's share split half to each end; it runs every step, after InteractionLoop and before NewtonIntegrator in O.engines (it raises otherwise); docs/boundary-pressure.md gives the details: the loads between identifications, the resultant of a partial load, and the warnings.",
		((shared_ptr<BoundaryIdentifier>, identifier, , , "The BoundaryIdentifier whose contour is loaded (required) [-]."))
		((Real, pressure, 0, Attr::triggerPostLoad, "Pressure on the contour, > 0 pushing inwards (compression) and < 0 pulling outwards, 0 or in the band of :yref:`unitsChecked` relative to the loaded spheres' young [Pa]."))
		((Real, thickness, 0, Attr::triggerPostLoad, "Out-of-plane thickness of the 2D assembly that the scene's stresses refer to (the force per unit contour length is pressure * thickness), > 0 and at most 10 mean radii of the identifier's spheres [m]."))
		((std::vector<std::string>, segments, std::vector<std::string>({ "all" }), Attr::triggerPostLoad, "Which entries are loaded: ``['all']`` (every contour entry, those in no segment included) or any of ``'left'``, ``'bottom'``, ``'right'``, ``'top'`` (the identifier's :yref:`segmentOf<BoundaryIdentifier.segmentOf>`) [-]."))
		((bool, unitsChecked, true, Attr::triggerPostLoad, "Refuse a pressure whose ratio |pressure| * thickness / (young * 2 * meanRadius) to the loaded spheres' young is outside [1e-4, 1e-2], probably in other units (false: take it as given) [-]."))
		((Vector3r, totalForce, Vector3r::Zero(), Attr::readonly, "Sum of the forces applied in the last step, zero for the whole closed contour [N]."))
		((int, nLoaded, 0, Attr::readonly, "Contour entries loaded in the last step [-]."))
		((Real, loadedLength, 0, Attr::readonly, "Sum of |a_k| over the entries loaded in the last step [m]."))
		((long, nUnloadedSteps, 0, Attr::readonly, "Steps in which the identifier held no boundary and nothing was loaded [-]."))
		((long, nUnbalancedIdentifications, 0, Attr::readonly, "Identifications, or changes of :yref:`segments`, after which the resultant of the loads exceeded 1e-6 of |pressure| * thickness * loadedLength, the first one logged as a warning [-]."))
		((std::string, lastWarning, "", Attr::readonly, "Text of the last warning this engine logged, each kind once per engine (empty if none) [-]."))
		((long, nEmptyPeriods, 0, Attr::readonly, "Identifier periods in which no step loaded anything: iterPeriod consecutive steps, or for an identifier without an iterPeriod all the steps between two identifications, the first one logged as a warning [-]."))
		((long, stepsSinceIdentification, 0, Attr::hidden, "Steps of this engine since it saw the last identification, saved for an exact resume [-]."))
		((long, unloadedRun, 0, Attr::hidden, "Consecutive steps with nothing loaded since the last loaded step or counted empty period, saved for an exact resume [-]."))
		((long, seenIdentify, -1, Attr::hidden, "The identifier's nIdentify when this engine last saw a new identification, saved so that a resumed run does not take the current one for new [-]."))
		, /*ctor*/ acceptedPressure = pressure; acceptedThickness = thickness; acceptedSegments = segments; acceptedUnitsChecked = unitsChecked;
		, /*py*/
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(BoundaryPressure);

} // namespace yade
