// The contact law of one compiled loop (internal to dem/src): the paper's
// Eq. (1) along the normal with the zero-force rule, Cundall-Strack friction
// with the Coulomb cap, and the damping limit. Shared by the pair loop
// (force_loop.hpp) and the wall contacts (wall_contacts.hpp), so a wall is a
// contact like any other, with an infinitely heavy partner.
#pragma once

#include <cmath>
#include <cstdint>

#include "contact_laws.hpp"
#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/types.hpp"

namespace forcenet::dem::detail {

// omega x n (2D: omega about z) and n x f, the two cross products a contact needs.
inline Vec<2> spin_cross(const Spin<2>& w, const Vec<2>& n) { return Vec<2>(-w[0] * n[1], w[0] * n[0]); }
inline Vec<3> spin_cross(const Spin<3>& w, const Vec<3>& n) { return w.cross(n); }
inline Spin<2> torque_of(const Vec<2>& n, const Vec<2>& f) { return Spin<2>(n[0] * f[1] - n[1] * f[0]); }
inline Spin<3> torque_of(const Vec<3>& n, const Vec<3>& f) { return n.cross(f); }

// kappa / dt of the damping limit (SimulationOptions::damping_limit); 0: no cap.
inline Real damping_kappa_dt(Real damping_limit, Real dt) { return damping_limit > 0 ? damping_limit / dt : 0.0; }

// The capped coefficient kappa / (dt * inverse mass) of one contact. Its
// partners and so its inverse masses do not change, so the neighbour build
// stores it per list pair (and per near-wall particle): a contact then
// divides only when the law needs it, and the value is the same bits as the
// division at the contact.
inline Real damping_cap(Real kappa_dt, Real inv_mass) { return kappa_dt / inv_mass; }

// Law: one of contact_laws.hpp (or a test's own).
template <int D, NormalForceLaw Law, ZeroForceRule Rule>
struct ContactLaw {
  using V = Vec<D>;

  Real k_n, gamma_n, k_t, gamma_t, mu;
  // Damping coefficients are capped at kappa / (dt * inverse effective mass)
  // (SimulationOptions::damping_limit): beyond that the explicit step would
  // overshoot the decay of the relative velocity it damps. 0: no cap.
  Real kappa_dt;
  Real xi_dt;                 // the time over which the springs integrate the slip this call
  std::uint64_t limited = 0;  // evaluations where the cap acted
  // The readings (ContactModel::spring_at_cap, slip): run-time values, not
  // template parameters, so they add no compiled loops. The block kernel
  // (pair_kernel.hpp) runs the defaults only and hands the others to the
  // scalar kernel (default_readings()).
  SpringAtCap spring_at_cap;
  bool rotational_slip;  // SlipVelocity::Full

  ContactLaw(const ContactModel& m, Real damping_limit, Real dt, Real spring_dt)
      : k_n(m.k_n), gamma_n(m.gamma_n), k_t(m.k_t), gamma_t(m.gamma_t), mu(m.mu),
        kappa_dt(damping_kappa_dt(damping_limit, dt)), xi_dt(spring_dt), spring_at_cap(m.spring_at_cap),
        rotational_slip(m.slip == SlipVelocity::Full) {}

  bool default_readings() const noexcept { return spring_at_cap == SpringAtCap::Rescale && rotational_slip; }

  // The rotational part of a pair's relative contact-point velocity, w x n
  // with w = r_i w_i + r_j w_j, which the slip velocity subtracts:
  // vc = vrel - slip_spin(w, n). Zero under SlipVelocity::Translational
  // (vrel - 0 is vrel to the bit). The walls, whose n is an axis, test
  // rotational_slip themselves (wall_contacts.hpp).
  V slip_spin(const Spin<D>& w, const V& n) const { return rotational_slip ? spin_cross(w, n) : V(V::Zero()); }

  // cap: damping_cap(kappa_dt, inv_mass), precomputed.
  Real damping_coefficient(Real coefficient, Real inv_mass, Real cap) {
    if (kappa_dt > 0 && coefficient * inv_mass > kappa_dt) {
      ++limited;
      return cap;
    }
    return coefficient;
  }

  // Along n (pointing to the particle the force acts on); vn > 0 means separating.
  Real normal(Real overlap, Real root, Real vn, Real inv_mass, Real cap) {
    const Real elastic = Law::elastic(k_n, overlap, root);
    const Real damping = -damping_coefficient(gamma_n * root, inv_mass, cap) * vn;
    if constexpr (Rule == ZeroForceRule::Literal) {
      return elastic >= std::abs(damping) ? elastic + damping : 0.0;
    } else {
      const Real f = elastic + damping;
      return f > 0 ? f : 0.0;
    }
  }

  // Cundall-Strack: integrate, project, test force, Coulomb cap; the spring
  // at the cap as spring_at_cap says (by default rescaled by the force's factor).
  V tangential(V& xi, const V& n, const V& vt, Real root, Real fn, Real inv_mass, Real cap) {
    xi += vt * xi_dt;
    xi -= n * n.dot(xi);
    const Real c_t = damping_coefficient(gamma_t * root, inv_mass, cap);
    V ft = -(k_t * root) * xi - c_t * vt;
    const Real coulomb = mu * fn;
    const Real ft2 = ft.squaredNorm();
    if (ft2 > coulomb * coulomb) {
      const Real s = coulomb / std::sqrt(ft2);
      ft *= s;
      if (spring_at_cap == SpringAtCap::Rescale) {
        xi *= s;
      } else if (spring_at_cap == SpringAtCap::Lammps) {
        // The spring alone carries the capped force less the damping:
        // -(k_t x^beta) xi - c_t v_t = ft. (No spring constant: nothing to set.)
        const Real k = k_t * root;
        if (k > 0) xi = -(ft + c_t * vt) / k;
      }  // None: the spring stays as integrated.
    }
    return ft;
  }
};

}  // namespace forcenet::dem::detail
