#include "BoundaryIdentifier.hpp"

#include "AbiCheck.hpp"

#include "../core/contour.hpp"

#include <core/Omega.hpp>
#include <pkg/common/Sphere.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace yade {

YADE_PLUGIN((BoundaryIdentifier));

void BoundaryIdentifier::checkSettings() const
{
	auto known = [](const std::string& m) { return m == "mostRight" || m == "smallestDeviation"; };
	if (!known(method))
		throw std::invalid_argument("BoundaryIdentifier.method: unknown method '" + method + "' (allowed: 'mostRight', 'smallestDeviation')");
	if (!fallback.empty() && !known(fallback))
		throw std::invalid_argument("BoundaryIdentifier.fallback: unknown method '" + fallback + "' (allowed: '', 'mostRight', 'smallestDeviation')");
	if (!fallback.empty() && fallback == method)
		throw std::invalid_argument("BoundaryIdentifier.fallback: must differ from method ('" + method + "'), or be ''");
	if (segmentMode != "corners" && segmentMode != "drivenLayers")
		throw std::invalid_argument("BoundaryIdentifier.segmentMode: must be 'corners' or 'drivenLayers', got '" + segmentMode + "'");
	if (segmentMode == "drivenLayers" && (topMask == 0 || bottomMask == 0 || (topMask & bottomMask)))
		throw std::invalid_argument(
		        "BoundaryIdentifier.topMask, bottomMask: segmentMode 'drivenLayers' needs two non-zero, disjoint masks (the driven layers' groupMask bits), got "
		        + std::to_string(topMask) + " and " + std::to_string(bottomMask));
	if (!std::isfinite(neighbourTolerance) || neighbourTolerance < 0)
		throw std::invalid_argument("BoundaryIdentifier.neighbourTolerance: must be finite and >= 0 [m], got " + ext::g(neighbourTolerance));
	if (!std::isnan(relativeTolerance) && (!std::isfinite(relativeTolerance) || relativeTolerance < 0))
		throw std::invalid_argument("BoundaryIdentifier.relativeTolerance: must be finite and >= 0 [-] or NaN (unused), got " + ext::g(relativeTolerance));
	if (!std::isnan(relativeTolerance) && neighbourTolerance != 0)
		throw std::invalid_argument(
		        "BoundaryIdentifier: set neighbourTolerance (absolute, m) or relativeTolerance (x mean radius), not both (got "
		        + ext::g(neighbourTolerance) + " m and " + ext::g(relativeTolerance) + ")");
	if (!std::isfinite(moveTrigger) || moveTrigger < 0)
		throw std::invalid_argument("BoundaryIdentifier.moveTrigger: must be finite and >= 0 [-] (0: off), got " + ext::g(moveTrigger));
	if (moveReference != "absolute" && moveReference != "neighbours")
		throw std::invalid_argument("BoundaryIdentifier.moveReference: must be 'absolute' or 'neighbours', got '" + moveReference + "'");
	if (moveCheckPeriod < 1)
		throw std::invalid_argument("BoundaryIdentifier.moveCheckPeriod: must be >= 1 [steps], got " + std::to_string(moveCheckPeriod));
	if (!(moveFraction >= 0 && moveFraction < 1))
		throw std::invalid_argument("BoundaryIdentifier.moveFraction: must be in [0, 1) [-] (0: any one entry), got " + ext::g(moveFraction));
	if (maxPairsPerSphere < 1)
		throw std::invalid_argument("BoundaryIdentifier.maxPairsPerSphere: must be >= 1, got " + std::to_string(maxPairsPerSphere));
}

BoundaryIdentifier::Settings BoundaryIdentifier::settings() const
{
	return Settings { method, fallback, segmentMode, topMask, bottomMask, neighbourTolerance, relativeTolerance, maxPairsPerSphere, moveTrigger, moveReference, moveCheckPeriod, moveFraction };
}

void BoundaryIdentifier::restore(const Settings& s)
{
	method = s.method, fallback = s.fallback, segmentMode = s.segmentMode, topMask = s.topMask, bottomMask = s.bottomMask;
	neighbourTolerance = s.neighbourTolerance, relativeTolerance = s.relativeTolerance, maxPairsPerSphere = s.maxPairsPerSphere;
	moveTrigger = s.moveTrigger, moveReference = s.moveReference, moveCheckPeriod = s.moveCheckPeriod, moveFraction = s.moveFraction;
}

std::string BoundaryIdentifier::abiMembersPy() { return ext::abiCheckedMembers(); }

std::string BoundaryIdentifier::abiProbePy() { return ext::abiProbe(); }

void BoundaryIdentifier::postLoad(BoundaryIdentifier&)
{
	try {
		checkSettings();
	} catch (...) {
		restore(accepted);
		throw;
	}
	accepted = settings();
	parseModes();
}

void BoundaryIdentifier::parseModes()
{
	modes.method       = bnd::parseMethod(method);
	modes.useFallback  = !fallback.empty();
	modes.fallback     = modes.useFallback ? bnd::parseMethod(fallback) : modes.method;
	modes.drivenLayers = segmentMode == "drivenLayers";
	modes.relativeMove = moveReference == "neighbours";
}

bool BoundaryIdentifier::isActivated()
{
	if (iterPeriod < 0 || virtPeriod < 0 || realPeriod < 0)
		throw std::invalid_argument(
		        "BoundaryIdentifier: iterPeriod, virtPeriod and realPeriod must be >= 0 (got " + std::to_string(iterPeriod) + ", "
		        + ext::g(double(virtPeriod)) + ", " + ext::g(double(realPeriod)) + ")");
	if (iterPeriod == 0 && virtPeriod == 0 && realPeriod == 0 && !initRun && moveTrigger == 0)
		throw std::invalid_argument(
		        "BoundaryIdentifier is in O.engines with no period (iterPeriod, virtPeriod and realPeriod all 0): it would never run. "
		        "Set iterPeriod (e.g. 50 steps), or initRun=True to identify once at the first step, or take it out of O.engines and call identify()");
	// with the move trigger, action() decides (a move, or the period), so that YADE's engine timing, which charges
	// an engine that does not run to the next one that does, counts the check's cost here
	if (moveTrigger > 0) return true;
	return PeriodicEngine::isActivated();
}

void BoundaryIdentifier::action()
{
	if (moveTrigger > 0) {
		if (scene->iter % moveCheckPeriod == 0 && boundaryMoved()) {
			// identified now; the period restarts here, as if PeriodicEngine had fired
			iterLast = scene->iter;
			virtLast = scene->time;
			realLast = getClock();
			++nDone;
			++nMoveTriggered;
		} else if (!PeriodicEngine::isActivated())
			return;
	}
	identify();
}

bool BoundaryIdentifier::boundaryMoved() const
{
	const size_t n = triggerIds.size();
	if (n == 0 || n != triggerPoints.size())
		return !boundary.empty(); // an identification made before the trigger was on (or a mangled save): identify
	const auto& bodies = *scene->bodies;
	// entry k's displacement since the last identification, each id read once per call; false: its body is gone,
	// which counts as a move
	auto moved = [&](size_t k, double& dx, double& dy) {
		if (!bodies.exists(triggerIds[k])) return false;
		const Vector3r& p = bodies[triggerIds[k]]->state->pos;
		dx                = double(p[0] - triggerPoints[k][0]);
		dy                = double(p[1] - triggerPoints[k][1]);
		return true;
	};
	// triggered once more than `allowed` entries have moved past their threshold (0: any one)
	const size_t allowed = size_t(double(moveFraction) * double(n));
	size_t       past    = 0;
	double       dx, dy;
	if (!modes.relativeMove || n < 2) {
		for (size_t k = 0; k < n; ++k) {
			if (!moved(k, dx, dy)) return true;
			if (dx * dx + dy * dy > double(triggerPoints[k][2]) && ++past > allowed) return true;
		}
		return false;
	}
	// each entry's move against the next one's along the contour: a translation moves both alike
	double dx0, dy0;
	if (!moved(0, dx0, dy0)) return true;
	double px = dx0, py = dy0;
	for (size_t k = 1; k <= n; ++k) {
		if (k < n) {
			if (!moved(k, dx, dy)) return true;
		} else
			dx = dx0, dy = dy0;
		const double rx = dx - px, ry = dy - py;
		if (rx * rx + ry * ry > double(triggerPoints[k - 1][2]) && ++past > allowed) return true;
		px = dx, py = dy;
	}
	return false;
}

double BoundaryIdentifier::effectiveTolerance(double meanRadius) const
{
	return std::isnan(relativeTolerance) ? double(neighbourTolerance) : double(relativeTolerance) * meanRadius;
}

void BoundaryIdentifier::clearGeometry()
{
	normals.clear();
	weights.clear();
	segmentOf.clear();
	segmentStart.assign(bnd::kSegments, -1);
	segmentEnd.assign(bnd::kSegments, -1);
	area      = 0;
	perimeter = 0;
}

void BoundaryIdentifier::updateGeometry(const std::vector<std::int32_t>& contour, const std::vector<std::int8_t>& code)
{
	std::vector<double> x, y;
	x.reserve(contour.size());
	y.reserve(contour.size());
	for (auto i : contour) {
		x.push_back(disks.x[size_t(i)]);
		y.push_back(disks.y[size_t(i)]);
	}
	const bnd::ContourGeometry g = bnd::contourGeometry(x, y);
	normals.resize(contour.size());
	weights.resize(contour.size());
	for (size_t k = 0; k < contour.size(); ++k) {
		normals[k] = Vector3r(g.nx[k], g.ny[k], 0);
		weights[k] = g.weight[k];
	}
	area      = g.area;
	perimeter = g.perimeter;
	segmentOf.assign(code.begin(), code.end());
	int start[bnd::kSegments], end[bnd::kSegments];
	bnd::segmentRanges(code, start, end);
	segmentStart.assign(start, start + bnd::kSegments);
	segmentEnd.assign(end, end + bnd::kSegments);
}

void BoundaryIdentifier::gather()
{
	disks.x.clear();
	disks.y.clear();
	disks.r.clear();
	bodyOf.clear();
	double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin, rmin = zmin;
	for (const auto& b : *scene->bodies) {
		if (!b || !b->shape || (mask != 0 && !(b->groupMask & mask))) continue;
		const Sphere* s = dynamic_cast<const Sphere*>(b->shape.get());
		if (!s) continue;
		if (!(s->radius > 0) || !std::isfinite(double(s->radius)))
			throw std::invalid_argument("BoundaryIdentifier: sphere " + std::to_string(b->getId()) + " has radius " + ext::g(double(s->radius))
			                            + " m; every sphere needs a finite radius > 0");
		const Vector3r& p = b->state->pos;
		disks.x.push_back(double(p[0]));
		disks.y.push_back(double(p[1]));
		disks.r.push_back(double(s->radius));
		bodyOf.push_back(b->getId());
		zmin = std::min(zmin, double(p[2]));
		zmax = std::max(zmax, double(p[2]));
		rmin = std::min(rmin, double(s->radius));
	}
	// the walk uses x and y only: a scene spread in z would give a silently wrong boundary
	if (disks.size() > 1 && zmax - zmin > 0.5 * rmin)
		throw std::invalid_argument(
		        "BoundaryIdentifier: the spheres are not in one x-y plane: z ranges over " + ext::g(zmax - zmin)
		        + " m, more than half the smallest radius (" + ext::g(rmin) + " m); this engine is 2D (keep z fixed, e.g. blockedDOFs='zXY')");
}

std::vector<int> BoundaryIdentifier::toIds(const std::vector<std::int32_t>& idx) const
{
	std::vector<int> ids;
	ids.reserve(idx.size());
	for (auto i : idx)
		ids.push_back(int(bodyOf[size_t(i)]));
	return ids;
}

void BoundaryIdentifier::identify()
{
	ext::checkAbi();
	if (!scene) throw std::runtime_error("BoundaryIdentifier.identify: no scene");
	gather();
	bnd::Options opt;  // the settings were checked and parsed when they were set (postLoad)
	opt.method             = modes.method;
	opt.useFallback        = modes.useFallback;
	opt.fallback           = modes.fallback;
	double meanR = 0;
	for (double r : disks.r)
		meanR += r;
	meanR                  = disks.size() ? meanR / double(disks.size()) : 0.;
	meanRadius             = meanR;
	opt.neighbourTolerance = effectiveTolerance(meanR);
	opt.maxNeighbourPairs  = size_t(maxPairsPerSphere) * std::max<size_t>(disks.size(), 1);
	// a tolerance in radii given as metres passes every check of the walk and returns the convex hull as ok
	if (std::isfinite(meanR) && meanR > 0 && opt.neighbourTolerance > 10 * meanR)
		throw std::invalid_argument(
		        "BoundaryIdentifier: the neighbour tolerance " + ext::g(opt.neighbourTolerance) + " m is "
		        + ext::g(opt.neighbourTolerance / meanR) + " mean radii (mean radius " + ext::g(meanR)
		        + " m), more than 10: the contour would be close to the convex hull. neighbourTolerance is in metres; for a "
		        "tolerance in radii set relativeTolerance (and neighbourTolerance=0)");
	tolerance = opt.neighbourTolerance;
	bnd::Result res;
	try {
		res = bnd::identify(disks, opt);
	} catch (const bnd::BadParticle& e) {
		// name the body, not the internal index
		throw std::invalid_argument("BoundaryIdentifier: body " + std::to_string(bodyOf[e.index]) + " " + e.problem);
	} catch (const bnd::TooManyPairs& e) {
		throw std::invalid_argument(std::string("BoundaryIdentifier: ") + e.what() + " (cap: maxPairsPerSphere = " + std::to_string(maxPairsPerSphere) + ")");
	} catch (const std::invalid_argument& e) {
		const std::string msg = e.what();
		throw std::invalid_argument("BoundaryIdentifier: " + msg + " (spheres considered: " + std::to_string(disks.size()) + ")");
	}
	++nIdentify;
	if (res.fallbackUsed) ++nFallback;
	failureCount.resize(bnd::kFailureKinds, 0);
	++failureCount[size_t(res.primaryFailure)];
	const bool logIt = res.primaryFailure != bnd::Failure::none;
	nNeighbourPairs = long(res.neighbourPairs);
	status          = bnd::failureName(res.failure);
	primaryStatus   = bnd::failureName(res.primaryFailure);
	usedMethod      = bnd::methodName(res.usedMethod);
	detached        = toIds(res.detached);
	excluded        = toIds(res.excluded);
	if (res.failure == bnd::Failure::none) {
		keptPrevious = false;
		failedContour.clear();
		boundary = toIds(res.contour);
		left     = toIds(res.segments.left);
		bottom   = toIds(res.segments.bottom);
		right    = toIds(res.segments.right);
		top      = toIds(res.segments.top);
		if (moveExcluded && !res.excluded.empty()) {
			const size_t moved = bnd::relocateExcluded(disks, res.excluded, res.contour);
			nMoved += long(moved);
			for (auto i : res.excluded) {
				Vector3r& p = (*scene->bodies)[bodyOf[size_t(i)]]->state->pos;
				p[0]        = disks.x[size_t(i)];
				p[1]        = disks.y[size_t(i)];
			}
		}
		if (modes.drivenLayers) drivenSegments(res.contour);
		else
			updateGeometry(res.contour, res.segments.code);
	} else {
		failedContour = toIds(res.contour);
		keptPrevious  = keepOnFailure && !boundary.empty();
		if (!keptPrevious) {
			clearGeometry();
			boundary.clear();
			left.clear();
			bottom.clear();
			right.clear();
			top.clear();
		}
	}
	// the positions the move trigger compares with
	triggerIds.clear();
	triggerPoints.clear();
	if (moveTrigger > 0)
		for (int id : boundary)
			if (scene->bodies->exists(id)) {
				const Body&   b = *(*scene->bodies)[id];
				const Sphere* s = dynamic_cast<const Sphere*>(b.shape.get());
				const Real    d = moveTrigger * (s ? s->radius : Real(0));
				triggerIds.push_back(id);
				triggerPoints.push_back(Vector3r(b.state->pos[0], b.state->pos[1], d * d));
			}
	if (logIt) {
		logIter.push_back(int(scene->iter));
		logPrimary.push_back(primaryStatus);
		logStatus.push_back(status);
		logMethod.push_back(usedMethod);
		logKept.push_back(keptPrevious ? 1 : 0);
	}
}

void BoundaryIdentifier::drivenSegments(const std::vector<std::int32_t>& contourIdx)
{
	marks.assign(boundary.size(), '.');
	for (size_t k = 0; k < boundary.size(); ++k) {
		const shared_ptr<Body>& b = (*scene->bodies)[boundary[k]];
		for (const auto& kv : b->intrs) {
			if (!kv.second || !kv.second->isReal() || !scene->bodies->exists(kv.first)) continue;
			const int gm = (*scene->bodies)[kv.first]->groupMask;
			if (gm & topMask) {
				marks[k] = 'T';
				break;
			}
			if (gm & bottomMask) marks[k] = 'B';
		}
	}
	std::vector<std::int32_t> contour(boundary.begin(), boundary.end()), l, r;
	std::vector<std::int8_t>  code;
	bnd::drivenSides(contour, marks, l, r, &code);
	updateGeometry(contourIdx, code);
	left.assign(l.begin(), l.end());
	right.assign(r.begin(), r.end());
	top.clear();
	bottom.clear();
	for (size_t k = 0; k < boundary.size(); ++k) {
		std::vector<int>& seg = marks[k] == 'T' ? top : bottom;
		if (marks[k] != '.' && std::find(seg.begin(), seg.end(), boundary[k]) == seg.end()) seg.push_back(boundary[k]);
	}
}

void BoundaryIdentifier::identifyPy()
{
	scene = Omega::instance().getScene().get();
	identify();
}

boost::python::dict BoundaryIdentifier::failureCountsPy() const
{
	boost::python::dict d;
	const auto          names = bnd::failureNames();
	for (size_t k = 0; k < names.size(); ++k)
		d[names[k]] = (k < failureCount.size()) ? failureCount[k] : 0;
	return d;
}

boost::python::list BoundaryIdentifier::failureLogPy() const
{
	boost::python::list out;
	for (size_t k = 0; k < logIter.size(); ++k) {
		boost::python::dict d;
		d["iter"]          = logIter[k];
		d["primaryStatus"] = logPrimary[k];
		d["status"]        = logStatus[k];
		d["usedMethod"]    = logMethod[k];
		d["keptPrevious"]  = logKept[k];
		out.append(d);
	}
	return out;
}

} // namespace yade
