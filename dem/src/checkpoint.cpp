// Checkpoints: the whole dynamic state in a binary format that restores the
// same bits, so a resumed run equals one never stopped (--resume).
#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>

#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

namespace {


template <class T>
void write_pod(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
void read_pod(std::istream& in, T& value) {
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw InputError("checkpoint is truncated");
}
template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write_pod(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void read_vector(std::istream& in, std::vector<T>& v, std::uint64_t max_size) {
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > max_size) throw InputError("checkpoint is corrupt (an array is too long)");
  v.resize(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw InputError("checkpoint is truncated");
}

constexpr char kMagic[8] = {'F', 'N', 'D', 'E', 'M', 'S', 'T', '1'};

}  // namespace

template <int D>
void Simulation<D>::save_state(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  write_pod(out, static_cast<std::int32_t>(D));
  write_pod(out, static_cast<std::uint64_t>(radius_.size()));
  write_pod(out, static_cast<std::int32_t>(options_.integrator));
  write_pod(out, options_.dt);
  write_pod(out, options_.model.k_n);
  write_pod(out, options_.model.gamma_n);
  write_pod(out, options_.model.mu);
  write_pod(out, step_);
  write_pod(out, static_cast<std::uint8_t>(prepared_));
  write_pod(out, wall_speed_);
  write_pod(out, lo_);
  write_pod(out, hi_);
  write_vector(out, radius_);
  write_vector(out, mass_);
  write_vector(out, inv_inertia_);
  for (const auto* v : {&x_, &v_, &acc_, &d1_, &d2_, &d3_, &d4_}) write_vector(out, *v);
  for (const auto* v : {&w_, &wacc_, &s1_, &s2_, &s3_, &s4_}) write_vector(out, *v);
  // Springs: only pairs in touch carry one (the others are zero).
  std::vector<std::uint32_t> ti, tj;
  std::vector<V> txi;
  for (std::size_t k = 0; k < pair_i_.size(); ++k)
    if (!xi_[k].isZero(0.0)) {
      ti.push_back(pair_i_[k]);
      tj.push_back(pair_j_[k]);
      txi.push_back(xi_[k]);
    }
  write_vector(out, ti);
  write_vector(out, tj);
  write_vector(out, txi);
  write_vector(out, wall_xi_);
  if (!out) throw Error("could not write the simulation state");
}

template <int D>
void Simulation<D>::load_state(std::istream& in) {
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) throw InputError("not a forcenet DEM checkpoint");
  std::int32_t dim = 0, integrator = 0;
  std::uint64_t count = 0;
  read_pod(in, dim);
  read_pod(in, count);
  read_pod(in, integrator);
  Real dt = 0, k_n = 0, gamma_n = 0, mu = 0;
  read_pod(in, dt);
  read_pod(in, k_n);
  read_pod(in, gamma_n);
  read_pod(in, mu);
  if (dim != D || count != radius_.size() || integrator != static_cast<std::int32_t>(options_.integrator) ||
      dt != options_.dt || k_n != options_.model.k_n || gamma_n != options_.model.gamma_n || mu != options_.model.mu)
    throw InputError("checkpoint was written by a simulation with different parameters");
  std::uint8_t prepared = 0;
  read_pod(in, step_);
  read_pod(in, prepared);
  read_pod(in, wall_speed_);
  read_pod(in, lo_);
  read_pod(in, hi_);
  const std::uint64_t n = count;
  read_vector(in, radius_, n);
  read_vector(in, mass_, n);
  read_vector(in, inv_inertia_, n);
  for (auto* v : {&x_, &v_, &acc_, &d1_, &d2_, &d3_, &d4_}) read_vector(in, *v, n);
  for (auto* v : {&w_, &wacc_, &s1_, &s2_, &s3_, &s4_}) read_vector(in, *v, n);
  std::vector<std::uint32_t> ti, tj;
  std::vector<V> txi;
  const std::uint64_t max_pairs = n * n;
  read_vector(in, ti, max_pairs);
  read_vector(in, tj, max_pairs);
  read_vector(in, txi, max_pairs);
  if (ti.size() != tj.size() || ti.size() != txi.size()) throw InputError("checkpoint is corrupt (spring arrays)");
  read_vector(in, wall_xi_, n * 2 * D);
  for (std::size_t k = 0; k < ti.size(); ++k)
    if (ti[k] >= n || tj[k] >= n) throw InputError("checkpoint is corrupt (spring particle index)");
  inv_mass_.resize(n);
  lever_.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    inv_mass_[p] = 1.0 / mass_[p];
    lever_[p] = radius_[p] * radius_[p] * inv_inertia_[p];
  }
  f_.assign(n, V::Zero());
  torque_.assign(n, S::Zero());
  radius_max_ = *std::max_element(radius_.begin(), radius_.end());
  pair_i_ = std::move(ti);
  pair_j_ = std::move(tj);
  xi_ = std::move(txi);
  prepared_ = prepared != 0;
  // The list is rebuilt from the restored positions; springs carry over.
  // Results do not depend on when the list was built: non-touching pairs
  // add nothing and touching ones are summed in (i, j) order either way.
  build_neighbours();
  worst_overlap_ = 0;
}

template void Simulation<2>::save_state(std::ostream&) const;
template void Simulation<3>::save_state(std::ostream&) const;
template void Simulation<2>::load_state(std::istream&);
template void Simulation<3>::load_state(std::istream&);

}  // namespace forcenet::dem
