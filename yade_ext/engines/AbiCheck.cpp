#include "AbiCheck.hpp"

#include <core/Body.hpp>
#include <core/Cell.hpp>
#include <core/EnergyTracker.hpp>
#include <core/Interaction.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <lib/pyutil/gil.hpp>
#include <pkg/common/PeriodicEngines.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/common/Sphere.hpp>

#include <atomic>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace yade {
namespace ext {
	namespace {
		namespace py = boost::python;

		struct Probe {
			std::vector<std::string> checked, wrong;
			template <class A, class B> void same(const char* member, const A& compiled, const B& runtime)
			{
				checked.push_back(member);
				if (!(compiled == runtime)) wrong.push_back(member);
			}
		};

		std::string runProbe(Probe& p)
		{
			py::object w   = py::import("yade.wrapper");
			py::object V3  = py::import("yade").attr("Vector3");
			py::object M3  = py::import("yade").attr("Matrix3");
			py::object st  = w.attr("State")();
			st.attr("pos") = V3(1.25, -2.5, 3.75);
			st.attr("vel") = V3(-0.5, 0.75, 1.5);
			st.attr("angVel") = V3(2.5, -3.25, 4.5);
			st.attr("mass")   = 7.5;
			st.attr("blockedDOFs") = "xZ";
			const shared_ptr<State> s = py::extract<shared_ptr<State>>(st);
			p.same("State.pos", s->pos, Vector3r(1.25, -2.5, 3.75));
			p.same("State.vel", s->vel, Vector3r(-0.5, 0.75, 1.5));
			p.same("State.angVel", s->angVel, Vector3r(2.5, -3.25, 4.5));
			p.same("State.mass", s->mass, Real(7.5));
			p.same("State.blockedDOFs", unsigned(s->blockedDOFs), unsigned(State::DOF_X | State::DOF_RZ));

			py::object sph = w.attr("Sphere")();
			sph.attr("radius") = 0.125;
			const shared_ptr<Shape> shp = py::extract<shared_ptr<Shape>>(sph);
			const Sphere*           sp  = dynamic_cast<const Sphere*>(shp.get());
			p.same("Sphere (dynamic type)", sp != nullptr, true);
			p.same("Sphere.radius", sp ? sp->radius : Real(-1), Real(0.125));

			py::object mat = w.attr("FrictMat")();
			mat.attr("young") = 1.5e7;
			mat.attr("poisson") = 0.3125;
			mat.attr("frictionAngle") = 0.4375;
			mat.attr("density") = 2650.0;
			const shared_ptr<Material> m  = py::extract<shared_ptr<Material>>(mat);
			const FrictMat*            fm = dynamic_cast<const FrictMat*>(m.get());
			p.same("FrictMat (dynamic type)", fm != nullptr, true);
			p.same("Material.density", m->density, Real(2650));
			p.same("ElastMat.young", fm ? fm->young : Real(0), Real(1.5e7));
			p.same("ElastMat.poisson", fm ? fm->poisson : Real(0), Real(0.3125));
			p.same("FrictMat.frictionAngle", fm ? fm->frictionAngle : Real(0), Real(0.4375));

			py::object bo           = w.attr("Body")();
			bo.attr("state")        = st;
			bo.attr("shape")        = sph;
			bo.attr("material")     = mat;
			bo.attr("groupMask")    = 0x2a5;
			const shared_ptr<Body> b = py::extract<shared_ptr<Body>>(bo);
			p.same("Body.state", b->state.get(), s.get());
			p.same("Body.shape", b->shape.get(), shp.get());
			p.same("Body.material", b->material.get(), m.get());
			p.same("Body.groupMask", int(b->groupMask), 0x2a5);
			p.same("Body.intrs (empty)", b->intrs.size(), size_t(0));

			py::object in  = w.attr("Interaction")();
			py::object geo = w.attr("ScGeom")(), phy = w.attr("FrictPhys")();
			in.attr("geom") = geo;
			in.attr("phys") = phy;
			const shared_ptr<Interaction> I = py::extract<shared_ptr<Interaction>>(in);
			const shared_ptr<IGeom>       G = py::extract<shared_ptr<IGeom>>(geo);
			const shared_ptr<IPhys>       P = py::extract<shared_ptr<IPhys>>(phy);
			p.same("Interaction.geom", I->geom.get(), G.get());
			p.same("Interaction.phys", I->phys.get(), P.get());
			p.same("Interaction.isReal", I->isReal(), true);

			py::object sc = w.attr("Scene")();
			py::dict   attrs; // iter, time and trackEnergy are read-only attributes: set through updateAttrs
			attrs["dt"] = 3.125e-6, attrs["iter"] = 12345, attrs["time"] = 0.625, attrs["trackEnergy"] = true;
			attrs["stopAtIter"] = 987654, attrs["selectedBody"] = 7;
			sc.attr("updateAttrs")(attrs);
			const shared_ptr<Scene> S = py::extract<shared_ptr<Scene>>(sc);
			p.same("Scene.dt", S->dt, Real(3.125e-6));
			p.same("Scene.iter", long(S->iter), 12345L);
			p.same("Scene.time", S->time, Real(0.625));
			p.same("Scene.trackEnergy", bool(S->trackEnergy), true);
			p.same("Scene.stopAtIter", long(S->stopAtIter), 987654L);
			p.same("Scene.selectedBody", long(S->selectedBody), 7L);
			p.same("Scene.bodies (empty container)", S->bodies && S->bodies->size() == 0, true);
			p.same("Scene.energy (set)", bool(S->energy), true);
			p.same("Scene.cell (set)", bool(S->cell), true);

			py::object ce  = w.attr("Cell")();
			ce.attr("hSize") = M3(2.0, 0.25, 0, 0, 3.0, 0, 0, 0, 4.0);
			const shared_ptr<Cell> C = py::extract<shared_ptr<Cell>>(ce);
			Matrix3r               h;
			h << 2.0, 0.25, 0, 0, 3.0, 0, 0, 0, 4.0;
			p.same("Cell.hSize", C->hSize, h);

			// PeriodicEngine::isActivated is compiled into this plugin (inline): its counters must be YADE's
			py::object pr = w.attr("PyRunner")();
			py::dict   pa;
			pa["iterPeriod"] = 37, pa["iterLast"] = 1234, pa["nDo"] = 5, pa["initRun"] = true, pa["dead"] = true, pa["label"] = "abiProbe";
			pr.attr("updateAttrs")(pa);
			const shared_ptr<PeriodicEngine> pe = py::extract<shared_ptr<PeriodicEngine>>(pr);
			p.same("PeriodicEngine.iterPeriod", long(pe->iterPeriod), 37L);
			p.same("PeriodicEngine.iterLast", long(pe->iterLast), 1234L);
			p.same("PeriodicEngine.nDo", long(pe->nDo), 5L);
			p.same("PeriodicEngine.initRun", bool(pe->initRun), true);
			p.same("Engine.dead", bool(pe->dead), true);
			p.same("Engine.label", pe->label, std::string("abiProbe"));

			// EnergyTracker::add is compiled into this plugin: what it adds must be what YADE reads
			py::object et = w.attr("EnergyTracker")();
			const shared_ptr<EnergyTracker> E = py::extract<shared_ptr<EnergyTracker>>(et);
			int                             idx = -1;
			E->add(Real(0.875), "abiProbe", idx, /*reset*/ false);
			p.same("EnergyTracker.add", double(py::extract<double>(et.attr("__getitem__")("abiProbe"))), 0.875);

			std::string version = "?";
			try {
				version = py::extract<std::string>(py::import("yade.config").attr("version"));
			} catch (...) {
				PyErr_Clear();
			}
			return version;
		}

		std::once_flag   once;
		std::string      failure;
		std::string      members;
		std::atomic_bool ok { false };

		void probeOnce()
		{
			gilLock lock;
			Probe   p;
			try {
				const std::string version = runProbe(p);
				if (!p.wrong.empty()) {
					std::ostringstream o;
					o << "yade_ext ABI check: the plugin's compiled layout differs from the running YADE " << version << " in ";
					for (size_t k = 0; k < p.wrong.size(); ++k)
						o << (k ? ", " : "") << p.wrong[k];
					o << " (what YADE wrote through its own accessors reads back differently here). The plugin was built against "
					     "headers that do not match this YADE: rebuild it with scripts/setup against this YADE's headers";
					failure = o.str();
				}
			} catch (const py::error_already_set&) {
				std::string what = "?";
				PyObject *  type = nullptr, *value = nullptr, *tb = nullptr;
				PyErr_Fetch(&type, &value, &tb);
				if (value) {
					PyObject* str = PyObject_Str(value);
					if (str && PyUnicode_Check(str)) what = PyUnicode_AsUTF8(str);
					Py_XDECREF(str);
				}
				Py_XDECREF(type);
				Py_XDECREF(value);
				Py_XDECREF(tb);
				failure = "yade_ext ABI check: the probe could not use YADE's objects from Python (" + what
				        + "); the plugin cannot verify its layout against this YADE";
			}
			for (size_t k = 0; k < p.checked.size(); ++k)
				members += (k ? ", " : "") + p.checked[k];
			ok = failure.empty();
		}
	} // namespace

	void checkAbi()
	{
		if (ok) return;
		std::call_once(once, probeOnce);
		if (!failure.empty()) throw std::runtime_error(failure);
	}

	std::string abiCheckedMembers()
	{
		checkAbi();
		return members;
	}
} // namespace ext
} // namespace yade
