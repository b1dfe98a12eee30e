// The per-step kernels of World, as templates over the features a scene uses. Included once,
// at the end of world.cpp. Signs and frames: see conventions.h.
//
// Pass 1 (compute_pair_forces): parallel over rows i. For each pair (i, j) of row i, the
//   contact (or bond) force on i is computed, added to i's own sum, and stored for j. Wall
//   contacts of i are computed in the same loop. Every pair and bond is written by exactly
//   one iteration, so there are no races.
// Pass 2 (gather_and_integrate): parallel over particles. Each particle adds the stored forces
//   of the pairs where it is j (in pair order), gravity and damping, then takes the leapfrog
//   step and is checked for stability and for leaving the domain.

namespace demcal {

namespace {

// Contact law: elastic normal force F_n [N] (compression positive) and shear stiffness [N/m]
// at overlap un > 0. kn, ks are the per-pair constants of World::rebuild():
//   Hertz: F_n = kn un sqrt(un), k_s = ks sqrt(un)  (kn = C_n sqrt(R~), ks = C_s sqrt(R~))
//   linear: F_n = kn un, k_s = ks.
template <ContactLaw kLaw>
inline void contact_law(double kn, double ks, double un, double& fn, double& kshear,
                        double& root) {
  if constexpr (kLaw == ContactLaw::kHertzMindlin) {
    root = std::sqrt(un);
    fn = kn * un * root;
    kshear = ks * root;
  } else {
    root = 1.0;
    fn = kn * un;
    kshear = ks;
  }
}

// Dashpot force [N] to subtract from F_n: damp is World's pair_damp_ (c sqrt(S m*) without the
// overlap dependence), vn the separation speed [m/s].
template <ContactLaw kLaw>
inline double dashpot_force(double damp, double root, double vn) {
  if constexpr (kLaw == ContactLaw::kHertzMindlin) return damp * std::sqrt(root) * vn;
  else return damp * vn;
}

inline double clamp_abs(double v, double limit) {
  return v > limit ? limit : (v < -limit ? -limit : v);
}

inline double sign_of(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

}  // namespace

template <ContactLaw kLaw, bool kBonds, bool kRotation, bool kDashpot>
void World::compute_pair_forces() {
  const double dt = dt_;
  const Vec2* pos = pos_.data();
  const Vec2* vel = vel_.data();
  const double* omega = omega_.data();
  const double* radius = radius_.data();
  const int32_t* row = row_start_.data();
  const int32_t* pj = pair_j_.data();
  const int32_t* pbond = pair_bond_.data();
  const double* psum = pair_sum_r_.data();
  const double* pkn = pair_kn_.data();
  const double* pks = pair_ks_.data();
  const double* pmu = pair_mu_.data();
  const double* pdamp = pair_damp_.data();
  double* pshear = pair_shear_.data();
  PairForce* pforce = pair_force_.data();
  Bond* bonds = bonds_.data();
  const int32_t* wrow = wrow_start_.data();
  const bool any_walls = !walls_.empty();

  const int* part = balance_pairs_.bounds();
  const int nparts = balance_pairs_.parts();
#pragma omp parallel num_threads(threads_)
  {
    std::vector<BondBreak>& my_breaks = thread_breaks_[thread_id()];
    const int nt = team_size();
    const double t0 = nparts > 1 ? wall_seconds() : 0.0;
    for (int blk = thread_id(); blk < nparts; blk += nt)
    for (int i = part[blk]; i < part[blk + 1]; ++i) {
      Vec2 fi{0.0, 0.0};
      double ti = 0.0;
      const Vec2 xi = pos[i];
      const Vec2 vi = vel[i];
      const double wi = kRotation ? omega[i] : 0.0;
      const double ri = radius[i];
      const int pend = row[i + 1];
      for (int p = row[i]; p < pend; ++p) {
        const int j = pj[p];
        const Vec2 dx = pos[j] - xi;
        const double d2 = dot(dx, dx);
        const double sr = psum[p];
        int b = -1;
        if constexpr (kBonds) {
          b = pbond[p];
          if (b >= 0 && !bonds[b].intact) b = -1;
        }
        // d2 == 0 (coincident centres, rejected at set-up) would have no normal: no force.
        if ((b < 0 && d2 >= sr * sr) || d2 == 0.0) {
          pshear[p] = 0.0;
          pforce[p] = PairForce{0.0, 0.0, 0.0};
          continue;
        }
        const double d = std::sqrt(d2);
        const Vec2 nrm = dx * (1.0 / d);
        const Vec2 t = perp(nrm);
        const double un = sr - d;
        const Vec2 dv = vel[j] - vi;
        double vt = dot(dv, t);
        double ai = ri, aj = radius[j];
        if constexpr (kRotation) {
          ai = ri - 0.5 * un;
          aj = aj - 0.5 * un;
          vt -= wi * ai + omega[j] * aj;
        }
        double fn = 0.0, kshear = 0.0, root = 0.0;
        if (un > 0.0) {
          contact_law<kLaw>(pkn[p], pks[p], un, fn, kshear, root);
          if constexpr (kDashpot) fn -= dashpot_force<kLaw>(pdamp[p], root, dot(dv, nrm));
        }
        double fs = pshear[p];
        bool as_contact = true;
        if constexpr (kBonds) {
          if (b >= 0) {
            Bond& bd = bonds[b];
            const double stretch = d - bd.length;
            const double tension = stretch > 0.0 ? bd.normal_stiffness * stretch : 0.0;
            const double fs_bond = fs + bd.shear_stiffness * vt * dt;
            const bool broke_t = tension >= bd.max_tension;
            const double shear_limit =
                bd.coulomb ? bd.max_shear + pmu[p] * (fn > 0.0 ? fn : 0.0) : bd.max_shear;
            const bool broke_s = std::abs(fs_bond) >= shear_limit;
            if (!broke_t && !broke_s) {
              fn -= tension;
              fs = fs_bond;
              as_contact = false;
            } else {
              bd.intact = false;
              my_breaks.push_back(BondBreak{step_, b, i, j, xi + 0.5 * dx,
                                            broke_t ? BreakMode::kTension : BreakMode::kShear});
              // The pair continues as a contact this very step: the stored shear force is
              // carried over, incremented with the contact stiffness and limited by friction.
              if (un <= 0.0) {
                pshear[p] = 0.0;
                pforce[p] = PairForce{0.0, 0.0, 0.0};
                continue;
              }
            }
          }
        }
        if (as_contact) {
          if (fn < 0.0) fn = 0.0;  // an unbonded contact never pulls
          fs = clamp_abs(fs + kshear * vt * dt, pmu[p] * fn);
        }
        pshear[p] = fs;
        const Vec2 f = fs * t - fn * nrm;  // force on i
        fi += f;
        if constexpr (kRotation) ti += ai * fs;
        pforce[p] = PairForce{f.x, f.y, aj * fs};
      }
      if (any_walls) {
        for (int c = wrow[i]; c < wrow[i + 1]; ++c) {
          const LineWall& w = walls_[wc_wall_[c]];
          const Vec2 q = closest_point_on_segment(w.p1, w.p2, xi);
          const Vec2 dx = q - xi;  // from the particle to the wall
          const double d2 = dot(dx, dx);
          if (d2 >= ri * ri || d2 == 0.0) {
            wc_shear_[c] = 0.0;
            wc_force_[c] = Vec2{};
            continue;
          }
          const double d = std::sqrt(d2);
          const Vec2 nrm = dx * (1.0 / d);
          const Vec2 t = perp(nrm);
          const double un = ri - d;
          const double ai = ri - 0.5 * un;
          const Vec2 dv = w.velocity - vi;
          double vt = dot(dv, t);
          if constexpr (kRotation) vt -= wi * ai;
          const PairConstants& pc = materials_.pair(material_[i], w.material);
          double kn = pc.normal_constant, ks = pc.shear_constant;
          if constexpr (kLaw == ContactLaw::kHertzMindlin) {
            const double sq = std::sqrt(2.0 * ri);  // R~ = 2 r for a flat wall
            kn *= sq;
            ks *= sq;
          }
          double fn, kshear, root;
          contact_law<kLaw>(kn, ks, un, fn, kshear, root);
          if constexpr (kDashpot) {
            if (pc.dashpot > 0.0) {
              const double sn = kLaw == ContactLaw::kHertzMindlin ? 1.5 * kn : kn;
              fn -= dashpot_force<kLaw>(pc.dashpot * std::sqrt(sn * mass_[i]), root,
                                        dot(dv, nrm));
            }
          }
          if (fn < 0.0) fn = 0.0;
          const double fs = clamp_abs(wc_shear_[c] + kshear * vt * dt, pc.friction * fn);
          wc_shear_[c] = fs;
          const Vec2 f = fs * t - fn * nrm;
          wc_force_[c] = f;
          fi += f;
          if constexpr (kRotation) ti += ai * fs;
        }
      }
      force_own_[i] = fi;
      if constexpr (kRotation) torque_own_[i] = ti;
    }
    if (nparts > 1 && nt == nparts) balance_pairs_.record(thread_id(), wall_seconds() - t0);
  }
}

template <bool kRotation, bool kLocal, bool kViscous, bool kGravity>
void World::gather_and_integrate() {
  const int n = num_particles();
  const double dt = dt_;
  const Vec2 g = options_.gravity;
  const double frac2 = options_.max_step_fraction * options_.max_step_fraction;
  const Box dom = domain_;
  const int32_t* trow = trow_start_.data();
  const int32_t* tp = tpair_.data();
  const PairForce* pforce = pair_force_.data();
  int bad = std::numeric_limits<int>::max();
  int lost = std::numeric_limits<int>::max();
  // Bounding box of the displacements since the last rebuild (exact min/max reductions).
  constexpr double kBig = std::numeric_limits<double>::max();
  double dlo_x = kBig, dlo_y = kBig, dhi_x = -kBig, dhi_y = -kBig;
  bool any_moved = false;

  const int* part = balance_integrate_.bounds();
  const int nparts = balance_integrate_.parts();
#pragma omp parallel num_threads(threads_) \
    reduction(min : bad, lost, dlo_x, dlo_y) reduction(max : dhi_x, dhi_y) \
    reduction(|| : any_moved)
  {
  const int nt = team_size();
  const double t0 = nparts > 1 ? wall_seconds() : 0.0;
  for (int blk = thread_id(); blk < nparts; blk += nt)
  for (int i = part[blk]; i < part[blk + 1]; ++i) {
    if (!active_[i]) continue;
    Vec2 f = force_own_[i];
    double tq = kRotation ? torque_own_[i] : 0.0;
    for (int q = trow[i]; q < trow[i + 1]; ++q) {
      const PairForce& pf = pforce[tp[q]];
      f.x -= pf.fx;
      f.y -= pf.fy;
      if constexpr (kRotation) tq += pf.torque_j;
    }
    contact_force_[i] = f;
    const double m = mass_[i];
    if constexpr (kGravity) f += m * g;
    const uint8_t fix = fix_[i];
    Vec2 v = vel_[i];
    if (fix) {
      const Group& grp = groups_[group_[i]];
      if (fix & kFixX) v.x = grp.velocity.x;
      else {
        double fx = f.x;
        if constexpr (kLocal) fx -= alpha_[i] * std::abs(fx) * sign_of(v.x);
        v.x += fx * inv_mass_[i] * dt;
        if constexpr (kViscous) v.x *= 1.0 - beta_[i];
      }
      if (fix & kFixY) v.y = grp.velocity.y;
      else {
        double fy = f.y;
        if constexpr (kLocal) fy -= alpha_[i] * std::abs(fy) * sign_of(v.y);
        v.y += fy * inv_mass_[i] * dt;
        if constexpr (kViscous) v.y *= 1.0 - beta_[i];
      }
      if constexpr (kRotation) {
        if (fix & kFixSpin) omega_[i] = grp.spin;
        else {
          double t = tq;
          if constexpr (kLocal) t -= alpha_[i] * std::abs(t) * sign_of(omega_[i]);
          double w = omega_[i] + t * inv_inertia_[i] * dt;
          if constexpr (kViscous) w *= 1.0 - beta_[i];
          omega_[i] = w;
        }
      }
    } else {
      if constexpr (kLocal) {
        const double a = alpha_[i];
        f.x -= a * std::abs(f.x) * sign_of(v.x);
        f.y -= a * std::abs(f.y) * sign_of(v.y);
      }
      v += f * (inv_mass_[i] * dt);
      if constexpr (kViscous) v = v * (1.0 - beta_[i]);
      if constexpr (kRotation) {
        double t = tq;
        if constexpr (kLocal) t -= alpha_[i] * std::abs(t) * sign_of(omega_[i]);
        double w = omega_[i] + t * inv_inertia_[i] * dt;
        if constexpr (kViscous) w *= 1.0 - beta_[i];
        omega_[i] = w;
      }
    }
    vel_[i] = v;
    const Vec2 step = v * dt;
    const Vec2 x = pos_[i] + step;
    pos_[i] = x;
    const double r = radius_[i];
    // NaN fails every comparison, so !(a <= b) also catches non-finite values.
    if (!(dot(step, step) <= frac2 * r * r) || !std::isfinite(omega_[i])) bad = std::min(bad, i);
    else if (!dom.contains(x)) lost = std::min(lost, i);
    const Vec2 moved = x - pos_at_build_[i];
    dlo_x = std::min(dlo_x, moved.x);
    dlo_y = std::min(dlo_y, moved.y);
    dhi_x = std::max(dhi_x, moved.x);
    dhi_y = std::max(dhi_y, moved.y);
    any_moved = true;
  }
  if (nparts > 1 && nt == nparts) balance_integrate_.record(thread_id(), wall_seconds() - t0);
  }

  if (bad != std::numeric_limits<int>::max()) {
    const double moved = norm(vel_[bad] * dt) / radius_[bad];
    status_.state = WorldState::kUnstable;
    status_.step = step_;
    status_.particle = id_of_[bad];
    status_.position = pos_[bad];
    std::ostringstream s;
    s << "particle " << id_of_[bad] << " at " << fmt_vec(pos_[bad]) << " moved " << moved
      << " radii in one step (limit " << options_.max_step_fraction
      << ") or has a non-finite state at step " << step_
      << "; reduce the time step (dt = " << dt_ << " s)";
    status_.message = s.str();
    return;
  }
  if (lost != std::numeric_limits<int>::max()) {
    if (options_.lost_particles == LostParticlePolicy::kStop) {
      status_.state = WorldState::kParticleLost;
      status_.step = step_;
      status_.particle = id_of_[lost];
      status_.position = pos_[lost];
      status_.message = "particle " + std::to_string(id_of_[lost]) + " left the domain at " +
                        fmt_vec(pos_[lost]) + " at step " + std::to_string(step_);
      return;
    }
    std::vector<int> out;
    for (int i = 0; i < n; ++i)
      if (active_[i] && !dom.contains(pos_[i])) out.push_back(i);
    remove_internal(out);
  }
  // Rebuild when a pair may have closed the skin. Only relative motion matters: for any two
  // particles |d_j - d_i| <= the diagonal of the bounding box of all displacements d since the
  // last rebuild, so a scene moving as a whole (free fall, a translating block) keeps its
  // list. A particle and a wall: |d_i - d_w| <= the farthest corner of that box from d_w,
  // against the larger wall skin.
  if (any_moved) {
    const double sx = dhi_x - dlo_x, sy = dhi_y - dlo_y;
    if (sx * sx + sy * sy >= skin_ * skin_) need_rebuild_ = true;
    const double ws2 = wall_skin_ * wall_skin_;
    for (std::size_t w = 0; w < walls_.size() && !need_rebuild_; ++w) {
      const Vec2 dw = walls_[w].displacement + walls_[w].velocity * dt - wall_disp_at_build_[w];
      const double fx = std::max(std::abs(dlo_x - dw.x), std::abs(dhi_x - dw.x));
      const double fy = std::max(std::abs(dlo_y - dw.y), std::abs(dhi_y - dw.y));
      if (fx * fx + fy * fy >= ws2) need_rebuild_ = true;
    }
  }

  if ((step_ + 1) % options_.check_every == 0) {
    const double ke = kinetic_energy();
    if (!std::isfinite(ke) ||
        (last_kinetic_ >= 0.0 && ke > kinetic_floor_ &&
         ke > options_.energy_growth_factor * std::max(last_kinetic_, 1e-300))) {
      status_.state = WorldState::kUnstable;
      status_.step = step_;
      std::ostringstream s;
      s << "kinetic energy grew from " << last_kinetic_ << " J to " << ke << " J within "
        << options_.check_every << " steps at step " << step_ << "; reduce the time step";
      status_.message = s.str();
      return;
    }
    last_kinetic_ = ke;
  }
}

void World::dispatch_pair_forces() {
  const bool bonds = !bonds_.empty() && bonds_intact_ > 0;
  const bool rot = options_.rotation;
  const bool dash = any_dashpot_;
#define DEMCAL_PAIR(L, B, R, D) \
  if (law_ == L && bonds == B && rot == R && dash == D) return compute_pair_forces<L, B, R, D>();
#define DEMCAL_PAIR_LAW(L)                                                              \
  DEMCAL_PAIR(L, false, false, false) DEMCAL_PAIR(L, false, false, true)                \
  DEMCAL_PAIR(L, false, true, false) DEMCAL_PAIR(L, false, true, true)                  \
  DEMCAL_PAIR(L, true, false, false) DEMCAL_PAIR(L, true, false, true)                  \
  DEMCAL_PAIR(L, true, true, false) DEMCAL_PAIR(L, true, true, true)
  DEMCAL_PAIR_LAW(ContactLaw::kHertzMindlin)
  DEMCAL_PAIR_LAW(ContactLaw::kLinear)
#undef DEMCAL_PAIR_LAW
#undef DEMCAL_PAIR
}

void World::dispatch_integrate() {
  const bool rot = options_.rotation, loc = any_local_, vis = any_viscous_;
  const bool grav = options_.gravity.x != 0.0 || options_.gravity.y != 0.0;
#define DEMCAL_INT(R, L, V, G) \
  if (rot == R && loc == L && vis == V && grav == G) return gather_and_integrate<R, L, V, G>();
#define DEMCAL_INT_R(R)                                                                      \
  DEMCAL_INT(R, false, false, false) DEMCAL_INT(R, false, false, true)                       \
  DEMCAL_INT(R, false, true, false) DEMCAL_INT(R, false, true, true)                         \
  DEMCAL_INT(R, true, false, false) DEMCAL_INT(R, true, false, true)                         \
  DEMCAL_INT(R, true, true, false) DEMCAL_INT(R, true, true, true)
  DEMCAL_INT_R(false)
  DEMCAL_INT_R(true)
#undef DEMCAL_INT_R
#undef DEMCAL_INT
}

}  // namespace demcal
