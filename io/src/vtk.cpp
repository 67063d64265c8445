// VTK XML PolyData writer and the per-contact cluster births (vtk.hpp).
#include "forcenet/io/vtk.hpp"
#include "forcenet/io/vtk_stage.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <cstdint>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

namespace forcenet::io {

using topology::ContactNetwork;

namespace {

void put(std::ostream& out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.write(buf, end - buf);
}

void put(std::ostream& out, std::int64_t v) {
  char buf[24];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.write(buf, end - buf);
}

template <class F>
void data_array(std::ostream& out, const char* type, const char* name, int components, std::size_t n, F value) {
  out << "        <DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    out << (k % 6 == 0 ? "          " : " ");
    value(k);
    if (k % 6 == 5 || k + 1 == n) out << '\n';
  }
  out << "        </DataArray>\n";
}

}  // namespace

void write_vtk_polydata(std::ostream& out, const topology::Snapshot& snapshot, const topology::FiltrationOptions& options,
                        const VtkExtras& extras) {
  const auto& net = snapshot.network;
  if (!net.has_geometry())
    throw InputError("VTK output needs the particles' positions and radii (a positions file or a LAMMPS atom dump)");
  auto check_size = [](const VtkExtras::IntArray& a, std::size_t want, const char* of) {
    if (a.second.size() != want)
      throw InputError("VTK array " + a.first + " has " + std::to_string(a.second.size()) + " entries for " +
                       std::to_string(want) + " " + of);
  };
  for (const auto& a : extras.point_arrays) check_size(a, net.particle_count(), "particles");
  for (const auto& a : extras.contact_arrays) check_size(a, net.contact_count(), "contacts");
  for (const auto& a : extras.triangle_arrays) check_size(a, extras.triangles.size(), "triangles");
  for (const auto& t : extras.triangles)
    for (auto p : t)
      if (p >= net.particle_count()) throw InputError("VTK triangle names a particle beyond the network");
  const std::size_t nt = extras.triangles.size();
  const auto births = contact_cluster_births(net, options);
  const auto graph_scale = topology::build_filtration(net, options).scale;
  const std::size_t n = net.particle_count(), c = net.contact_count();

  out << "<?xml version=\"1.0\"?>\n"
         "<!-- forcenet force network";
  if (!snapshot.label.empty()) {
    std::string label = snapshot.label;
    for (std::size_t k = 0; (k = label.find("--", k)) != std::string::npos;) label.replace(k, 2, "- -");
    out << ": " << label;
  }
  out << " -->\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n";
  if (snapshot.time || snapshot.step || !extras.field_arrays.empty()) {
    out << "    <FieldData>\n";
    for (const auto& [name, values] : extras.field_arrays) {
      out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfTuples=\"" << values.size()
          << "\" format=\"ascii\">";
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (k) out << ' ';
        put(out, values[k]);
      }
      out << "</DataArray>\n";
    }
    if (snapshot.time) {
      out << "        <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">";
      put(out, *snapshot.time);
      out << "</DataArray>\n";
    }
    if (snapshot.step) {
      out << "        <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">";
      put(out, static_cast<std::int64_t>(*snapshot.step));
      out << "</DataArray>\n";
    }
    out << "    </FieldData>\n";
  }
  out << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << c
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << nt << "\">\n";
  out << "      <PointData Scalars=\"radius\">\n";
  data_array(out, "Int64", "id", 1, n, [&](std::size_t p) { put(out, static_cast<std::int64_t>(net.id(static_cast<ParticleIndex>(p)))); });
  data_array(out, "Float64", "radius", 1, n, [&](std::size_t p) { put(out, net.radius(static_cast<ParticleIndex>(p))); });
  // Named loop variables, not structured bindings: clang before 16 cannot
  // capture a structured binding in a lambda.
  for (const auto& array : extras.point_arrays) {
    const auto& values = array.second;
    data_array(out, "Int64", array.first.c_str(), 1, n, [&](std::size_t p) { put(out, values[p]); });
  }
  out << "      </PointData>\n";
  // Cells are the contacts (lines), then the triangles (polygons).
  const std::size_t cells = c + nt;
  out << "      <CellData Scalars=\"force\">\n";
  data_array(out, "Float64", "force", 1, cells, [&](std::size_t k) { put(out, k < c ? net.force(k) : 0.0); });
  data_array(out, "Float64", "force_normalized", 1, cells,
             [&](std::size_t k) { put(out, k < c ? net.force(k) / graph_scale : 0.0); });
  data_array(out, "Float64", "cluster_birth", 1, cells, [&](std::size_t k) { put(out, k < c ? births[k] : -1.0); });
  for (const auto& array : extras.contact_arrays) {
    const auto& values = array.second;
    data_array(out, "Int64", array.first.c_str(), 1, cells,
               [&](std::size_t k) { put(out, k < c ? values[k] : std::int64_t{-1}); });
  }
  for (const auto& array : extras.triangle_arrays) {
    const auto& values = array.second;
    data_array(out, "Int64", array.first.c_str(), 1, cells,
               [&](std::size_t k) { put(out, k < c ? std::int64_t{-1} : values[k - c]); });
  }
  if (nt > 0)
    data_array(out, "Int64", "kind", 1, cells, [&](std::size_t k) { put(out, std::int64_t{k < c ? 0 : 2}); });
  out << "      </CellData>\n";
  out << "      <Points>\n";
  data_array(out, "Float64", "position", 3, 3 * n, [&](std::size_t k) {
    put(out, net.position(static_cast<ParticleIndex>(k / 3))[k % 3]);
  });
  out << "      </Points>\n";
  out << "      <Verts>\n";
  data_array(out, "Int64", "connectivity", 1, 0, [](std::size_t) {});
  data_array(out, "Int64", "offsets", 1, 0, [](std::size_t) {});
  out << "      </Verts>\n";
  out << "      <Lines>\n";
  data_array(out, "Int64", "connectivity", 1, 2 * c, [&](std::size_t k) {
    put(out, static_cast<std::int64_t>(k % 2 == 0 ? net.contact_i(k / 2) : net.contact_j(k / 2)));
  });
  data_array(out, "Int64", "offsets", 1, c, [&](std::size_t k) { put(out, static_cast<std::int64_t>(2 * (k + 1))); });
  out << "      </Lines>\n";
  if (nt > 0) {
    out << "      <Polys>\n";
    data_array(out, "Int64", "connectivity", 1, 3 * nt,
               [&](std::size_t k) { put(out, static_cast<std::int64_t>(extras.triangles[k / 3][k % 3])); });
    data_array(out, "Int64", "offsets", 1, nt, [&](std::size_t k) { put(out, static_cast<std::int64_t>(3 * (k + 1))); });
    out << "      </Polys>\n";
  }
  out << "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n";
}

void write_vtk_file(const std::filesystem::path& path, const topology::Snapshot& snapshot,
                    const topology::FiltrationOptions& options) {
  write_file_atomically(path, [&](std::ostream& out) { write_vtk_polydata(out, snapshot, options); });
}

namespace {

// The outline of every enabled wall, as polylines over corner points of the
// box: a 2D wall is one segment, a 3D wall a closed loop of four corners.
struct WallOutlines {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> lines;  // indices into points
  std::vector<int> wall;                        // topology::Wall of each line
};

WallOutlines wall_outlines(const VtkStage& s) {
  WallOutlines w;
  for (int wall = 0; wall < 2 * s.dim; ++wall) {
    if (!((s.walls >> wall) & 1u)) continue;
    const int axis = wall / 2;
    const double at = wall % 2 == 0 ? s.box_lo[static_cast<std::size_t>(axis)] : s.box_hi[static_cast<std::size_t>(axis)];
    std::vector<std::array<double, 3>> corners;
    if (s.dim == 2) {
      const int other = 1 - axis;
      for (int k = 0; k < 2; ++k) {
        std::array<double, 3> c{0, 0, 0};
        c[static_cast<std::size_t>(axis)] = at;
        c[static_cast<std::size_t>(other)] = k == 0 ? s.box_lo[static_cast<std::size_t>(other)] : s.box_hi[static_cast<std::size_t>(other)];
        corners.push_back(c);
      }
    } else {
      const auto a = static_cast<std::size_t>((axis + 1) % 3), b = static_cast<std::size_t>((axis + 2) % 3);
      // Around the face: (lo, lo), (hi, lo), (hi, hi), (lo, hi), then back to the first.
      const int order[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (const auto& o : order) {
        std::array<double, 3> c{};
        c[static_cast<std::size_t>(axis)] = at;
        c[a] = o[0] ? s.box_hi[a] : s.box_lo[a];
        c[b] = o[1] ? s.box_hi[b] : s.box_lo[b];
        corners.push_back(c);
      }
    }
    std::vector<std::size_t> line;
    for (const auto& c : corners) {
      line.push_back(w.points.size());
      w.points.push_back(c);
    }
    if (s.dim == 3) line.push_back(line.front());
    w.lines.push_back(std::move(line));
    w.wall.push_back(wall);
  }
  return w;
}

void check_stage(const VtkStage& s) {
  if (s.dim != 2 && s.dim != 3) throw InputError("VTK stage: dim must be 2 or 3, got " + std::to_string(s.dim));
  const std::size_t n = s.positions.size(), c = s.contact_i.size();
  auto same = [](std::size_t size, std::size_t want, const char* what, const char* of) {
    if (size != want)
      throw InputError(std::string("VTK stage: ") + what + " has " + std::to_string(size) + " entries for " +
                       std::to_string(want) + " " + of);
  };
  same(s.radius.size(), n, "radius", "particles");
  if (!s.kinetic_energy.empty()) same(s.kinetic_energy.size(), n, "kinetic_energy", "particles");
  same(s.contact_j.size(), c, "contact_j", "contacts");
  same(s.normal_force.size(), c, "normal_force", "contacts");
  same(s.tangential_force.size(), c, "tangential_force", "contacts");
  same(s.force.size(), c, "force", "contacts");
  for (std::size_t k = 0; k < c; ++k)
    if (s.contact_i[k] >= n || s.contact_j[k] >= n)
      throw InputError("VTK stage: contact " + std::to_string(k) + " names a particle beyond the " +
                       std::to_string(n) + " given");
  for (auto p : s.wall_contact_particle)
    if (p >= n) throw InputError("VTK stage: a wall contact names particle " + std::to_string(p) + " of " + std::to_string(n));
}

// VTK's ASCII reader takes no "nan": an unknown part is written as -1.
double known(double v) { return std::isnan(v) ? -1.0 : v; }

}  // namespace

VtkStage vtk_stage_from_network(const ContactNetwork& net) {
  if (!net.has_geometry()) throw InputError("VTK stage: the network has no positions and radii");
  VtkStage s;
  s.dim = net.dim() == 3 ? 3 : 2;
  const std::size_t n = net.particle_count();
  for (std::size_t p = 0; p < n; ++p) {
    const auto& x = net.position(static_cast<ParticleIndex>(p));
    s.positions.push_back({x[0], x[1], x[2]});
    s.radius.push_back(net.radius(static_cast<ParticleIndex>(p)));
  }
  for (std::size_t k = 0; k < net.contact_count(); ++k) {
    s.contact_i.push_back(net.contact_i(k));
    s.contact_j.push_back(net.contact_j(k));
    s.force.push_back(net.force(k));
    s.normal_force.push_back(net.normal_force(k));
    s.tangential_force.push_back(net.tangential_force(k));
  }
  for (std::size_t k = 0; k < net.wall_contact_count(); ++k) s.wall_contact_particle.push_back(net.wall_contact_particle(k));
  return s;
}

void write_vtk_stage(std::ostream& out, const VtkStage& s) {
  check_stage(s);
  const auto w = wall_outlines(s);
  const std::size_t n = s.positions.size(), c = s.contact_i.size();
  const std::size_t points = n + w.points.size(), cells = c + w.lines.size();
  std::vector<std::int64_t> z(n, 0);
  for (std::size_t k = 0; k < c; ++k) ++z[s.contact_i[k]], ++z[s.contact_j[k]];
  for (auto p : s.wall_contact_particle) ++z[p];
  double mean = 0;
  for (double f : s.force) mean += f;
  if (c) mean /= static_cast<double>(c);

  out << "<?xml version=\"1.0\"?>\n"
         "<!-- forcenet DEM stage -->\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n"
         "    <FieldData>\n";
  auto field = [&](const char* type, const char* name, auto value) {
    out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfTuples=\"1\" format=\"ascii\">";
    put(out, value);
    out << "</DataArray>\n";
  };
  field("Float64", "TimeValue", s.rho);
  field("Float64", "rho", s.rho);
  field("Float64", "time", s.time);
  field("Int64", "step", static_cast<std::int64_t>(s.step));
  // <F> over no contact is not computed: the field is left out, not written as 0.
  if (c) field("Float64", "mean_force", mean);
  out << "    </FieldData>\n";
  out << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << cells
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  // Wall corners are points too: they carry radius 0 and kind 1, so a Glyph
  // scaled by radius leaves them invisible and a Threshold on kind drops them.
  out << "      <PointData Scalars=\"radius\">\n";
  data_array(out, "Float64", "radius", 1, points, [&](std::size_t p) { put(out, p < n ? s.radius[p] : 0.0); });
  data_array(out, "Int64", "Z", 1, points, [&](std::size_t p) { put(out, p < n ? z[p] : std::int64_t{0}); });
  data_array(out, "Float64", "kinetic_energy", 1, points, [&](std::size_t p) {
    put(out, p < n && !s.kinetic_energy.empty() ? s.kinetic_energy[p] : 0.0);
  });
  data_array(out, "Int64", "kind", 1, points, [&](std::size_t p) { put(out, std::int64_t{p < n ? 0 : 1}); });
  out << "      </PointData>\n";
  out << "      <CellData Scalars=\"force_over_mean\">\n";
  data_array(out, "Float64", "normal_force", 1, cells, [&](std::size_t k) { put(out, k < c ? known(s.normal_force[k]) : 0.0); });
  data_array(out, "Float64", "tangential_force", 1, cells,
             [&](std::size_t k) { put(out, k < c ? known(s.tangential_force[k]) : 0.0); });
  data_array(out, "Float64", "force_over_mean", 1, cells,
             [&](std::size_t k) { put(out, k < c ? (mean > 0 ? s.force[k] / mean : -1.0) : 0.0); });  // -1: no <F> to divide by
  // 0 for a contact; 1 + the wall's index (topology::Wall: x-, x+, y-, y+, z-, z+) for an outline.
  data_array(out, "Int64", "kind", 1, cells,
             [&](std::size_t k) { put(out, std::int64_t{k < c ? 0 : 1 + w.wall[k - c]}); });
  out << "      </CellData>\n";
  out << "      <Points>\n";
  data_array(out, "Float64", "position", 3, 3 * points, [&](std::size_t k) {
    const std::size_t p = k / 3;
    double v = p < n ? s.positions[p][k % 3] : w.points[p - n][k % 3];
    if (s.dim == 2 && k % 3 == 2) v = 0;
    put(out, v);
  });
  out << "      </Points>\n";
  std::vector<std::int64_t> connectivity, offsets;
  for (std::size_t k = 0; k < c; ++k) {
    connectivity.push_back(s.contact_i[k]);
    connectivity.push_back(s.contact_j[k]);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  for (const auto& line : w.lines) {
    for (auto q : line) connectivity.push_back(static_cast<std::int64_t>(n + q));
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  out << "      <Lines>\n";
  data_array(out, "Int64", "connectivity", 1, connectivity.size(), [&](std::size_t k) { put(out, connectivity[k]); });
  data_array(out, "Int64", "offsets", 1, offsets.size(), [&](std::size_t k) { put(out, offsets[k]); });
  out << "      </Lines>\n";
  out << "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n";
}

void write_vtk_stage_file(const std::filesystem::path& path, const VtkStage& stage) {
  check_stage(stage);  // refuse before a file is created
  write_file_atomically(path, [&](std::ostream& out) { write_vtk_stage(out, stage); });
}

void write_pvd(std::ostream& out, std::span<const PvdEntry> entries) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const auto& e : entries) {
    if (e.file.find_first_of("\"<>&") != std::string::npos)
      throw InputError("PVD: file name " + e.file + " holds a character XML would need escaped");
    out << "    <DataSet timestep=\"";
    put(out, e.time);
    out << "\" group=\"\" part=\"0\" file=\"" << e.file << "\"/>\n";
  }
  out << "  </Collection>\n"
         "</VTKFile>\n";
}

void write_pvd_file(const std::filesystem::path& path, std::span<const PvdEntry> entries) {
  write_file_atomically(path, [&](std::ostream& out) { write_pvd(out, entries); });
}

}  // namespace forcenet::io
