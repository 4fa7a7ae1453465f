// Layout check of the YADE classes the engines use, against the running YADE.
//
// The plugin is compiled against downloaded YADE headers and loaded into the installed YADE; a member at
// another offset in the runtime would be read and written silently wrong. The members are listed once, in
// AbiMembers.hpp. Each is written through YADE's own Python accessors, which are compiled into the runtime, and
// read back through this plugin's compiled layout (or the reverse); a difference is reported with the members'
// names.
//
// - scripts/setup runs the whole check right after the build (yade_ext/abi_probe.py, through
//   BoundaryIdentifier.abiProbe()), so that a skewed build fails the set-up.
// - The first time any of the engines acts (its first step; an identifier's first identification), once per
//   process, the members checked on the probe's own objects are checked again (about a millisecond): a YADE
//   upgraded or swapped under a built plugin stops the run with std::runtime_error naming the members, at that
//   and every later step. The members that need the current scene are left out there, since checking them adds
//   bodies to it.
#pragma once

#include <string>

namespace yade {
namespace ext {
	// The first-step check: throws std::runtime_error if the layout differs; the first call does it (it takes the GIL).
	void checkAbi();
	// The members the first-step check covers, as "Class.member, ..." (runs checkAbi).
	std::string abiCheckedMembers();
	// The whole check, every member of AbiMembers.hpp, as "Class.member, ..."; std::runtime_error naming the members
	// that differ. It adds bodies, an interaction and forces to the current scene and removes them again, so it needs
	// a scene without bodies (std::invalid_argument otherwise); the scene's engines are put back as they were.
	std::string abiProbe();
} // namespace ext
} // namespace yade
