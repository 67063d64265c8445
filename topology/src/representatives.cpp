#include "forcenet/topology/representatives.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <iterator>
#include <map>
#include <limits>
#include <string>
#include <unordered_map>

#include "forcenet/error.hpp"
#include "adjacency_rows.hpp"
#include "gudhi_complex.hpp"

namespace forcenet::topology {

namespace {

using SimplexTree = detail::GudhiSimplexTree;
using Cohomology = detail::GudhiCohomology;

}  // namespace

Representatives::Representatives(const FilteredGraph& graph) : graph_(&graph) {
  max_hom_ = std::min(graph.max_hom, 2);
  origins_.resize(static_cast<std::size_t>(max_hom_) + 1);

  const std::size_t nv = graph.vertex_count();
  if (nv == 0) {
    offsets_.assign(1, 0);
    return;
  }

  // The same superlevel flag filtration as the GUDHI backend (forces enter as
  // -force, vertices before their edges), kept so that each pair's creating
  // simplex can be read back.
  // H1 needs the triangles that fill 3-cycles (when they are filled); nothing higher.
  SimplexTree st;
  detail::insert_flag_complex(st, graph, std::min(graph.max_simplex_dim, max_hom_ + 1));
  Cohomology pcoh(st, /*persistence_dim_max=*/true);

  // Ties in force are broken by GUDHI's total order, and a loop's
  // representative must use only contacts that precede its creating contact
  // in that order (a path through a tied contact that comes later may bound a
  // triangle of the same force).
  std::unordered_map<std::uint64_t, std::size_t> edge_order;
  auto edge_key = [](std::uint64_t a, std::uint64_t b) { return a < b ? (a << 32) | b : (b << 32) | a; };
  std::map<std::array<std::uint32_t, 3>, std::size_t> triangle_order;
  auto triangle_key = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::array<std::uint32_t, 3> t{a, b, c};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::vector<std::pair<std::size_t, std::array<std::uint32_t, 3>>> triangles;  // filtration order
  std::size_t position = 0;
  for (auto sh : st.filtration_simplex_range()) {
    if (st.dimension(sh) == 1) {
      std::uint64_t ends[2];
      int k = 0;
      for (auto vertex : st.simplex_vertex_range(sh)) ends[k++] = static_cast<std::uint64_t>(vertex);
      edge_order.emplace(edge_key(ends[0], ends[1]), position);
    } else if (st.dimension(sh) == 2 && max_hom_ >= 2) {
      std::array<std::uint32_t, 3> t{};
      int k = 0;
      for (auto vertex : st.simplex_vertex_range(sh)) t[static_cast<std::size_t>(k++)] = static_cast<std::uint32_t>(vertex);
      t = triangle_key(t[0], t[1], t[2]);
      triangle_order.emplace(t, position);
      triangles.emplace_back(position, t);
    }
    ++position;
  }
  if (max_hom_ >= 2) {
    // H2 representatives come from the homology side: reduce the boundary
    // matrix of the triangles (rows: edges by filtration position) column by
    // column in filtration order, remembering which triangles were added to
    // each column. A column that reduces to zero is a 2-cycle made of its own
    // triangle and earlier ones; the pairing equals the cohomology's, so
    // these are exactly the triangles that create H2 classes.
    const std::size_t nt = triangles.size();
    std::vector<std::vector<std::size_t>> reduced(nt), added(nt);  // sorted sets (edge positions / triangle indices)
    std::unordered_map<std::size_t, std::size_t> owner;            // lowest edge -> column that has it
    auto sym_diff = [](std::vector<std::size_t>& x, const std::vector<std::size_t>& y) {
      std::vector<std::size_t> out;
      out.reserve(x.size() + y.size());
      std::set_symmetric_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(out));
      x.swap(out);
    };
    for (std::size_t c = 0; c < nt; ++c) {
      const auto& t = triangles[c].second;
      auto& col = reduced[c];
      col = {edge_order.at(edge_key(t[0], t[1])), edge_order.at(edge_key(t[0], t[2])),
             edge_order.at(edge_key(t[1], t[2]))};
      std::sort(col.begin(), col.end());
      added[c] = {c};
      for (;;) {
        if (col.empty()) break;
        const auto it = owner.find(col.back());
        if (it == owner.end()) break;
        sym_diff(col, reduced[it->second]);
        sym_diff(added[c], added[it->second]);
      }
      if (col.empty()) {
        auto& cycle = void_cycles_[triangles[c].first];
        for (auto k : added[c]) cycle.push_back(triangles[k].second);
        std::sort(cycle.begin(), cycle.end());
        added[c].clear();  // a cycle column is never added to another
        added[c].shrink_to_fit();
      } else {
        owner.emplace(col.back(), c);
      }
    }
  }
  std::vector<std::size_t> order_of_rank(graph.edges.size());
  for (std::size_t r = 0; r < graph.edges.size(); ++r)
    order_of_rank[r] = edge_order.at(edge_key(graph.edges[r].u, graph.edges[r].v));
  detail::build_adjacency_rows(graph, offsets_, neighbors_, [&](std::size_t rank, std::uint32_t w) {
    return Neighbor{w, graph.edges[rank].value, order_of_rank[rank]};
  });

  pcoh.init_coefficients(2);
  pcoh.compute_persistent_cohomology(0.0);

  for (const auto& [birth_sh, death_sh, coeff] : pcoh.get_persistent_pairs()) {
    (void)coeff;
    const int k = st.dimension(birth_sh);
    if (k > max_hom_) continue;
    Origin o;
    o.point.birth = -st.filtration(birth_sh);
    if (death_sh == SimplexTree::null_simplex()) {
      o.point.essential = true;
      o.point.death = 0;
    } else {
      o.point.death = -st.filtration(death_sh);
      if (!(o.point.birth > o.point.death)) continue;  // zero-length pairs are dropped
    }
    std::vector<std::uint32_t> vertices;
    for (auto vertex : st.simplex_vertex_range(birth_sh)) vertices.push_back(static_cast<std::uint32_t>(vertex));
    std::sort(vertices.begin(), vertices.end());
    o.u = vertices.front();
    o.v = vertices.back();
    o.w = vertices[vertices.size() / 2];
    if (k == 1) o.order = edge_order.at(edge_key(o.u, o.v));
    if (k == 2) o.order = triangle_order.at(triangle_key(o.u, o.w, o.v));
    origins_[static_cast<std::size_t>(k)].push_back(o);
  }
  // Canonical order; equal points (interchangeable) by their creating simplex,
  // so the numbering is reproducible.
  for (auto& list : origins_) {
    std::sort(list.begin(), list.end(), [](const Origin& a, const Origin& b) {
      if (a.point.essential != b.point.essential) return !a.point.essential;
      if (a.point.birth != b.point.birth) return a.point.birth > b.point.birth;
      if (a.point.death != b.point.death) return a.point.death > b.point.death;
      if (a.u != b.u) return a.u < b.u;
      if (a.v != b.v) return a.v < b.v;
      return a.w < b.w;
    });
  }
}

std::size_t Representatives::size(int dim) const {
  if (dim < 0 || dim > max_hom_) return 0;
  return origins_[static_cast<std::size_t>(dim)].size();
}

const Representatives::Origin& Representatives::origin(int dim, std::size_t index) const {
  if (dim < 0 || dim > 2)
    throw InputError("representatives exist for H0 (clusters), H1 (loops) and H2 (voids) only, not H" +
                     std::to_string(dim));
  if (dim > max_hom_)
    throw InputError("H" + std::to_string(dim) + " was not computed (--max-hom " + std::to_string(max_hom_) + ")");
  const auto& list = origins_[static_cast<std::size_t>(dim)];
  if (index >= list.size())
    throw InputError("point " + std::to_string(index) + " does not exist: diagram H" + std::to_string(dim) + " has " +
                     std::to_string(list.size()) + " points (numbered from 0)");
  return list[index];
}

const DiagramPoint& Representatives::point(int dim, std::size_t index) const { return origin(dim, index).point; }

Diagram Representatives::diagram(int dim) const {
  Diagram d;
  d.dim = dim;
  if (dim < 0 || dim > max_hom_) return d;
  for (const auto& o : origins_[static_cast<std::size_t>(dim)]) {
    if (o.point.essential) d.essential.push_back(o.point.birth);
    else d.pairs.push_back({o.point.birth, o.point.death});
  }
  return d;
}

std::vector<std::size_t> Representatives::top(int dim, std::size_t n) const {
  std::vector<std::size_t> order(size(dim));
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  if (order.empty()) return order;
  const auto& list = origins_[static_cast<std::size_t>(dim)];
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return list[a].point.persistence() > list[b].point.persistence();
  });
  order.resize(std::min(n, order.size()));
  return order;
}

std::vector<ParticleIndex> Representatives::component(std::uint32_t start, Force threshold, bool inclusive) const {
  std::vector<char> seen(graph_->vertex_count(), 0);
  std::vector<std::uint32_t> stack{start};
  std::vector<ParticleIndex> members;
  seen[start] = 1;
  while (!stack.empty()) {
    const auto x = stack.back();
    stack.pop_back();
    members.push_back(graph_->vertex_particle[x]);
    for (std::size_t k = offsets_[x]; k < offsets_[x + 1]; ++k) {
      const auto& nb = neighbors_[k];
      const bool present = inclusive ? nb.value >= threshold : nb.value > threshold;
      if (present && !seen[nb.vertex]) {
        seen[nb.vertex] = 1;
        stack.push_back(nb.vertex);
      }
    }
  }
  std::sort(members.begin(), members.end());
  return members;
}

ClusterRepresentative Representatives::cluster(std::size_t index) const {
  const auto& o = origin(0, index);
  ClusterRepresentative r;
  r.point = o.point;
  r.at_birth = component(o.u, o.point.birth, /*inclusive=*/true);
  r.before_death = component(o.u, o.point.death, /*inclusive=*/false);
  return r;
}

CycleRepresentative Representatives::cycle(std::size_t index) const {
  const auto& o = origin(1, index);
  CycleRepresentative r;
  r.point = o.point;
  // The class was created by the contact (u, v) at f = b: u and v were already
  // joined by contacts before it in the filtration order (all with f >= b),
  // and any such path closed by (u, v) is a cycle that carries the class: two
  // choices differ by a cycle of older classes. A shortest path (fewest
  // contacts, by breadth-first search) keeps the loop tight.
  constexpr std::uint32_t kUnseen = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> parent(graph_->vertex_count(), kUnseen);
  std::deque<std::uint32_t> queue{o.u};
  parent[o.u] = o.u;
  while (!queue.empty() && parent[o.v] == kUnseen) {
    const auto x = queue.front();
    queue.pop_front();
    for (std::size_t k = offsets_[x]; k < offsets_[x + 1]; ++k) {
      const auto& nb = neighbors_[k];
      // Only contacts before the creating one (which itself closes the loop).
      if (nb.order >= o.order || parent[nb.vertex] != kUnseen) continue;
      parent[nb.vertex] = x;
      queue.push_back(nb.vertex);
    }
  }
  if (parent[o.v] == kUnseen) throw Error("internal: the contact that created an H1 class closes no cycle");
  for (auto x = o.v; x != o.u; x = parent[x]) r.cycle.push_back(graph_->vertex_particle[x]);
  r.cycle.push_back(graph_->vertex_particle[o.u]);
  std::reverse(r.cycle.begin(), r.cycle.end());  // u first, then around to v
  return r;
}

VoidRepresentative Representatives::void_boundary(std::size_t index) const {
  const auto& o = origin(2, index);
  VoidRepresentative r;
  r.point = o.point;
  const auto it = void_cycles_.find(o.order);
  if (it == void_cycles_.end()) throw Error("internal: the triangle that created an H2 class closes no 2-cycle");
  for (const auto& t : it->second) {
    std::array<ParticleIndex, 3> p{graph_->vertex_particle[t[0]], graph_->vertex_particle[t[1]],
                                   graph_->vertex_particle[t[2]]};
    std::sort(p.begin(), p.end());
    r.triangles.push_back(p);
    r.particles.insert(r.particles.end(), p.begin(), p.end());
  }
  std::sort(r.triangles.begin(), r.triangles.end());
  std::sort(r.particles.begin(), r.particles.end());
  r.particles.erase(std::unique(r.particles.begin(), r.particles.end()), r.particles.end());
  return r;
}

}  // namespace forcenet::topology
