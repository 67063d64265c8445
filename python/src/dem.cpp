// forcenet.dem.compress: compress-demo's single run, one stage per call. The
// set-up comes from dem::make_run_setup (as compress-demo's does) and the
// files, when an output directory is asked for, are written by the same io
// writers in the same order with the same provenance lines, so the same
// arguments give the same bytes (python/tests/test_dem.py checks).
#ifdef FORCENET_PYTHON_WITH_DEM

#include <array>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/run_setup.hpp"
#include "forcenet/error.hpp"
#include "forcenet/frontend/stage_writer.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::python {

namespace {

namespace fs = std::filesystem;
namespace dem = forcenet::dem;

using frontend::StageTopology;
using frontend::StageWriter;

class Compression {
public:
  virtual ~Compression() = default;
  virtual bool done() const = 0;
  // Runs the next stage (without the GIL) and writes its files.
  virtual py::dict next() = 0;
  virtual std::size_t particles() const = 0;
  virtual double rho() const = 0;
};

template <int D>
class CompressionOf final : public Compression {
public:
  CompressionOf(const dem::RunSetup& setup, std::uint64_t seed, bool topology, std::optional<fs::path> out)
      : setup_(setup),
        seed_(seed),
        topology_(topology),
        out_(std::move(out)),
        packing_(dem::make_grid_packing(setup.preset.packing)),
        proto_(setup.sim, packing_, setup.preset.protocol),
        backend_(ft::make_backend(ft::default_backend_name())) {
    if (out_) {
      std::error_code ec;
      fs::create_directories(*out_, ec);
      if (ec) throw InputError(out_->string() + ": cannot create the output directory: " + ec.message());
      const std::string print = dem::run_fingerprint(setup_.preset, setup_.sim);
      // The same run.txt as compress-demo's: the fingerprint, then the build.
      io::write_file_atomically(*out_ / "run.txt",
                                [&](std::ostream& o) { o << print << "build = " << forcenet::python::build_id() << "\n"; });
      fs::remove(*out_ / "checkpoint.bin", ec);
      writer_.emplace(*out_, D);
    }
  }

  bool done() const override { return proto_.done(); }
  std::size_t particles() const override { return packing_.size(); }
  double rho() const override { return proto_.simulation().packing_fraction(); }

  py::dict next() override {
    if (proto_.done()) throw py::stop_iteration();
    dem::StageResult r;
    StageTopology topo;
    {
      py::gil_scoped_release unlocked;
      r = proto_.run_stage();
      if (topology_) topo = frontend::stage_topology(r.network, *backend_);
      if (out_) write(r, topo);
    }
    py::dict d;
    d["stage"] = r.stage;
    d["target_rho"] = r.target_rho;
    d["rho"] = r.rho;
    d["Z"] = r.mean_contact_number;
    d["mean_force"] = r.mean_force;
    d["pressure"] = r.pressure;
    d["kinetic_energy"] = r.kinetic_energy;
    d["ke_mean"] = r.ke_mean;
    d["ke_std"] = r.ke_std;
    d["contacts"] = r.contacts;
    d["wall_contacts"] = r.wall_contacts;
    d["compression_steps"] = r.compression_steps;
    d["relaxation_steps"] = r.relaxation_steps;
    d["total_steps"] = r.total_steps;
    d["relax_windows"] = r.relax_windows;
    d["relaxed"] = r.relaxed;
    d["wall_seconds"] = r.wall_seconds;
    d["last"] = r.last;
    if (topo.ok) {
      d["betti"] = std::vector<std::size_t>(topo.betti.begin(), topo.betti.begin() + D);
      d["total_persistence"] = std::vector<double>(topo.tp.begin(), topo.tp.begin() + D);
    } else {
      d["betti"] = py::none();
      d["total_persistence"] = py::none();
    }
    d["topology_error"] = topo.error;
    d["refinement"] = r.last && setup_.preset.protocol.refine_step > 0 ? refinement_dict(proto_.refinement())
                                                                        : py::object(py::none());
    d["provenance"] = provenance(r);
    d["network"] = std::make_shared<ft::ContactNetwork>(std::move(r.network));
    return d;
  }

private:
  // The refinement of the jamming jump (refine_step > 0), after the last stage.
  static py::dict refinement_dict(const dem::Refinement& f) {
    py::dict d;
    d["step"] = f.step;
    d["bracketed"] = f.bracketed;
    d["note"] = f.note;
    d["stages"] = py::make_tuple(f.lo_stage, f.hi_stage);
    d["bracket"] = py::make_tuple(f.lo_rho, f.hi_rho);
    d["Z"] = py::make_tuple(f.lo_z, f.hi_z);
    d["z_half"] = f.z_half;
    const bool refined = f.bracketed && f.done;
    d["refined"] = refined ? py::object(py::make_tuple(f.refined_lo, f.refined_hi)) : py::object(py::none());
    d["rho_J"] = refined ? py::object(py::float_(f.rho_j())) : py::object(py::none());
    d["fine"] = refined && f.fine_jammed ? py::object(py::make_tuple(f.fine_lo, f.fine_hi)) : py::object(py::none());
    d["fine_rho_J"] = refined && f.fine_jammed ? py::object(py::float_(f.fine_rho_j())) : py::object(py::none());
    py::list subs;
    for (const auto& x : f.sub_stages) {
      py::dict e;
      e["sub_stage"] = x.sub_stage;
      e["kind"] = x.probe ? "probe" : "step";
      e["target_rho"] = x.target_rho;
      e["rho"] = x.rho;
      e["Z"] = x.mean_contact_number;
      e["jammed"] = x.jammed;
      e["mean_force"] = x.mean_force;
      e["pressure"] = x.pressure;
      e["relax_windows"] = x.relax_windows;
      e["relaxed"] = x.relaxed;
      e["wall_seconds"] = x.wall_seconds;
      subs.append(e);
    }
    d["sub_stages"] = subs;
    return d;
  }

  std::string provenance(const dem::StageResult& r) const {
    return StageWriter::provenance(setup_.preset.name, setup_.preset.size, seed_, r);
  }

  // What compress-demo writes after a stage, in its order: the snapshot, the
  // table so far, the checkpoint; each file whole or not at all.
  void write(const dem::StageResult& r, const StageTopology& topo) {
    writer_->write_snapshot(r, provenance(r));
    writer_->add_row(r, topo);
    writer_->write_table();
    io::write_file_atomically(*out_ / "checkpoint.bin", [&](std::ostream& o) { proto_.save(o); });
    // compress-demo --refine-step's OUT/refine.csv, after the last stage.
    if (r.last && setup_.preset.protocol.refine_step > 0 && proto_.refinement().watched) {
      const std::string text = dem::refinement_csv(proto_.refinement());
      io::write_file_atomically(*out_ / "refine.csv", [&](std::ostream& o) { o << text; });
    }
  }

  dem::RunSetup setup_;
  std::uint64_t seed_;
  bool topology_;
  std::optional<fs::path> out_;
  dem::Packing packing_;
  dem::CompressionProtocol<D> proto_;
  std::unique_ptr<ft::PersistenceBackend> backend_;
  std::optional<StageWriter> writer_;  // with out_
};

std::unique_ptr<Compression> start(const std::string& preset, const std::string& size, std::uint64_t seed,
                                   const py::dict& overrides, bool topology, const py::object& out_dir) {
  dem::RunOptions o;
  o.preset = preset;
  o.size = size;
  double refine_step = 0;  // as a single compress-demo run: no refinement of rho_J unless asked
  for (auto [key_h, v] : overrides) {
    const auto key = py::str(key_h).cast<std::string>();
    if (v.is_none()) continue;
    try {
      if (key == "integrator") o.integrator = v.cast<std::string>();
      else if (key == "dt") o.dt = v.cast<double>();
      else if (key == "restitution") o.restitution = v.cast<double>();
      else if (key == "mu") o.mu = v.cast<double>();
      else if (key == "relax_window") {
        // 0 would mean "the preset's window" to the library: not a window the caller can ask for.
        const auto w = v.cast<long long>();
        if (w < 1) throw InputError("relax_window must be a whole number >= 1 (steps), got " + std::to_string(w));
        o.relax_window = static_cast<std::uint64_t>(w);
      }
      else if (key == "threads") o.threads = v.cast<unsigned>();
      else if (key == "rho_max") o.rho_max = v.cast<double>();
      else if (key == "mean_force_cap") o.mean_force_cap = v.cast<double>();
      else if (key == "damping_limit") o.damping_limit = v.cast<double>();
      else if (key == "refine_step") refine_step = v.cast<double>();
      else if (key == "spring_at_cap") o.spring_at_cap = v.cast<std::string>();
      else if (key == "slip_velocity") o.slip_velocity = v.cast<std::string>();
      else if (key == "wall_material") o.wall_material = v.cast<std::string>();
      else throw InputError("unknown option '" + key + "' (integrator, dt, restitution, mu, relax_window, rho_max, "
                            "mean_force_cap, damping_limit, threads, refine_step, spring_at_cap, slip_velocity, "
                            "wall_material)");
    } catch (const py::cast_error&) {
      const bool text = key == "integrator" || key == "spring_at_cap" || key == "slip_velocity" || key == "wall_material";
      throw InputError(key + (text ? ": expected a string" : ": expected a number") +
                       std::string(key == "integrator" ? " (verlet or gear)" : ""));
    }
  }
  if (o.wall_material != "" && o.wall_material != "particle" && o.wall_material != "plexiglass")
    throw InputError("wall_material: '" + o.wall_material + "' is not one of particle, plexiglass");
  if (o.integrator != "" && o.integrator != "verlet" && o.integrator != "gear")
    throw InputError("integrator: '" + o.integrator + "' is not one of verlet, gear");
  if (o.damping_limit < 0 && overrides.contains("damping_limit") && !overrides["damping_limit"].is_none())
    throw InputError("damping_limit must be a number >= 0");
  auto setup = dem::make_run_setup(o, seed);
  setup.preset.protocol.refine_step = refine_step;
  std::optional<fs::path> out;
  if (!out_dir.is_none()) out = py::str(out_dir).cast<std::string>();
  if (setup.preset.dim == 2) return std::make_unique<CompressionOf<2>>(setup, seed, topology, out);
  return std::make_unique<CompressionOf<3>>(setup, seed, topology, out);
}

}  // namespace

void bind_dem(py::module_& m) {
  py::class_<Compression>(m, "_Compression")
      .def(py::init(&start), py::arg("preset"), py::arg("size"), py::arg("seed"), py::arg("overrides"),
           py::arg("topology"), py::arg("out_dir"))
      .def("done", &Compression::done)
      .def("next", &Compression::next)
      .def_property_readonly("particles", &Compression::particles)
      .def_property_readonly("rho", &Compression::rho);
}

}  // namespace forcenet::python

#else

#include "bindings.hpp"

namespace forcenet::python {
void bind_dem(py::module_&) {}
}  // namespace forcenet::python

#endif
