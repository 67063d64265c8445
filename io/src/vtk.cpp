// VTK XML PolyData writer and the per-contact cluster births (vtk.hpp).
#include "forcenet/io/vtk.hpp"

#include <charconv>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

namespace forcenet::io {

using topology::ContactNetwork;

namespace {

std::uint64_t pair_key(ParticleIndex a, ParticleIndex b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

class UnionFind {
public:
  explicit UnionFind(std::size_t n) : parent_(n), max_(n, 0) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b, Force value) {
    a = find(a);
    b = find(b);
    const Force m = std::max({max_[a], max_[b], value});
    if (a != b) parent_[b] = a;
    max_[a] = m;
  }
  Force max(std::uint32_t x) { return max_[find(x)]; }

private:
  std::vector<std::uint32_t> parent_;
  std::vector<Force> max_;
};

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

std::vector<Force> contact_cluster_births(const ContactNetwork& network, const topology::FiltrationOptions& options) {
  const auto graph = topology::build_filtration(network, options);
  std::unordered_map<std::uint64_t, std::size_t> contact_of;
  contact_of.reserve(network.contact_count());
  for (std::size_t c = 0; c < network.contact_count(); ++c)
    contact_of.emplace(pair_key(network.contact_i(c), network.contact_j(c)), c);

  std::vector<Force> births(network.contact_count(), -1.0);
  UnionFind uf(graph.vertex_count());
  const auto& edges = graph.edges;  // decreasing value
  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin;
    // Edges of one value enter together: join them all, then read the clusters.
    while (end < edges.size() && edges[end].value == edges[begin].value) {
      uf.unite(edges[end].u, edges[end].v, edges[end].value);
      ++end;
    }
    for (std::size_t k = begin; k < end; ++k) {
      const auto& e = edges[k];
      const auto key = pair_key(graph.vertex_particle[e.u], graph.vertex_particle[e.v]);
      births[contact_of.at(key)] = uf.max(e.u);
    }
    begin = end;
  }
  return births;
}

void write_vtk_polydata(std::ostream& out, const topology::Snapshot& snapshot, const topology::FiltrationOptions& options) {
  const auto& net = snapshot.network;
  if (!net.has_geometry())
    throw InputError("VTK output needs the particles' positions and radii (a positions file or a LAMMPS atom dump)");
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
  if (snapshot.time || snapshot.step) {
    out << "    <FieldData>\n";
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
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out << "      <PointData Scalars=\"radius\">\n";
  data_array(out, "Int64", "id", 1, n, [&](std::size_t p) { put(out, static_cast<std::int64_t>(net.id(static_cast<ParticleIndex>(p)))); });
  data_array(out, "Float64", "radius", 1, n, [&](std::size_t p) { put(out, net.radius(static_cast<ParticleIndex>(p))); });
  out << "      </PointData>\n";
  out << "      <CellData Scalars=\"force\">\n";
  data_array(out, "Float64", "force", 1, c, [&](std::size_t k) { put(out, net.force(k)); });
  data_array(out, "Float64", "force_normalized", 1, c, [&](std::size_t k) { put(out, net.force(k) / graph_scale); });
  data_array(out, "Float64", "cluster_birth", 1, c, [&](std::size_t k) { put(out, births[k]); });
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
  out << "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n";
}

void write_vtk_file(const std::filesystem::path& path, const topology::Snapshot& snapshot,
                    const topology::FiltrationOptions& options) {
  write_file_atomically(path, [&](std::ostream& out) { write_vtk_polydata(out, snapshot, options); });
}

}  // namespace forcenet::io
