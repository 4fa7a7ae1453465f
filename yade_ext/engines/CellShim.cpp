// ABI shim, compiled only when the downloaded headers are newer than the installed YADE runtime
// (CMake checks that Cell.hpp declares the method and libyade.so does not export it).
//
// Newer headers declare Cell::bodyFluctuationVelPy and reference it from the inline
// Cell::pyRegisterClass; every TU including Scene.hpp then needs the symbol at dlopen time, and the
// packaged 2023.02a libyade.so does not have it. This definition follows the header's own inline
// bodyFluctuationVel (velocity minus the mean field velocity at the body's position).
#include <core/Body.hpp>
#include <core/Cell.hpp>
#include <core/State.hpp>

namespace yade {
Vector3r Cell::bodyFluctuationVelPy(const shared_ptr<Body>& b)
{
	if (!b) return Vector3r::Zero();
	return bodyFluctuationVel(b->state->pos, b->state->vel, prevVelGrad);
}
} // namespace yade
