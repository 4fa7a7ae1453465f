#include "BoundaryPressure.hpp"

#include "../core/contour.hpp"
#include "AbiCheck.hpp"
#include "EngineOrder.hpp"

#include <core/Omega.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/common/Sphere.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace yade {

using ext::g;

YADE_PLUGIN((BoundaryPressure));
CREATE_LOGGER(BoundaryPressure);

namespace {
	// the band of |pressure| * thickness / (young * 2 * meanRadius) that unitsChecked holds the pressure to: about the
	// mean overlap over a diameter, 2 p / young, for YADE's linear law kn = young * R (studies/dem/units.py gives why)
	constexpr double kRatioLow = 1e-4, kRatioHigh = 1e-2;

	// per segment code + 1 (none, left, bottom, right, top): loaded by these segments?
	std::vector<char> loadedCodes(const std::vector<std::string>& segments)
	{
		std::vector<char> loaded(bnd::kSegments + 1, 0);
		for (const std::string& s : segments) {
			if (s == "all") loaded.assign(bnd::kSegments + 1, 1);
			if (s == "left") loaded[bnd::kLeft + 1] = 1;
			if (s == "bottom") loaded[bnd::kBottom + 1] = 1;
			if (s == "right") loaded[bnd::kRight + 1] = 1;
			if (s == "top") loaded[bnd::kTop + 1] = 1;
		}
		return loaded;
	}
} // namespace

std::set<std::string> BoundaryPressure::changedSettings() const
{
	auto                  same = [](Real a, Real b) { return a == b || (std::isnan(a) && std::isnan(b)); };
	std::set<std::string> c;
	if (!same(pressure, acceptedPressure)) c.insert("pressure");
	if (!same(thickness, acceptedThickness)) c.insert("thickness");
	if (segments != acceptedSegments) c.insert("segments");
	if (unitsChecked != acceptedUnitsChecked) c.insert("unitsChecked");
	return c;
}

void BoundaryPressure::checkSettings(const std::set<std::string>* changed) const
{
	if (!changed) {
		checkSettings();
		return;
	}
	// each attribute's own rule; the whole set at the first step after a change
	if (changed->count("pressure") && !std::isfinite(pressure))
		throw std::invalid_argument("BoundaryPressure.pressure: must be finite [Pa], got " + g(double(pressure)));
	if (changed->count("thickness") && (!std::isfinite(thickness) || thickness <= 0))
		throw std::invalid_argument("BoundaryPressure.thickness: must be > 0 [m] (the out-of-plane thickness of the 2D assembly), got " + g(double(thickness)));
	if (changed->count("thickness")) checkThickness();
	if (changed->count("segments")) checkSegments();
	// the ratio depends on all four; the current scene, as identify() from Python uses (empty while a scene loads)
	if (changed->count("pressure") || changed->count("thickness") || changed->count("segments") || changed->count("unitsChecked"))
		checkUnits(Omega::instance().getScene().get());
}

void BoundaryPressure::checkSettings() const
{
	if (!std::isfinite(pressure)) throw std::invalid_argument("BoundaryPressure.pressure: must be finite [Pa], got " + g(double(pressure)));
	if (!std::isfinite(thickness) || thickness <= 0)
		throw std::invalid_argument("BoundaryPressure.thickness: must be > 0 [m] (the out-of-plane thickness of the 2D assembly), got " + g(double(thickness)));
	checkSegments();
}

void BoundaryPressure::checkSegments() const
{
	if (segments.empty()) throw std::invalid_argument("BoundaryPressure.segments: empty; use ['all'] or any of 'left', 'bottom', 'right', 'top'");
	for (const std::string& s : segments)
		if (s != "all" && s != "left" && s != "bottom" && s != "right" && s != "top")
			throw std::invalid_argument("BoundaryPressure.segments: unknown segment '" + s + "' (allowed: 'all', 'left', 'bottom', 'right', 'top')");
	if (segments.size() > 1)
		for (const std::string& s : segments)
			if (s == "all") throw std::invalid_argument("BoundaryPressure.segments: 'all' cannot be combined with other segments");
}

void BoundaryPressure::checkThickness() const
{
	// a thickness in millimetres given as metres passes every other check and drives the contour at absurd velocities
	if (!identifier) return;
	const double meanR = double(identifier->meanRadius), t = double(thickness);
	if (std::isfinite(meanR) && meanR > 0 && t > 10 * meanR)
		throw std::invalid_argument(
		        "BoundaryPressure.thickness: " + g(t) + " m is " + g(t / meanR) + " mean radii of the identifier's spheres (mean radius " + g(meanR)
		        + " m), more than 10: probably millimetres given as metres. thickness is in metres; the mean diameter is a common choice (here "
		        + g(2 * meanR) + " m)");
}

void BoundaryPressure::checkUnits(const Scene* scene) const
{
	// a pressure in kPa given as Pa (100 for 1e5) passes every other check and loads the contour a thousand times too
	// little: the packing never settles. Checked once the identifier has run (its mean radius, its contour), as the thickness is
	if (!unitsChecked || pressure == 0 || !identifier || !scene || !std::isfinite(pressure) || !std::isfinite(thickness) || !(thickness > 0)) return;
	const double meanR = double(identifier->meanRadius);
	if (!std::isfinite(meanR) || !(meanR > 0)) return;
	const std::vector<int>& ids  = identifier->boundary;
	const std::vector<int>& code = identifier->segmentOf;
	const std::vector<char> loadedCode = loadedCodes(segments);
	double                  youngMin = NaN, youngMax = NaN;
	for (size_t k = 0; k < ids.size() && k < code.size(); ++k) {
		const int c = code[k];
		if (c < -1 || c >= bnd::kSegments || !loadedCode[size_t(c + 1)] || !scene->bodies->exists(ids[k])) continue;
		const shared_ptr<Body>& b = (*scene->bodies)[ids[k]];
		const ElastMat*         m = dynamic_cast<const ElastMat*>(b->material.get());
		if (!m || !dynamic_cast<const Sphere*>(b->shape.get())) continue; // no young: not checked
		const double young = double(m->young);
		youngMin           = std::isnan(youngMin) ? young : std::min(youngMin, young);
		youngMax           = std::isnan(youngMax) ? young : std::max(youngMax, young);
	}
	if (std::isnan(youngMin)) return;
	const double p = double(pressure), scale = std::abs(p) * double(thickness) / (2 * meanR);
	const double low = scale / youngMax, high = scale / youngMin; // both ends of the contour's young
	if (low >= kRatioLow && high <= kRatioHigh) return;
	const bool        tooHigh = !(high <= kRatioHigh);
	const double      ratio   = tooHigh ? high : low, young = tooHigh ? youngMin : youngMax;
	const std::string youngs  = youngMin == youngMax ? "young " + g(young) + " Pa" : std::string("the contour's ") + (tooHigh ? "smallest" : "largest") + " young, " + g(young) + " Pa";
	throw std::invalid_argument(
	        "BoundaryPressure.pressure: " + g(p) + " Pa gives |pressure|*thickness/(young*2*meanRadius) = " + g(ratio) + " (" + youngs + ", thickness "
	        + g(double(thickness)) + " m, mean radius " + g(meanR) + " m), outside [" + g(kRatioLow) + ", " + g(kRatioHigh)
	        + "]: probably in other units (pressure and young are in Pa: 100 kPa is 1e5); if meant, set unitsChecked=False");
}

void BoundaryPressure::checkResultant()
{
	// loads on part of the contour do not cancel: what is left accelerates the whole assembly unless driven or
	// fixed bodies hold it (platens); say so once, count every identification
	const double scale = std::abs(double(pressure * thickness)) * double(loadedLength);
	const double f     = double(totalForce.norm());
	if (!(f > 1e-6 * scale)) return;
	if (++nUnbalancedIdentifications > 1) return;
	std::string names;
	for (const std::string& s : segments)
		names += (names.empty() ? "'" : ", '") + s + "'";
	lastWarning = "BoundaryPressure: the loads on segments [" + names + "] have a resultant of (" + g(double(totalForce[0])) + ", "
	        + g(double(totalForce[1])) + ") N, |F| = " + g(f) + " N (" + g(f / scale) + " of pressure*thickness*loadedLength) at iteration "
	        + std::to_string(scene->iter) + ", the first step after an identification or a change of segments: unless driven or fixed bodies hold it, it accelerates the whole assembly. Load the whole contour (segments=['all']), "
	        "or balance it with driven or fixed bodies (platens, walls). nUnbalancedIdentifications counts such identifications; this warning is logged once";
	LOG_WARN(lastWarning);
}

void BoundaryPressure::emptyPeriod(long steps, long iterPeriod)
{
	// a contour identified before the bodies were added (or with empty segments) loads nothing, with status 'ok'
	unloadedRun = 0;
	if (++nEmptyPeriods > 1) return;
	const std::vector<int>& ids = identifier->boundary;
	std::string             why;
	if (ids.empty() && identifier->status == "ok")
		why = "it found no spheres when it last ran (or its mask selects none): if the bodies were added after that, identify again "
		      "(identifier.identify()) or give the identifier a shorter iterPeriod";
	else if (ids.empty())
		why = "its last identification failed (status '" + identifier->status + "') and kept no boundary (keepOnFailure=False)";
	else
		why = "none of its " + std::to_string(ids.size()) + " contour entries is in the loaded segments with a body that exists: check segments "
		      "against the identifier's left, bottom, right and top";
	const std::string which = iterPeriod > 0 ? "a whole identifier period, iterPeriod " + std::to_string(iterPeriod) : "since the previous identification";
	lastWarning = "BoundaryPressure: nothing was loaded for " + std::to_string(steps) + " steps (" + which + "), up to iteration "
	        + std::to_string(scene->iter) + ": the identifier holds " + std::to_string(ids.size()) + " contour entries; " + why
	        + ". nEmptyPeriods counts such periods; this warning is logged once";
	LOG_WARN(lastWarning);
}

void BoundaryPressure::postLoad(BoundaryPressure&)
{
	// the rules of what changed (for a constructor, what it was given); a refused value is put back
	const std::set<std::string> changed = changedSettings();
	try {
		checkSettings(&changed);
	} catch (...) {
		pressure = acceptedPressure, thickness = acceptedThickness, segments = acceptedSegments, unitsChecked = acceptedUnitsChecked;
		throw;
	}
	acceptedPressure = pressure, acceptedThickness = thickness, acceptedSegments = segments, acceptedUnitsChecked = unitsChecked;
}

void BoundaryPressure::parseSegments()
{
	loaded          = loadedCodes(segments);
	checkedSegments = segments;
}

void BoundaryPressure::action()
{
	ext::checkAbi();
	if (!identifier) throw std::invalid_argument("BoundaryPressure.identifier: not set (a BoundaryIdentifier is required)");
	engineOrder.require(scene, this, "BoundaryPressure");
	const std::vector<int>& ids = identifier->boundary;
	// settings set from Python were checked by postLoad, but a refused value stays set; the identifier's mean
	// radius and the contour's spheres change only at an identification
	const bool fresh = identifier->nIdentify != seenIdentify || (seenIdentifier && identifier.get() != seenIdentifier);
	const long previousIdentify = seenIdentify;
	const bool newLoads = fresh || checkedSegments != segments; // check the resultant of this step's loads
	if (newLoads || !(pressure == checkedPressure) || !(thickness == checkedThickness) || int(unitsChecked) != checkedUnitsChecked) {
		checkSettings();
		checkThickness();
		checkUnits(scene);
		parseSegments();
		checkedPressure     = pressure;
		checkedThickness    = thickness;
		checkedUnitsChecked = int(unitsChecked);
		seenIdentifier   = identifier.get();
		seenIdentify     = identifier->nIdentify;
	}
	if (ids.empty() && identifier->status == "notRun")
		throw std::invalid_argument(
		        "BoundaryPressure: the identifier has not run yet (status 'notRun'), so there is no contour to load: run identifier.identify(), "
		        "or set its initRun=True and place it before this engine");
	if (fresh) {
		// an identifier without an iterPeriod: the whole time since its previous identification loaded nothing
		if (identifier->iterPeriod <= 0 && previousIdentify >= 0 && stepsSinceIdentification > 0 && unloadedRun >= stepsSinceIdentification)
			emptyPeriod(stepsSinceIdentification, 0);
		stepsSinceIdentification = 0;
	}
	++stepsSinceIdentification;
	totalForce   = Vector3r::Zero();
	nLoaded      = 0;
	loadedLength = 0;
	if (ids.empty()) ++nUnloadedSteps;
	else
		load(newLoads);
	if (nLoaded > 0) unloadedRun = 0;
	else if (++unloadedRun >= identifier->iterPeriod && identifier->iterPeriod > 0)
		emptyPeriod(unloadedRun, identifier->iterPeriod);
}

void BoundaryPressure::load(bool newLoads)
{
	const std::vector<int>& ids  = identifier->boundary;
	const std::vector<int>& code = identifier->segmentOf;
	if (code.size() != ids.size()) throw std::logic_error("BoundaryPressure: the identifier's segmentOf does not match its boundary");
	// current centres; an erased body is left out of the polygon until the next identification
	x.clear();
	y.clear();
	std::vector<int>& live = liveIds;
	std::vector<int>& liveCode = liveCodes;
	live.clear();
	liveCode.clear();
	for (size_t k = 0; k < ids.size(); ++k) {
		if (!scene->bodies->exists(ids[k])) continue;
		const Vector3r& p = (*scene->bodies)[ids[k]]->state->pos;
		x.push_back(double(p[0]));
		y.push_back(double(p[1]));
		live.push_back(ids[k]);
		liveCode.push_back(code[k]);
	}
	const double pt = double(pressure * thickness);
	for (size_t k = 0; k < live.size(); ++k) {
		const int c = liveCode[k];
		if (c < -1 || c >= bnd::kSegments || !loaded[size_t(c + 1)]) continue;
		double ax, ay;
		bnd::loadVector(x, y, k, ax, ay);
		const Vector3r f(-pt * ax, -pt * ay, 0);
		scene->forces.addForce(live[k], f);
		totalForce += f;
		loadedLength += std::hypot(ax, ay);
		++nLoaded;
	}
	if (newLoads && nLoaded > 0) checkResultant();
}

} // namespace yade
