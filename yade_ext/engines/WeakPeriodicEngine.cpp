#include "WeakPeriodicEngine.hpp"

#include "AbiCheck.hpp"
#include "EngineOrder.hpp"

#include <pkg/common/ElastMat.hpp>
#include <pkg/common/Sphere.hpp>

#include <algorithm>
#include <cmath>

namespace yade {

YADE_PLUGIN((WeakPeriodicEngine));
CREATE_LOGGER(WeakPeriodicEngine);

WeakPeriodicEngine::Settings WeakPeriodicEngine::settings() const
{
	return Settings { stiffness, maxStiffness, positionStiffness, period, layerDepth, skin, coupling, vertical, diagnosticPeriod };
}

void WeakPeriodicEngine::restore(const Settings& s)
{
	stiffness = s.stiffness, maxStiffness = s.maxStiffness, positionStiffness = s.positionStiffness, period = s.period;
	layerDepth = s.layerDepth, skin = s.skin, coupling = s.coupling, vertical = s.vertical, diagnosticPeriod = s.diagnosticPeriod;
}

std::set<std::string> WeakPeriodicEngine::Settings::changedFrom(const Settings& o) const
{
	auto                  same = [](Real a, Real b) { return a == b || (std::isnan(a) && std::isnan(b)); };
	std::set<std::string> c;
	if (!same(stiffness, o.stiffness)) c.insert("stiffness");
	if (!same(maxStiffness, o.maxStiffness)) c.insert("maxStiffness");
	if (!same(positionStiffness, o.positionStiffness)) c.insert("positionStiffness");
	if (!same(period, o.period)) c.insert("period");
	if (!same(layerDepth, o.layerDepth)) c.insert("layerDepth");
	if (!same(skin, o.skin)) c.insert("skin");
	if (coupling != o.coupling) c.insert("coupling");
	if (vertical != o.vertical) c.insert("vertical");
	if (diagnosticPeriod != o.diagnosticPeriod) c.insert("diagnosticPeriod");
	return c;
}

void WeakPeriodicEngine::checkSettings(const std::set<std::string>* changed) const
{
	using ext::g;
	// a rule is checked when one of its attributes changed (all rules when `changed` is null)
	auto involves = [&](std::initializer_list<const char*> names) {
		if (!changed) return true;
		for (const char* n : names)
			if (changed->count(n)) return true;
		return false;
	};
	if (involves({ "maxStiffness" }) && (!std::isfinite(maxStiffness) || maxStiffness <= 0))
		throw std::invalid_argument("WeakPeriodicEngine.maxStiffness: must be finite and > 0, got " + g(maxStiffness));
	if (involves({ "stiffness" }) && (!std::isfinite(stiffness) || stiffness < 0))
		throw std::invalid_argument("WeakPeriodicEngine.stiffness: must be finite and >= 0, got " + g(stiffness));
	if (involves({ "positionStiffness" }) && (!std::isfinite(positionStiffness) || positionStiffness < 0 || positionStiffness > 0.25))
		throw std::invalid_argument("WeakPeriodicEngine.positionStiffness: must be in [0, 0.25], got " + g(positionStiffness));
	if (involves({ "coupling" }) && coupling != "velocity" && coupling != "contact" && coupling != "contact+velocity")
		throw std::invalid_argument("WeakPeriodicEngine.coupling: must be 'velocity', 'contact' or 'contact+velocity', got '" + coupling + "'");
	if (involves({ "period" }) && !std::isnan(period) && (!std::isfinite(period) || period <= 0))
		throw std::invalid_argument("WeakPeriodicEngine.period: must be > 0 [m] or NaN (computed from the layers), got " + g(period));
	if (involves({ "layerDepth" }) && !std::isnan(layerDepth) && (!std::isfinite(layerDepth) || layerDepth < 0))
		throw std::invalid_argument("WeakPeriodicEngine.layerDepth: must be >= 0 [m] or NaN (2 largest diameters), got " + g(layerDepth));
	if (involves({ "diagnosticPeriod" }) && diagnosticPeriod < 1)
		throw std::invalid_argument("WeakPeriodicEngine.diagnosticPeriod: must be >= 1 [steps], got " + std::to_string(diagnosticPeriod));
	if (involves({ "skin" }) && !std::isnan(skin) && (!std::isfinite(skin) || skin < 0))
		throw std::invalid_argument("WeakPeriodicEngine.skin: must be >= 0 [m] or NaN (half the mean radius), got " + g(skin));
	if (involves({ "vertical", "coupling" }) && vertical && coupling == "contact")
		throw std::invalid_argument(
		        "WeakPeriodicEngine.vertical: applies to the velocity penalty, which coupling 'contact' does not have; use coupling "
		        "'contact+velocity' or vertical=False");
	if (involves({ "stiffness", "maxStiffness" }) && stiffness > maxStiffness)
		throw std::invalid_argument(
		        "WeakPeriodicEngine.stiffness: " + g(stiffness) + " exceeds maxStiffness " + g(maxStiffness)
		        + " (the measured stability limit of the explicit integrator)");
}

void WeakPeriodicEngine::checkBody(int id, const char* name) const
{
	if (id < 0 || !scene->bodies->exists(id))
		throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " id " + std::to_string(id) + " is not a body of the scene (deleted?)");
}

void WeakPeriodicEngine::gatherSide(
        const std::vector<int>& ids, const char* name, wpbc::Side& side, std::vector<double>& mass, std::vector<double>& xs, bool checkShapes)
{
	side.y.clear();
	side.v.clear();
	mass.clear();
	xs.clear();
	for (int id : ids) {
		checkBody(id, name);
		const shared_ptr<Body>& b = (*scene->bodies)[id];
		// a body keeps its shape: checked when the lists change, not every step
		if (checkShapes && !dynamic_cast<const Sphere*>(b->shape.get()))
			throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " id " + std::to_string(id) + " is not a sphere");
		const State& st = *b->state;
		if (!(st.mass > 0))
			throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " id " + std::to_string(id) + " has no mass (> 0 needed)");
		side.y.push_back(double(st.pos[1]));
		side.v.push_back(double(st.vel[0]));
		mass.push_back(double(st.mass));
		xs.push_back(double(st.pos[0]));
	}
}

void WeakPeriodicEngine::fillX(const std::vector<double>& xs, wpbc::Side& side, double offset)
{
	for (size_t i = 0; i < xs.size(); ++i)
		side.v[i] = xs[i] + offset;
}

void WeakPeriodicEngine::postLoad(WeakPeriodicEngine&)
{
	// only the rules of what changed are checked here (for a constructor, what it was given), and a refused
	// value is put back; the whole set is checked at the next step (an attribute may need another one that
	// is not set yet; WeakPeriodicEngine(stiffness=0.3, maxStiffness=0.5) is checked as a whole)
	const std::set<std::string> changed = settings().changedFrom(accepted);
	try {
		checkSettings(&changed);
	} catch (...) {
		restore(accepted);
		throw;
	}
	accepted      = settings();
	settingsFresh = false;
	mode          = coupling == "contact" ? Mode::contact : coupling == "velocity" ? Mode::velocity : Mode::both;
	if (!std::isnan(skin)) seam.setSkin(double(skin));
	// a loaded scene: restore the seam contacts' history written by preSave (10 numbers per contact)
	if (seamHistory.size() % 10 != 0)
		throw std::invalid_argument("WeakPeriodicEngine.seamHistory: " + std::to_string(seamHistory.size()) + " numbers, not a multiple of 10 (a damaged saved scene?)");
	if (!seamHistory.empty()) {
		std::vector<wpbc::SeamPairState> saved(seamHistory.size() / 10);
		for (size_t k = 0; k < saved.size(); ++k) {
			const Real* h = &seamHistory[10 * k];
			saved[k].left    = std::int64_t(h[0]);
			saved[k].right   = std::int64_t(h[1]);
			saved[k].nx      = double(h[2]);
			saved[k].ny      = double(h[3]);
			saved[k].fsx     = double(h[4]);
			saved[k].fsy     = double(h[5]);
			saved[k].kn      = double(h[6]);
			saved[k].ks      = double(h[7]);
			saved[k].tanPhi  = double(h[8]);
			saved[k].un      = double(h[9]);
		}
		seam.restore(saved);
		seamHistory.clear();
		seamL.clear(); // rebuilt from leftLayer/rightLayer at the next step
	}
}

void WeakPeriodicEngine::preSave(WeakPeriodicEngine&)
{
	seamHistory.clear();
	for (const wpbc::SeamPairState& p : seam.state())
		for (double v : { double(p.left), double(p.right), p.nx, p.ny, p.fsx, p.fsy, p.kn, p.ks, p.tanPhi, p.un })
			seamHistory.push_back(v);
}

boost::python::list WeakPeriodicEngine::seamContactsPy() const
{
	boost::python::list out;
	for (const wpbc::SeamPairState& p : seam.state())
		out.append(boost::python::make_tuple(int(p.left), int(p.right), p.un, p.kn * p.un, p.fsx, p.fsy));
	return out;
}

boost::python::list WeakPeriodicEngine::seamStatePy() const
{
	boost::python::list out;
	for (const wpbc::SeamPairState& p : seam.state())
		out.append(boost::python::make_tuple(int(p.left), int(p.right), p.nx, p.ny, p.fsx, p.fsy, p.kn, p.ks, p.tanPhi, p.un));
	return out;
}

void WeakPeriodicEngine::setSeamStatePy(const boost::python::list& pairs)
{
	namespace py = boost::python;
	std::vector<wpbc::SeamPairState> pairsRead;
	const long                       n = py::len(pairs);
	for (long k = 0; k < n; ++k) {
		const py::object t = pairs[k];
		if (py::len(t) != 10)
			throw std::invalid_argument("WeakPeriodicEngine.setSeamState: pair " + std::to_string(k) + " has " + std::to_string(py::len(t))
			                            + " values, 10 expected (left, right, nx, ny, fsx, fsy, kn, ks, tanPhi, overlap)");
		wpbc::SeamPairState p;
		p.left  = py::extract<long>(t[0]);
		p.right = py::extract<long>(t[1]);
		double v[8];
		for (int j = 0; j < 8; ++j) {
			v[j] = py::extract<double>(t[j + 2]);
			if (!std::isfinite(v[j])) throw std::invalid_argument("WeakPeriodicEngine.setSeamState: pair " + std::to_string(k) + " has a non-finite value");
		}
		for (std::int64_t id : { p.left, p.right })
			if (id < 0 || !scene->bodies->exists(Body::id_t(id)))
				throw std::invalid_argument("WeakPeriodicEngine.setSeamState: pair " + std::to_string(k) + ": body " + std::to_string(id) + " does not exist");
		if (p.left == p.right) throw std::invalid_argument("WeakPeriodicEngine.setSeamState: pair " + std::to_string(k) + " joins body " + std::to_string(p.left) + " with itself");
		if (!(v[4] > 0 && v[5] > 0)) throw std::invalid_argument("WeakPeriodicEngine.setSeamState: pair " + std::to_string(k) + ": kn and ks must be > 0");
		p.nx = v[0], p.ny = v[1], p.fsx = v[2], p.fsy = v[3], p.kn = v[4], p.ks = v[5], p.tanPhi = v[6], p.un = v[7];
		pairsRead.push_back(p);
	}
	seam.restore(pairsRead);
	layersIdentify = -2; // the layers are rebuilt at the next step, around the new pairs' disks
}

void WeakPeriodicEngine::measurePy()
{
	if (!scene || !diagnosticOnly() || lastLeft.size() < 2 || lastRight.size() < 2) return;
	// velocityPenalty checks every side id (gatherSide); there is no spring in this mode: the width only
	widthSpring(lastLeft, lastRight, false, velocityPenalty(lastLeft, lastRight, true));
	nLeft          = int(lastLeft.size());
	nRight         = int(lastRight.size());
	diagnosticIter = scene->iter;
}

void WeakPeriodicEngine::layerDisks(const std::vector<int>& ids, const char* name, std::vector<wpbc::SeamDisk>& out, std::vector<LayerRef>& refs) const
{
	out.clear();
	refs.clear();
	for (int id : ids) {
		if (id < 0 || !scene->bodies->exists(id))
			throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " layer id " + std::to_string(id) + " is not a body of the scene (deleted?)");
		const shared_ptr<Body>& b = (*scene->bodies)[id];
		const Sphere*           s = dynamic_cast<const Sphere*>(b->shape.get());
		const FrictMat*         m = dynamic_cast<const FrictMat*>(b->material.get());
		if (!s) throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " layer id " + std::to_string(id) + " is not a sphere");
		if (!m)
			throw std::invalid_argument(
			        std::string("WeakPeriodicEngine: ") + name + " layer id " + std::to_string(id)
			        + " has no FrictMat material (coupling 'contact' uses the FrictMat/FrictPhys contact law)");
		wpbc::SeamDisk d;
		d.id            = id;
		d.r             = double(s->radius);
		d.young         = double(m->young);
		d.poisson       = double(m->poisson);
		d.frictionAngle = double(m->frictionAngle);
		out.push_back(d);
		refs.push_back(LayerRef { b, b->state.get() });
	}
}

void WeakPeriodicEngine::readLayer(const std::vector<int>& ids, const char* name, std::vector<LayerRef>& refs, std::vector<wpbc::SeamDisk>& disks)
{
	// The states are read through the cached pointers; the loads of a stretch of disks are started first (a
	// layer's disks lie anywhere in memory: read one after the other, each waits for its own cache misses). A
	// long layer is read on YADE's OpenMP threads, each thread its own stretch (two static loops of the same
	// length share out the same stretches), so that their misses overlap too; the result is the serial one.
	const BodyContainer& bc = *scene->bodies;
	const size_t         nb = bc.size();
	const long           n  = long(ids.size());
	long                 deleted = n, other = n; // the first entry whose body was deleted / is another one (n: none)
#ifdef _OPENMP
#pragma omp parallel if (n >= 256) reduction(min : deleted, other)
#endif
	{
#ifdef _OPENMP
#pragma omp for schedule(static) nowait
#endif
		for (long k = 0; k < n; ++k) {
			if (size_t(ids[k]) < nb) __builtin_prefetch(&bc[ids[k]]); // the container's entry checked below
			__builtin_prefetch(refs[k].body.get());
			__builtin_prefetch(&refs[k].state->pos);
			__builtin_prefetch(&refs[k].state->angVel);
		}
#ifdef _OPENMP
#pragma omp for schedule(static) nowait
#endif
		for (long k = 0; k < n; ++k) {
			const int   id = ids[k];
			const Body* b  = size_t(id) < nb ? bc[id].get() : nullptr;
			if (!b) {
				deleted = std::min(deleted, k);
				continue;
			}
			if (b != refs[k].body.get() || b->state.get() != refs[k].state) {
				other = std::min(other, k);
				continue;
			}
			const State&    st = *refs[k].state;
			wpbc::SeamDisk& d  = disks[k];
			d.x                = double(st.pos[0]);
			d.y                = double(st.pos[1]);
			d.vx               = double(st.vel[0]);
			d.vy               = double(st.vel[1]);
			d.w                = double(st.angVel[2]);
		}
	}
	// as read in order: another body at an id, or a new state of a body, first: the layer's cache is built again
	// (which checks every id); a deleted body first: an error naming it
	if (other < deleted) {
		layerDisks(ids, name, disks, refs);
		return readLayer(ids, name, refs, disks);
	}
	if (deleted < n)
		throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " layer id " + std::to_string(ids[size_t(deleted)]) + " was deleted");
}

void WeakPeriodicEngine::buildLayers(const std::vector<int>& L, const std::vector<int>& R)
{
	const int msk = layerMask ? layerMask : identifier ? identifier->mask : 0;
	auto      point = [&](int id) {
                const Vector3r& p = (*scene->bodies)[id]->state->pos;
                wpbc::LayerPoint q;
                q.id = id, q.x = double(p[0]), q.y = double(p[1]);
                return q;
	};
	// the spheres that may join a layer, and the largest diameter among them and the sides
	std::vector<wpbc::LayerPoint> cand, left, right, ring;
	double                        dmax = 0, rsum = 0;
	for (const auto& b : *scene->bodies) {
		if (!b || (msk && !(b->groupMask & msk))) continue;
		const Sphere* s = dynamic_cast<const Sphere*>(b->shape.get());
		if (!s) continue;
		cand.push_back(point(int(b->getId())));
		dmax = std::max(dmax, 2 * double(s->radius));
		rsum += double(s->radius);
	}
	for (const auto& side : { std::make_pair(&L, &left), std::make_pair(&R, &right) })
		for (int id : *side.first) {
			checkBody(id, side.first == &L ? "left side" : "right side");
			if (const Sphere* s = dynamic_cast<const Sphere*>((*scene->bodies)[id]->shape.get())) dmax = std::max(dmax, 2 * double(s->radius));
			side.second->push_back(point(id));
		}
	wpbc::LayerSpec spec;
	spec.period = std::isnan(period) ? 0. : double(period);
	spec.depth  = std::isnan(layerDepth) ? 2 * dmax : double(layerDepth);
	spec.reach  = spec.depth;
	if (identifier) { // the ring: the contour, the spheres it excluded, and the detached ones within depth of the contour
		for (const std::vector<int>* ids : { &identifier->boundary, &identifier->excluded })
			for (int id : *ids)
				if (scene->bodies->exists(id)) ring.push_back(point(id));
		for (int id : identifier->detached) {
			if (!scene->bodies->exists(id)) continue;
			const wpbc::LayerPoint p = point(id);
			for (int c : identifier->boundary)
				if (scene->bodies->exists(c)) {
					const wpbc::LayerPoint q = point(c);
					if ((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) < spec.depth * spec.depth) {
						ring.push_back(p);
						break;
					}
				}
		}
	}
	std::vector<std::int64_t> keptL, keptR, outL, outR;
	for (const wpbc::SeamPairState& c : seam.state()) { // the disks of the pairs touching now stay in their layers
		if (scene->bodies->exists(Body::id_t(c.left))) keptL.push_back(c.left);
		if (scene->bodies->exists(Body::id_t(c.right))) keptR.push_back(c.right);
	}
	wpbc::seamLayers(cand, left, right, ring, keptL, keptR, spec, outL, outR);
	leftLayer.assign(outL.begin(), outL.end());
	rightLayer.assign(outR.begin(), outR.end());
	layerDisks(leftLayer, "left", seamL, refsL);
	layerDisks(rightLayer, "right", seamR, refsR);
	// the candidate list's skin: half the mean radius unless set
	const double meanR = cand.empty() ? 0.5 * dmax : rsum / double(cand.size());
	seam.setSkin(std::isnan(skin) ? 0.5 * meanR : double(skin));
}

void WeakPeriodicEngine::contactStep(bool sidesChanged, const std::vector<int>& L, const std::vector<int>& R)
{
	// rebuilt when the sides change and after every identification (the material moves on between them)
	const long nId = identifier ? identifier->nIdentify : 0;
	if (sidesChanged || leftLayer.empty() || rightLayer.empty() || nId != layersIdentify) {
		buildLayers(L, R);
		layersIdentify = nId;
	}
	else if (seamL.size() != leftLayer.size() || seamR.size() != rightLayer.size() || refsL.size() != leftLayer.size()
	         || refsR.size() != rightLayer.size()) { // after loading a scene
		layerDisks(leftLayer, "left", seamL, refsL);
		layerDisks(rightLayer, "right", seamR, refsR);
	}
	readLayer(leftLayer, "left", refsL, seamL);
	readLayer(rightLayer, "right", refsR, seamR);
	wpbc::SeamSummary sum;
	try {
		if (std::isnan(period)) {
			period = wpbc::touchingPeriod(seamL, seamR);
			LOG_INFO("WeakPeriodicEngine: period computed from the layers (images just touching): " << period << " m");
		}
		sum = seam.step(seamL, seamR, double(period), double(scene->dt), seamFL, seamFR);
	} catch (const std::invalid_argument& e) {
		throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + e.what());
	}
	// only the disks of the pairs in contact get a force (most of a layer touches no image)
	auto apply = [&](const std::vector<int>& ids, const std::vector<wpbc::SeamForce>& f) {
		for (size_t k = 0; k < ids.size(); ++k)
			if (f[k].fx != 0 || f[k].fy != 0 || f[k].t != 0) {
				scene->forces.addForce(ids[k], Vector3r(f[k].fx, f[k].fy, 0));
				scene->forces.addTorque(ids[k], Vector3r(0, 0, f[k].t));
			}
	};
	apply(leftLayer, seamFL);
	apply(rightLayer, seamFR);
	nSeamContacts   = int(sum.contacts);
	nSeamSearches   = long(seam.searches());
	nSeamCandidates = int(seam.candidates());
	nLostContacts += long(sum.lost);
	seamForce  = Vector3r(sum.fx, sum.fy, 0);
	seamEnergy = sum.elasticEnergy;
	if (scene->trackEnergy) scene->energy->add(seamEnergy, "seamElastic", seamEnergyIndex, /*reset*/ true);
}

namespace {
	// the first id found on both sides, or -1
	int sharedId(const std::vector<int>& a, const std::vector<int>& b)
	{
		std::vector<int> sa(a), sb(b), both;
		std::sort(sa.begin(), sa.end());
		std::sort(sb.begin(), sb.end());
		std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(both));
		return both.empty() ? -1 : both.front();
	}
}

void WeakPeriodicEngine::action()
{
	ext::checkAbi();
	if (!settingsFresh) { // the whole set, once after any change (and at the first step)
		checkSettings(nullptr);
		settingsFresh = true;
	}
	engineOrder.require(scene, this, "WeakPeriodicEngine");
	const bool              keep = keepPreviousSides();
	const std::vector<int>& L    = keep ? lastLeft : identifier ? identifier->left : leftIds;
	const std::vector<int>& R    = keep ? lastRight : identifier ? identifier->right : rightIds;
	const bool              sidesChanged = L != lastLeft || R != lastRight;
	// With contacts only (no velocity term, no position spring) the penalty and the width act on nothing: they
	// are measured every diagnosticPeriod steps and whenever the sides change, and this step adds no side force.
	const bool measure = !diagnosticOnly() || sidesChanged || diagnosticIter < 0 || scene->iter - diagnosticIter >= diagnosticPeriod
	        || scene->iter < diagnosticIter;
	bool springOn = false;
	if (measure) {
		springOn       = widthSpring(L, R, sidesChanged, velocityPenalty(L, R, sidesChanged));
		diagnosticIter = scene->iter;
	}
	if (contactTerm()) contactStep(sidesChanged, L, R);
	if (sidesChanged) {
		lastLeft  = L;
		lastRight = R;
	}
	lastWidth = width;
	if (!measure) return;
	if (!diagnosticOnly()) {
		for (size_t i = 0; i < L.size(); ++i)
			scene->forces.addForce(L[i], Vector3r(forceL[i] + (springOn ? forceLp[i] : 0.), vertical && velocityTerm() ? forceLy[i] : 0., 0.));
		for (size_t i = 0; i < R.size(); ++i)
			scene->forces.addForce(R[i], Vector3r(forceR[i] + (springOn ? forceRp[i] : 0.), vertical && velocityTerm() ? forceRy[i] : 0., 0.));
	}
	accountEnergy(L, R);
}

bool WeakPeriodicEngine::keepPreviousSides()
{
	// With an identifier, a re-identification may leave a side with fewer than 2 particles for a while
	// (a deforming assembly): the sides of the last step are kept then, and counted in nKeptSides.
	if (!identifier && (leftIds != lastLeft || rightIds != lastRight)) {
		const int both = sharedId(leftIds, rightIds);
		if (both >= 0)
			throw std::invalid_argument(
			        "WeakPeriodicEngine: body " + std::to_string(both) + " is in both leftIds and rightIds; a particle cannot be coupled with itself");
	}
	// an identification whose sides share a sphere (a contour one sphere thick somewhere) is not coupled: previous sides kept
	const bool sharedSides = identifier && identifier->left.size() >= 2 && identifier->right.size() >= 2
	        && (identifier->left != lastLeft || identifier->right != lastRight) && sharedId(identifier->left, identifier->right) >= 0;
	if (identifier && (identifier->left.size() < 2 || identifier->right.size() < 2 || sharedSides)) {
		if (lastLeft.size() < 2 || lastRight.size() < 2) {
			const std::string counts = std::to_string(identifier->left.size()) + "/" + std::to_string(identifier->right.size());
			if (identifier->status == "notRun")
				throw std::invalid_argument(
				        "WeakPeriodicEngine: the identifier has not run yet (status 'notRun'), so there are no sides to couple: run "
				        "identifier.identify(), or set its initRun=True, or place it before this engine with iterPeriod >= 1");
			if (identifier->status != "ok")
				throw std::invalid_argument(
				        "WeakPeriodicEngine: the first boundary identification failed (" + identifier->status + ", method "
				        + identifier->method + ", fallback '" + identifier->fallback + "'): there are no sides to couple (left/right "
				        + counts + " particles); choose a fallback method or another neighbourTolerance");
			if (sharedSides)
				throw std::invalid_argument(
				        "WeakPeriodicEngine: body " + std::to_string(sharedId(identifier->left, identifier->right))
				        + " is on both the identifier's left and right segments (segmentMode '" + identifier->segmentMode
				        + "'): the assembly is one sphere wide there, there are no two sides to couple");
			throw std::invalid_argument(
			        "WeakPeriodicEngine: the identifier's left/right segments have " + counts + " particles (segmentMode '"
			        + identifier->segmentMode + "'); at least 2 each are needed");
		}
		++nKeptSides;
		return true;
	}
	return false;
}

double WeakPeriodicEngine::velocityPenalty(const std::vector<int>& L, const std::vector<int>& R, bool sidesChanged)
{
	gatherSide(L, "left", sideL, massL, xL, sidesChanged);
	gatherSide(R, "right", sideR, massR, xR, sidesChanged);
	double msum = 0;
	for (double m : massL)
		msum += m;
	for (double m : massR)
		msum += m;
	const double meanMass = msum / double(massL.size() + massR.size());
	if (!(scene->dt > 0)) throw std::runtime_error("WeakPeriodicEngine: O.dt must be > 0");
	K = velocityTerm() ? stiffness * meanMass / scene->dt : 0; // with contacts only, evaluated for the mismatch
	wpbc::Evaluation ex;
	try {
		ex = penalty.evaluate(sideL, sideR, double(K), &forceL, &forceR);
	} catch (const std::invalid_argument& e) {
		throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + e.what());
	}
	// a diagnostic: the term structure changes slowly, so it is refreshed when the sides change and every 100 steps
	if (!velocityTerm()) lastStabilityBound = 0;
	else if (sidesChanged || scene->iter % 100 == 0) lastStabilityBound = penalty.stabilityBound(massL, massR, double(K), double(scene->dt));
	work               = ex.work;
	mismatch           = ex.mismatch;
	if (vertical && velocityTerm()) {
		for (size_t i = 0; i < L.size(); ++i)
			sideL.v[i] = double((*scene->bodies)[L[i]]->state->vel[1]);
		for (size_t i = 0; i < R.size(); ++i)
			sideR.v[i] = double((*scene->bodies)[R[i]]->state->vel[1]);
		const wpbc::Evaluation ey = penalty.reevaluate(sideL, sideR, double(K), &forceLy, &forceRy);
		work += ey.work;
		mismatch = std::sqrt(ex.mismatch * ex.mismatch + ey.mismatch * ey.mismatch); // RMS of |v - v~| over both components
	}
	return msum;
}

bool WeakPeriodicEngine::widthSpring(const std::vector<int>& L, const std::vector<int>& R, bool sidesChanged, double msum)
{
	// Width between the boundary lines: with x positions as the coupled quantity, the residuals are
	// r = -w on the left terms and r = +w on the right terms, so w = (mean r_right - mean r_left) / 2.
	// The optional position term is a spring on that mean width, E = 1/2 k (w - W0)^2: one global mode,
	// like a cell of fixed width, not a spring per particle (which would fight every rough boundary).
	fillX(xL, sideL, 0.);
	fillX(xR, sideR, 0.);
	const wpbc::Evaluation ep = penalty.reevaluate(sideL, sideR, 0., nullptr, nullptr);
	width                     = 0.5 * (ep.meanResidualRight - ep.meanResidualLeft);
	springEnergy              = 0;
	const bool springOn       = positionStiffness > 0;
	if (springOn) {
		if (!std::isfinite(targetWidth)) targetWidth = width;
		// when the sides change (re-identification), the measured width jumps although nothing moved:
		// shift the target by that jump so that the spring does not kick
		else if (std::isfinite(lastWidth) && sidesChanged)
			targetWidth += width - lastWidth;
		const double kSpring = double(positionStiffness) * msum / double(scene->dt * scene->dt);
		const double err     = double(width - targetWidth);
		penalty.weightedGradient(-0.5 / double(L.size()), 0.5 / double(R.size()), forceLp, forceRp); // dw/dx
		for (double& f : forceLp)
			f *= -kSpring * err;
		for (double& f : forceRp)
			f *= -kSpring * err;
		springEnergy = 0.5 * kSpring * err * err;
		if (scene->trackEnergy) scene->energy->add(springEnergy, "weakPeriodicSpring", springEnergyIndex, /*reset*/ true);
	}
	return springOn;
}

void WeakPeriodicEngine::accountEnergy(const std::vector<int>& L, const std::vector<int>& R)
{
	nLeft           = int(L.size());
	nRight          = int(R.size());
	// Energy the coupling forces remove over this step under YADE's leapfrog update v' = v + F dt / m:
	// -sum F.(v + v')/2 dt = 2 W dt - sum F^2 dt^2 / (2 m) (exact when they are the only forces).
	double f2m = 0;
	for (size_t i = 0; i < L.size(); ++i)
		f2m += (forceL[i] * forceL[i] + (vertical && velocityTerm() ? forceLy[i] * forceLy[i] : 0.)) / massL[i];
	for (size_t i = 0; i < R.size(); ++i)
		f2m += (forceR[i] * forceR[i] + (vertical && velocityTerm() ? forceRy[i] * forceRy[i] : 0.)) / massR[i];
	dissipatedPower = 2 * work - 0.5 * f2m * double(scene->dt);
	dissipatedEnergy += dissipatedPower * scene->dt;
	if (scene->trackEnergy) scene->energy->add(dissipatedPower * scene->dt, "weakPeriodic", energyIndex, /*reset*/ false);
	if (lastStabilityBound > 2) {
		++nUnstableSteps;
		if (!warnedUnstable) {
			LOG_WARN("WeakPeriodicEngine: stability bound dt*lambda_max = " << lastStabilityBound << " > 2: the coupling may be unstable; consider a smaller stiffness (" << stiffness << ")");
			warnedUnstable = true;
		}
	}
}

} // namespace yade
