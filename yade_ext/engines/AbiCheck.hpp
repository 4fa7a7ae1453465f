// Layout check of the YADE classes the engines use, against the running YADE.
//
// The plugin is compiled against downloaded YADE headers and loaded into the installed YADE; a member at
// another offset in the runtime would be read and written silently wrong. Once per process, at the first
// step of any of the engines, every member the engines read or write (State, Body, Shape, Material,
// Interaction, Scene, Cell, Engine, PeriodicEngine, EnergyTracker) is written through YADE's own Python accessors, which are
// compiled into the runtime, and read back through this plugin's compiled layout. A mismatch throws
// std::runtime_error naming the member, at that and every later step.
#pragma once

#include <string>

namespace yade {
namespace ext {
	// Throws std::runtime_error if the layout differs; the first call does the check (it takes the GIL).
	void checkAbi();
	// The members checked, as "Class.member" (for the docs and the tests).
	std::string abiCheckedMembers();
} // namespace ext
} // namespace yade
