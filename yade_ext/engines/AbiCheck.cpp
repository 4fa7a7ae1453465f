#include "AbiCheck.hpp"

#include <core/Body.hpp>
#include <core/EnergyTracker.hpp>
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <lib/pyutil/gil.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/common/PeriodicEngines.hpp>
#include <pkg/common/Sphere.hpp>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace yade {
namespace ext {
	namespace {
		namespace py = boost::python;

		enum class Where { Objects, CurrentScene };

		// Objects made by YADE from Python, with YADE's own layout, and the same objects as this plugin sees them.
		// Each check below writes its member through YADE's accessors and reads it here (or the reverse); the
		// values are distinct from the defaults and from one another, so that a shifted read does not match.
		struct Made {
			py::object                  w  = py::import("yade.wrapper");
			py::object                  V3 = py::import("yade").attr("Vector3");
			py::object                  st = w.attr("State")(), sph = w.attr("Sphere")(), mat = w.attr("FrictMat")();
			py::object                  bo = w.attr("Body")(), in = w.attr("Interaction")(), geo = w.attr("ScGeom")();
			py::object                  phy = w.attr("FrictPhys")(), sc = w.attr("Scene")(), pr = w.attr("PyRunner")();
			py::object                  et = w.attr("EnergyTracker")();
			shared_ptr<State>           s   = py::extract<shared_ptr<State>>(st);
			shared_ptr<Shape>           shp = py::extract<shared_ptr<Shape>>(sph);
			shared_ptr<Material>        m   = py::extract<shared_ptr<Material>>(mat);
			shared_ptr<Body>            b   = py::extract<shared_ptr<Body>>(bo);
			shared_ptr<Interaction>     I   = py::extract<shared_ptr<Interaction>>(in);
			shared_ptr<IGeom>           G   = py::extract<shared_ptr<IGeom>>(geo);
			shared_ptr<IPhys>           P   = py::extract<shared_ptr<IPhys>>(phy);
			shared_ptr<Scene>           S   = py::extract<shared_ptr<Scene>>(sc);
			shared_ptr<PeriodicEngine>  pe  = py::extract<shared_ptr<PeriodicEngine>>(pr);
			shared_ptr<EnergyTracker>   E   = py::extract<shared_ptr<EnergyTracker>>(et);
			// the current scene's part (abiProbe only)
			py::object O;
			Scene*     current  = nullptr;
			bool       bodiesOk = false;

			// through updateAttrs, which sets read-only attributes too (Scene.iter, Body.id)
			static void set(py::object& obj, const char* key, const py::object& value)
			{
				py::dict d;
				d[key] = value;
				obj.attr("updateAttrs")(d);
			}
			const Sphere*   sphere() const { return dynamic_cast<const Sphere*>(shp.get()); }
			const FrictMat* frictMat() const { return dynamic_cast<const FrictMat*>(m.get()); }
			// a disk of radius 1 m at (x, 0, 0) with a FrictMat of its own (not added to O.materials)
			py::object disk(double x) const
			{
				py::object body = w.attr("Body")(), state = w.attr("State")(), shape = w.attr("Sphere")(), material = w.attr("FrictMat")();
				state.attr("pos")     = V3(x, 0.0, 0.0);
				shape.attr("radius")  = 1.0;
				body.attr("state")    = state;
				body.attr("shape")    = shape;
				body.attr("material") = material;
				return body;
			}
		};

		// ---- one check per member of AbiMembers.hpp, named check_<Class>_<member>
		bool check_State_pos(Made& o)
		{
			o.st.attr("pos") = o.V3(1.25, -2.5, 3.75);
			return o.s->pos == Vector3r(1.25, -2.5, 3.75);
		}
		bool check_State_vel(Made& o)
		{
			o.st.attr("vel") = o.V3(-0.5, 0.75, 1.5);
			return o.s->vel == Vector3r(-0.5, 0.75, 1.5);
		}
		bool check_State_angVel(Made& o)
		{
			o.st.attr("angVel") = o.V3(2.5, -3.25, 4.5);
			return o.s->angVel == Vector3r(2.5, -3.25, 4.5);
		}
		bool check_State_mass(Made& o)
		{
			o.st.attr("mass") = 7.5;
			return o.s->mass == Real(7.5);
		}
		bool check_Sphere_radius(Made& o)
		{
			o.sph.attr("radius") = 0.125;
			return o.sphere() && o.sphere()->radius == Real(0.125);
		}
		bool check_ElastMat_young(Made& o)
		{
			o.mat.attr("young") = 1.5e7;
			return o.frictMat() && o.frictMat()->young == Real(1.5e7);
		}
		bool check_ElastMat_poisson(Made& o)
		{
			o.mat.attr("poisson") = 0.3125;
			return o.frictMat() && o.frictMat()->poisson == Real(0.3125);
		}
		bool check_FrictMat_frictionAngle(Made& o)
		{
			o.mat.attr("frictionAngle") = 0.4375;
			return o.frictMat() && o.frictMat()->frictionAngle == Real(0.4375);
		}
		bool check_Body_id(Made& o)
		{
			Made::set(o.bo, "id", py::object(4321));
			return o.b->getId() == 4321;
		}
		bool check_Body_state(Made& o)
		{
			o.bo.attr("state") = o.st;
			return o.b->state.get() == o.s.get();
		}
		bool check_Body_shape(Made& o)
		{
			o.bo.attr("shape") = o.sph;
			return o.b->shape.get() == o.shp.get();
		}
		bool check_Body_material(Made& o)
		{
			o.bo.attr("material") = o.mat;
			return o.b->material.get() == o.m.get();
		}
		bool check_Body_groupMask(Made& o)
		{
			o.bo.attr("groupMask") = 0x2a5;
			return int(o.b->groupMask) == 0x2a5;
		}
		bool check_Interaction_geom(Made& o)
		{
			o.in.attr("geom") = o.geo;
			return o.I->geom.get() == o.G.get();
		}
		bool check_Interaction_phys(Made& o)
		{
			o.in.attr("phys") = o.phy;
			return o.I->phys.get() == o.P.get();
		}
		bool check_Scene_dt(Made& o)
		{
			o.sc.attr("dt") = 3.125e-6;
			return o.S->dt == Real(3.125e-6);
		}
		bool check_Scene_iter(Made& o)
		{
			Made::set(o.sc, "iter", py::object(12345));
			return long(o.S->iter) == 12345L;
		}
		bool check_Scene_time(Made& o)
		{
			Made::set(o.sc, "time", py::object(0.625));
			return o.S->time == Real(0.625);
		}
		bool check_Scene_trackEnergy(Made& o)
		{
			Made::set(o.sc, "trackEnergy", py::object(true));
			return bool(o.S->trackEnergy);
		}
		bool check_Scene_energy(Made& o)
		{
			Made::set(o.sc, "energy", o.et);
			return o.S->energy.get() == o.E.get();
		}
		bool check_Scene_engines(Made& o)
		{
			py::list engines;
			engines.append(o.pr);
			Made::set(o.sc, "engines", engines);
			return o.S->engines.size() == 1 && o.S->engines.front().get() == o.pe.get();
		}
		// YADE's constructor of the engine (PyRunner's, compiled into the runtime) sets it to the current scene
		bool check_Engine_scene(Made& o) { return o.pe->scene == Omega::instance().getScene().get(); }
		bool check_Engine_dead(Made& o)
		{
			o.pr.attr("dead") = true;
			return bool(o.pe->dead);
		}
		bool check_Engine_ompThreads(Made& o)
		{
			o.pr.attr("ompThreads") = 3;
			return o.pe->ompThreads == 3;
		}
		bool check_Engine_label(Made& o)
		{
			o.pr.attr("label") = "abiProbe";
			return o.pe->label == "abiProbe";
		}
		bool check_Engine_timingInfo(Made& o)
		{
			o.pr.attr("execCount") = 77;
			o.pr.attr("execTime")  = 123456;
			return long(o.pe->timingInfo.nExec) == 77L && (unsigned long long)(o.pe->timingInfo.nsec) == 123456ULL;
		}
		// PeriodicEngine::isActivated is compiled into this plugin (inline): its counters must be YADE's
		bool check_PeriodicEngine_virtPeriod(Made& o)
		{
			Made::set(o.pr, "virtPeriod", py::object(2.5));
			return o.pe->virtPeriod == Real(2.5);
		}
		bool check_PeriodicEngine_realPeriod(Made& o)
		{
			Made::set(o.pr, "realPeriod", py::object(3.5));
			return o.pe->realPeriod == Real(3.5);
		}
		bool check_PeriodicEngine_iterPeriod(Made& o)
		{
			Made::set(o.pr, "iterPeriod", py::object(37));
			return long(o.pe->iterPeriod) == 37L;
		}
		bool check_PeriodicEngine_nDo(Made& o)
		{
			Made::set(o.pr, "nDo", py::object(5));
			return long(o.pe->nDo) == 5L;
		}
		bool check_PeriodicEngine_initRun(Made& o)
		{
			Made::set(o.pr, "initRun", py::object(true));
			return bool(o.pe->initRun);
		}
		bool check_PeriodicEngine_firstIterRun(Made& o)
		{
			Made::set(o.pr, "firstIterRun", py::object(99));
			return long(o.pe->firstIterRun) == 99L;
		}
		bool check_PeriodicEngine_virtLast(Made& o)
		{
			Made::set(o.pr, "virtLast", py::object(0.75));
			return o.pe->virtLast == Real(0.75);
		}
		bool check_PeriodicEngine_realLast(Made& o)
		{
			Made::set(o.pr, "realLast", py::object(12.5));
			return o.pe->realLast == Real(12.5);
		}
		bool check_PeriodicEngine_iterLast(Made& o)
		{
			Made::set(o.pr, "iterLast", py::object(1234));
			return long(o.pe->iterLast) == 1234L;
		}
		bool check_PeriodicEngine_nDone(Made& o)
		{
			Made::set(o.pr, "nDone", py::object(3));
			return long(o.pe->nDone) == 3L;
		}
		// EnergyTracker::add is compiled into this plugin (inline): what it adds must be what YADE reads
		bool check_EnergyTracker_add(Made& o)
		{
			int idx = -1;
			o.E->add(Real(0.875), "abiProbe", idx, /*reset*/ false);
			return double(py::extract<double>(o.et.attr("__getitem__")("abiProbe"))) == 0.875;
		}
		// the current scene (abiProbe: it holds no bodies when this runs): two disks appended by YADE
		bool check_Scene_bodies(Made& o)
		{
			const py::object b1 = o.disk(1.5);
			o.O.attr("bodies").attr("append")(o.disk(0.0));
			o.O.attr("bodies").attr("append")(b1);
			const shared_ptr<Body> c1 = py::extract<shared_ptr<Body>>(b1);
			o.current                 = Omega::instance().getScene().get();
			o.bodiesOk = o.current->bodies && o.current->bodies->size() == 2 && (*o.current->bodies)[1].get() == c1.get();
			return o.bodiesOk;
		}
		// YADE's InteractionContainer::insert fills the bodies' intrs; read here through the plugin's layout
		bool check_Body_intrs(Made& o)
		{
			if (!o.bodiesOk) return false; // the bodies are not where this plugin reads them
			const py::object engines = py::list(o.O.attr("engines"));
			py::list         functors[3];
			functors[0].append(o.w.attr("Ig2_Sphere_Sphere_ScGeom")());
			functors[1].append(o.w.attr("Ip2_FrictMat_FrictMat_FrictPhys")());
			py::list loop;
			loop.append(o.w.attr("InteractionLoop")(functors[0], functors[1], functors[2]));
			o.O.attr("engines") = loop; // createInteraction takes its functors from the scene's InteractionLoop
			py::object i;
			try {
				i = py::import("yade.utils").attr("createInteraction")(0, 1);
			} catch (const py::error_already_set&) {
				PyObject *type = nullptr, *value = nullptr, *tb = nullptr;
				PyErr_Fetch(&type, &value, &tb); // put the engines back with the error kept
				o.O.attr("engines") = engines;
				PyErr_Restore(type, value, tb);
				throw;
			}
			o.O.attr("engines")                 = engines;
			const shared_ptr<Interaction> inter = py::extract<shared_ptr<Interaction>>(i);
			const auto&                   intrs = (*o.current->bodies)[0]->intrs;
			return intrs.size() == 1 && intrs.begin()->first == 1 && intrs.begin()->second.get() == inter.get();
		}
		// a force added by YADE's O.forces is read here, and one added here is read by O.forces
		bool check_Scene_forces(Made& o)
		{
			ForceContainer& forces = Omega::instance().getScene()->forces;
			o.O.attr("forces").attr("addF")(0, o.V3(1.5, -2.25, 0.75));
			forces.sync();
			const bool seenHere = forces.getForce(0) == Vector3r(1.5, -2.25, 0.75);
			forces.addForce(1, Vector3r(-0.5, 0.25, 2.0));
			const Vector3r seenThere = py::extract<Vector3r>(o.O.attr("forces").attr("f")(1, true));
			return seenHere && seenThere == Vector3r(-0.5, 0.25, 2.0);
		}

		using Check = bool (*)(Made&);
		struct Entry {
			const char* name;
			Where       where;
			Check       check;
		};
#define YADE_EXT_ABI_MEMBER(cls, member, where) { #cls "." #member, Where::where, &check_##cls##_##member },
		const Entry entries[] = {
#include "AbiMembers.hpp"
		};
#undef YADE_EXT_ABI_MEMBER

		// the text of the Python error set now, which is cleared
		std::string pythonError()
		{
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
			return what;
		}

		struct Outcome {
			std::vector<std::string> checked, wrong, errors, skipped;
			bool                     ok() const { return wrong.empty() && errors.empty(); }
			std::string              members() const
			{
				std::string s;
				for (size_t k = 0; k < checked.size(); ++k)
					s += (k ? ", " : "") + checked[k];
				return s;
			}
			std::string failure() const
			{
				std::string version = "?";
				try {
					version = py::extract<std::string>(py::import("yade.config").attr("version"));
				} catch (const py::error_already_set&) {
					PyErr_Clear();
				}
				std::string o = "yade_ext ABI check:";
				if (!wrong.empty()) {
					o += " the plugin's compiled layout differs from the running YADE " + version + " in ";
					for (size_t k = 0; k < wrong.size(); ++k)
						o += (k ? ", " : "") + wrong[k];
					o += " (what YADE wrote through its own accessors reads back differently here)";
				}
				for (const std::string& e : errors)
					o += (o.back() == ':' ? " " : "; ") + std::string("the probe could not check ") + e;
				if (!skipped.empty()) {
					o += "; not checked, since the members above differ: ";
					for (size_t k = 0; k < skipped.size(); ++k)
						o += (k ? ", " : "") + skipped[k];
				}
				if (wrong.empty()) return o + "; the plugin cannot verify its layout against this YADE " + version;
				return o + ". The plugin was built against headers that do not match this YADE: rebuild it with scripts/setup "
				           "against this YADE's headers (scripts/setup --yade-source DIR)";
			}
		};

		// the checks of `where`; a Python error in one is reported with its member
		void run(Made& o, Where where, Outcome& out)
		{
			for (const Entry& e : entries) {
				if (e.where != where) continue;
				out.checked.push_back(e.name);
				try {
					if (!e.check(o)) out.wrong.push_back(e.name);
				} catch (const py::error_already_set&) {
					out.errors.push_back(std::string(e.name) + " through YADE's Python accessors (" + pythonError() + ")");
				}
			}
		}

		// the first-step check, once per process
		std::once_flag   once;
		std::string      failure, members;
		std::atomic_bool ok { false };

		void probeOnce()
		{
			gilLock lock;
			Outcome out;
			try {
				Made o;
				run(o, Where::Objects, out);
			} catch (const py::error_already_set&) {
				out.errors.push_back("anything: YADE's objects could not be made from Python (" + pythonError() + ")");
			}
			members = out.members();
			if (!out.ok()) failure = out.failure();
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

	std::string abiProbe()
	{
		gilLock lock;
		Outcome out;
		try {
			Made o;
			o.O = py::import("yade").attr("O");
			if (py::len(o.O.attr("bodies")) != 0)
				throw std::invalid_argument(
				        "BoundaryIdentifier.abiProbe: the current scene has bodies; the probe adds two and removes them, so it needs a "
				        "scene without bodies (call it before building the scene, or after O.reset())");
			run(o, Where::Objects, out);
			if (out.ok()) {
				struct Tidy { // the scene as it was: no bodies, interactions or forces (the engines are put back by the check)
					py::object& O;
					~Tidy()
					{
						try {
							O.attr("interactions").attr("clear")();
							O.attr("bodies").attr("clear")();
							O.attr("forces").attr("reset")();
						} catch (const py::error_already_set&) {
							PyErr_Clear();
						}
					}
				} tidy { o.O };
				run(o, Where::CurrentScene, out);
			} else
				for (const Entry& e : entries)
					if (e.where == Where::CurrentScene) out.skipped.push_back(e.name);
		} catch (const py::error_already_set&) {
			out.errors.push_back("anything: YADE's objects could not be made from Python (" + pythonError() + ")");
		}
		if (!out.ok()) throw std::runtime_error(out.failure());
		return out.members();
	}
} // namespace ext
} // namespace yade
