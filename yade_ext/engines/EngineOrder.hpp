// Shared check of the engines that add forces: they must run before NewtonIntegrator.
#pragma once

#include <core/Engine.hpp>
#include <core/Scene.hpp>

#include <stdexcept>
#include <string>

namespace yade {

// Throws std::runtime_error when `self` is in scene->engines after a NewtonIntegrator: the forces it adds
// would be reset at the start of the next step before any integrator used them. An engine run outside
// O.engines (called by hand) is not checked.
inline void requireBeforeNewton(const Scene* scene, const Engine* self, const std::string& name)
{
	if (!scene) return;
	bool newtonSeen = false;
	for (const auto& e : scene->engines) {
		if (e.get() == self) {
			if (newtonSeen)
				throw std::runtime_error(
				        name + " is after NewtonIntegrator in O.engines: the forces it adds would be reset before they move anything. "
				               "Place it after InteractionLoop and before NewtonIntegrator");
			return;
		}
		if (e && e->getClassName() == "NewtonIntegrator") newtonSeen = true;
	}
}

} // namespace yade
