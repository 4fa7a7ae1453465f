// Shared check of the engines that add forces: they must run after ForceResetter and InteractionLoop (when
// the scene has them) and before NewtonIntegrator.
#pragma once

#include <core/Engine.hpp>
#include <core/Scene.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace yade {

// Throws std::runtime_error when `self` is in scene->engines after a NewtonIntegrator (the forces it adds
// would be reset at the start of the next step before any integrator used them), or before a ForceResetter
// or an InteractionLoop that the list holds (the resetter would erase them; the contact loop would run on
// positions this engine did not see). An engine run outside
// O.engines (called by hand) is not checked. The engines' class names are compared only when the engine
// list has changed since the last check (another engine at some place), so that a step costs a few pointer
// comparisons and no string work or allocation.
class EngineOrderCheck {
	std::vector<const Engine*> seen;

	bool unchanged(const Scene* scene) const
	{
		if (scene->engines.size() != seen.size()) return false;
		for (size_t k = 0; k < seen.size(); ++k)
			if (scene->engines[k].get() != seen[k]) return false;
		return true;
	}

public:
	void require(const Scene* scene, const Engine* self, const char* name)
	{
		if (!scene || unchanged(scene)) return;
		bool newtonSeen = false, selfSeen = false;
		for (const auto& e : scene->engines) {
			if (e.get() == self) {
				if (newtonSeen)
					throw std::runtime_error(
					        std::string(name) + " is after NewtonIntegrator in O.engines: the forces it adds would be reset before "
					        "they move anything. Place it after InteractionLoop and before NewtonIntegrator");
				selfSeen = true;
				continue;
			}
			if (!e) continue;
			const std::string cls = e->getClassName();
			if (cls == "NewtonIntegrator") newtonSeen = true;
			if (selfSeen && (cls == "ForceResetter" || cls == "InteractionLoop"))
				throw std::runtime_error(
				        std::string(name) + " is before " + cls + " in O.engines: "
				        + (cls == "ForceResetter" ? "the forces it adds would be erased before they move anything"
				                                  : "its forces would not see this step's contacts")
				        + ". Place it after InteractionLoop and before NewtonIntegrator");
		}
		seen.clear();
		for (const auto& e : scene->engines)
			seen.push_back(e.get());
	}
};

} // namespace yade
