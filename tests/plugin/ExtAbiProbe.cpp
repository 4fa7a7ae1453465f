// Test-only YADE plugin (libyade_ext_probe.so, loaded by the test prefix only, never by scripts/yade-ext):
// an engine that reads one body's state as a plugin compiled against the fetched headers sees it, and adds a
// known force, inside a running simulation. It complements the layout probe of the product plugin
// (yade_ext/engines/AbiCheck.cpp, over the members of AbiMembers.hpp) with an end-to-end run: a wrong compile
// define shifts members, and the YADE tests see it as a value that differs from what Python set
// (tests/yade/test_abi.py; test_reliability.py gives it a body that does not exist).
#include <core/GlobalEngine.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Sphere.hpp>

#include <limits>
#include <stdexcept>
#include <string>

namespace yade {

class ExtAbiProbe : public GlobalEngine {
public:
	void action() override
	{
		if (!scene->bodies->exists(id)) throw std::invalid_argument("ExtAbiProbe.id: no body " + std::to_string(id));
		const shared_ptr<Body>& b = (*scene->bodies)[id];
		readPos                   = b->state->pos;
		readVel                   = b->state->vel;
		readMass                  = b->state->mass;
		const Sphere* s           = dynamic_cast<const Sphere*>(b->shape.get());
		readRadius                = s ? s->radius : std::numeric_limits<Real>::quiet_NaN();
		readIter                  = scene->iter;
		readDt                    = scene->dt;
		scene->forces.addForce(id, force);
	}
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(ExtAbiProbe, GlobalEngine,
		"Test-only ABI probe of the yade_ext build: each step, reads body :yref:`ExtAbiProbe.id` as compiled here and adds :yref:`ExtAbiProbe.force` to it; tests compare what it read with what Python set.",
		((int, id, 0, , "Body id to read [-]."))
		((Vector3r, force, Vector3r::Zero(), , "Force added to the body each step [N]."))
		((Vector3r, readPos, Vector3r::Zero(), Attr::readonly, "Position read [m]."))
		((Vector3r, readVel, Vector3r::Zero(), Attr::readonly, "Velocity read [m/s]."))
		((Real, readMass, 0, Attr::readonly, "Mass read [kg]."))
		((Real, readRadius, 0, Attr::readonly, "Sphere radius read [m] (NaN if not a sphere)."))
		((long, readIter, -1, Attr::readonly, "Scene iteration read [-]."))
		((Real, readDt, 0, Attr::readonly, "Scene time step read [s]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(ExtAbiProbe);

YADE_PLUGIN((ExtAbiProbe));

} // namespace yade
