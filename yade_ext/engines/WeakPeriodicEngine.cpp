#include "WeakPeriodicEngine.hpp"

#include <pkg/common/Sphere.hpp>

#include <cmath>

namespace yade {

YADE_PLUGIN((WeakPeriodicEngine));
CREATE_LOGGER(WeakPeriodicEngine);

void WeakPeriodicEngine::checkSettings() const
{
	if (!std::isfinite(maxStiffness) || maxStiffness <= 0)
		throw std::invalid_argument("WeakPeriodicEngine.maxStiffness: must be finite and > 0, got " + std::to_string(maxStiffness));
	if (!std::isfinite(stiffness) || stiffness < 0)
		throw std::invalid_argument("WeakPeriodicEngine.stiffness: must be finite and >= 0, got " + std::to_string(stiffness));
	if (!std::isfinite(positionStiffness) || positionStiffness < 0 || positionStiffness > 0.25)
		throw std::invalid_argument("WeakPeriodicEngine.positionStiffness: must be in [0, 0.25], got " + std::to_string(positionStiffness));
	if (stiffness > maxStiffness)
		throw std::invalid_argument(
		        "WeakPeriodicEngine.stiffness: " + std::to_string(stiffness) + " exceeds maxStiffness " + std::to_string(maxStiffness)
		        + " (the measured stability limit of the explicit integrator)");
}

void WeakPeriodicEngine::gatherSide(
        const std::vector<int>& ids, const char* name, wpbc::Side& side, std::vector<double>& mass, std::vector<double>& xs, bool checkShapes)
{
	side.y.clear();
	side.v.clear();
	mass.clear();
	xs.clear();
	for (int id : ids) {
		if (id < 0 || !scene->bodies->exists(id))
			throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + name + " id " + std::to_string(id) + " is not a body of the scene (deleted?)");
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

void WeakPeriodicEngine::action()
{
	checkSettings();
	// With an identifier, a re-identification may leave a side with fewer than 2 particles for a while
	// (a deforming assembly): the sides of the last step are kept then, and counted in nKeptSides.
	bool keep = false;
	if (identifier && (identifier->left.size() < 2 || identifier->right.size() < 2)) {
		if (lastLeft.size() < 2 || lastRight.size() < 2)
			throw std::invalid_argument(
			        "WeakPeriodicEngine: the identifier's left/right segments have " + std::to_string(identifier->left.size()) + "/"
			        + std::to_string(identifier->right.size()) + " particles (status '" + identifier->status
			        + "'); at least 2 each are needed (run identifier.identify() or set its initRun=True)");
		keep = true;
		++nKeptSides;
	}
	const std::vector<int>& L = keep ? lastLeft : identifier ? identifier->left : leftIds;
	const std::vector<int>& R = keep ? lastRight : identifier ? identifier->right : rightIds;
	const bool sidesChanged = L != lastLeft || R != lastRight;
	gatherSide(L, "left", sideL, massL, xL, sidesChanged);
	gatherSide(R, "right", sideR, massR, xR, sidesChanged);
	double msum = 0;
	for (double m : massL)
		msum += m;
	for (double m : massR)
		msum += m;
	const double meanMass = msum / double(massL.size() + massR.size());
	if (!(scene->dt > 0)) throw std::runtime_error("WeakPeriodicEngine: O.dt must be > 0");
	K = stiffness * meanMass / scene->dt;
	wpbc::Evaluation ex;
	try {
		ex = coupling.evaluate(sideL, sideR, double(K), &forceL, &forceR);
	} catch (const std::invalid_argument& e) {
		throw std::invalid_argument(std::string("WeakPeriodicEngine: ") + e.what());
	}
	// a diagnostic: the term structure changes slowly, so it is refreshed when the sides change and every 100 steps
	if (sidesChanged || scene->iter % 100 == 0) lastStabilityBound = coupling.stabilityBound(massL, massR, double(K), double(scene->dt));
	work               = ex.work;
	mismatch           = ex.mismatch;
	if (vertical) {
		for (size_t i = 0; i < L.size(); ++i)
			sideL.v[i] = double((*scene->bodies)[L[i]]->state->vel[1]);
		for (size_t i = 0; i < R.size(); ++i)
			sideR.v[i] = double((*scene->bodies)[R[i]]->state->vel[1]);
		work += coupling.reevaluate(sideL, sideR, double(K), &forceLy, &forceRy).work;
	}
	// Width between the boundary lines: with x positions as the coupled quantity, the residuals are
	// r = -w on the left terms and r = +w on the right terms, so w = (mean r_right - mean r_left) / 2.
	// The optional position term is a spring on that mean width, E = 1/2 k (w - W0)^2: one global mode,
	// like a cell of fixed width, not a spring per particle (which would fight every rough boundary).
	fillX(xL, sideL, 0.);
	fillX(xR, sideR, 0.);
	const wpbc::Evaluation ep = coupling.reevaluate(sideL, sideR, 0., nullptr, nullptr);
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
		coupling.weightedGradient(-0.5 / double(L.size()), 0.5 / double(R.size()), forceLp, forceRp); // dw/dx
		for (double& f : forceLp)
			f *= -kSpring * err;
		for (double& f : forceRp)
			f *= -kSpring * err;
		springEnergy = 0.5 * kSpring * err * err;
		if (scene->trackEnergy) scene->energy->add(springEnergy, "weakPeriodicSpring", springEnergyIndex, /*reset*/ true);
	}
	if (sidesChanged) {
		lastLeft  = L;
		lastRight = R;
	}
	lastWidth = width;
	for (size_t i = 0; i < L.size(); ++i)
		scene->forces.addForce(L[i], Vector3r(forceL[i] + (springOn ? forceLp[i] : 0.), vertical ? forceLy[i] : 0., 0.));
	for (size_t i = 0; i < R.size(); ++i)
		scene->forces.addForce(R[i], Vector3r(forceR[i] + (springOn ? forceRp[i] : 0.), vertical ? forceRy[i] : 0., 0.));
	nLeft           = int(L.size());
	nRight          = int(R.size());
	// Energy the coupling forces remove over this step under YADE's leapfrog update v' = v + F dt / m:
	// -sum F.(v + v')/2 dt = 2 W dt - sum F^2 dt^2 / (2 m) (exact when they are the only forces).
	double f2m = 0;
	for (size_t i = 0; i < L.size(); ++i)
		f2m += (forceL[i] * forceL[i] + (vertical ? forceLy[i] * forceLy[i] : 0.)) / massL[i];
	for (size_t i = 0; i < R.size(); ++i)
		f2m += (forceR[i] * forceR[i] + (vertical ? forceRy[i] * forceRy[i] : 0.)) / massR[i];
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
