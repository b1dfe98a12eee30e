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

inline double sign_of(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

}  // namespace

// The pair kernel of the contact model `Model` (contact/contact_model.h). Per pair: the
// normal law and dashpot (at overlap > 0), then the bond model (a contact bond replaces the
// contact's tension and shear while intact; a parallel bond adds its own force and moment),
// then Coulomb friction and rolling resistance for the pair as a contact. The operations of
// the paper's models are in the order of the first version, so their results are bitwise
// unchanged.
template <class Model>
void World::compute_pair_forces() {
  using Normal = typename Model::Normal;
  using Dashpot = typename Model::Dashpot;
  constexpr bool kRotation = Model::kRotation;
  constexpr bool kRolling = Model::kRolling;
  constexpr bool kContactBonds = Model::kBonds == contact::BondKind::kContact;
  constexpr bool kParallelBonds = Model::kBonds == contact::BondKind::kParallel;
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
  double* proll = pair_roll_.data();
  const double* proll_limit = pair_roll_limit_.data();
  const double* proll_k = pair_roll_k_.data();
  PairForce* pforce = pair_force_.data();
  Bond* bonds = bonds_.data();
  ParallelBond* parallel = parallel_.data();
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
        if constexpr (Model::kAnyBonds) {
          b = pbond[p];
          if (b >= 0 && !bonds[b].intact) b = -1;
        }
        // d2 == 0 (coincident centres, rejected at set-up) would have no normal: no force.
        if ((b < 0 && d2 >= sr * sr) || d2 == 0.0) {
          pshear[p] = 0.0;
          if constexpr (kRolling) proll[p] = 0.0;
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
          Normal::force(pkn[p], pks[p], un, fn, kshear, root);
          if constexpr (Model::kDashpot) fn -= Dashpot::force(pdamp[p], root, dot(dv, nrm));
        }
        double fs = pshear[p];
        bool as_contact = true;
        // Force and moment of an intact parallel bond (added to the contact's below).
        double fn_bond = 0.0, fs_bond = 0.0, m_bond = 0.0;
        bool bond_holds = false;
        if constexpr (kContactBonds) {
          if (b >= 0) {
            Bond& bd = bonds[b];
            const contact::BondStep st = contact::contact_bond_step(bd, d, vt, dt, pmu[p], kshear, fn, fs);
            if (st.intact) {
              as_contact = false;
            } else {
              bd.intact = false;
              my_breaks.push_back(BondBreak{step_, b, i, j, xi + 0.5 * dx, st.mode});
              // The pair continues as a contact this very step: the stored shear force is
              // carried over, incremented with the contact stiffness and limited by friction.
              if (un <= 0.0) {
                pshear[p] = 0.0;
                if constexpr (kRolling) proll[p] = 0.0;
                pforce[p] = PairForce{0.0, 0.0, 0.0};
                continue;
              }
            }
          }
        }
        if constexpr (kParallelBonds) {
          if (b >= 0) {
            Bond& bd = bonds[b];
            ParallelBond& pb = parallel[b];
            const contact::BondStep st = contact::parallel_bond_step(
                pb, bd.length, d, vt, omega[j] - wi, dt);
            if (st.intact) {
              fn_bond = pb.normal_force;
              fs_bond = pb.shear_force;
              m_bond = pb.moment;
              bond_holds = true;
            } else {
              bd.intact = false;
              my_breaks.push_back(BondBreak{step_, b, i, j, xi + 0.5 * dx, st.mode});
            }
          }
        }
        double m_roll = 0.0;
        if (as_contact) {
          if (kParallelBonds && un <= 0.0) {
            // A parallel-bonded pair apart: the contact part is open.
            fn = 0.0;
            fs = 0.0;
            if constexpr (kRolling) proll[p] = 0.0;
          } else {
            if (fn < 0.0) fn = 0.0;  // an unbonded contact never pulls
            fs = contact::coulomb_shear(fs, kshear, vt, dt, pmu[p], fn);
            if constexpr (kRolling) {
              m_roll = contact::LinearRolling::moment(proll[p], proll_k[p] * kshear,
                                                      omega[j] - wi, dt, proll_limit[p] * fn);
              proll[p] = m_roll;
            }
          }
        }
        pshear[p] = fs;
        if constexpr (kParallelBonds) {
          if (bond_holds) {
            fn += fn_bond;
            fs += fs_bond;
          }
        }
        const Vec2 f = fs * t - fn * nrm;  // force on i
        fi += f;
        double tj = aj * fs;
        if constexpr (kRotation) ti += ai * fs;
        if constexpr (kParallelBonds || kRolling) {
          const double m = m_bond + m_roll;  // moments on i; j receives -m
          ti += m;
          tj -= m;
        }
        pforce[p] = PairForce{f.x, f.y, tj};
      }
      if (any_walls) {
        for (int c = wrow[i]; c < wrow[i + 1]; ++c) {
          const LineWall& w = walls_[wc_wall_[c]];
          const Vec2 q = closest_point_on_segment(w.p1, w.p2, xi);
          const Vec2 dx = q - xi;  // from the particle to the wall
          const double d2 = dot(dx, dx);
          // A centre beyond a one-sided wall (line_wall.h) is pushed back along its normal.
          const bool crossed = crossed_wall(w, xi);  // false at once for a two-sided wall
          if (!crossed && (d2 >= ri * ri || d2 == 0.0)) {
            wc_shear_[c] = 0.0;
            if constexpr (kRolling) wc_roll_[c] = 0.0;
            wc_force_[c] = Vec2{};
            continue;
          }
          const double d = std::sqrt(d2);
          const Vec2 nrm = crossed ? -allowed_normal(w) : dx * (1.0 / d);
          const Vec2 t = perp(nrm);
          const double un = crossed ? ri + d : ri - d;
          const double ai = ri - 0.5 * un;
          const Vec2 dv = w.velocity - vi;
          double vt = dot(dv, t);
          if constexpr (kRotation) vt -= wi * ai;
          const PairConstants& pc = materials_.pair(material_[i], w.material);
          double kn = pc.wall_normal_constant, ks = pc.wall_shear_constant;
          if constexpr (Model::kLaw == ContactLaw::kHertzMindlin) {
            const double sq = std::sqrt(2.0 * ri);  // R~ = 2 r for a flat wall
            kn *= sq;
            ks *= sq;
          }
          double fn, kshear, root;
          Normal::force(kn, ks, un, fn, kshear, root);
          if constexpr (Model::kDashpot) {
            if (pc.dashpot_coefficient > 0.0) {
              fn -= pc.dashpot_coefficient * dot(dv, nrm);
            } else if (pc.dashpot > 0.0) {
              const double sn = Normal::kLaw == ContactLaw::kHertzMindlin ? 1.5 * kn : kn;
              fn -= Dashpot::force(pc.dashpot * std::sqrt(sn * mass_[i]), root, dot(dv, nrm));
            }
          }
          if (fn < 0.0) fn = 0.0;
          const double fs = contact::coulomb_shear(wc_shear_[c], kshear, vt, dt, pc.friction, fn);
          wc_shear_[c] = fs;
          const Vec2 f = fs * t - fn * nrm;
          wc_force_[c] = f;
          fi += f;
          if constexpr (kRotation) ti += ai * fs;
          if constexpr (kRolling) {
            // R_eff = r for a flat wall; the wall does not spin.
            const double m = contact::LinearRolling::moment(wc_roll_[c],
                                               pc.rolling_stiffness_factor * kshear * ri * ri,
                                               -wi, dt, pc.rolling_friction * ri * fn);
            wc_roll_[c] = m;
            ti += m;
          }
        }
      }
      force_own_[i] = fi;
      if constexpr (kRotation) torque_own_[i] = ti;
    }
    if (nparts > 1 && nt == nparts) balance_pairs_.record(thread_id(), wall_seconds() - t0);
  }
}

template <bool kRotation, bool kLocal, bool kViscous, World::BodyForce kBody>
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
    if constexpr (kBody != BodyForce::kNone) f += m * g;
    if constexpr (kBody == BodyForce::kGravityAndExternal) f += external_force_[i];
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
  contact::ContactModelChoice c = choice_;
  if (!bonds_.empty() && bonds_intact_ > 0)
    c.bonds = bond_model_ == BondModel::kParallel ? contact::BondKind::kParallel
                                                  : contact::BondKind::kContact;
  contact::with_contact_model(c, [&](auto model) { compute_pair_forces<decltype(model)>(); });
}

void World::dispatch_integrate() {
  const bool rot = rotation_, loc = any_local_, vis = any_viscous_;
  const BodyForce body = !external_force_.empty() ? BodyForce::kGravityAndExternal
                         : (options_.gravity.x != 0.0 || options_.gravity.y != 0.0) ? BodyForce::kGravity
                                                                                   : BodyForce::kNone;
  using enum BodyForce;
#define DEMCAL_INT(R, L, V, G) \
  if (rot == R && loc == L && vis == V && body == G) return gather_and_integrate<R, L, V, G>();
#define DEMCAL_INT_LV(R, L, V) \
  DEMCAL_INT(R, L, V, kNone) DEMCAL_INT(R, L, V, kGravity) DEMCAL_INT(R, L, V, kGravityAndExternal)
#define DEMCAL_INT_R(R)                                                   \
  DEMCAL_INT_LV(R, false, false) DEMCAL_INT_LV(R, false, true)            \
  DEMCAL_INT_LV(R, true, false) DEMCAL_INT_LV(R, true, true)
  DEMCAL_INT_R(false)
  DEMCAL_INT_R(true)
#undef DEMCAL_INT_R
#undef DEMCAL_INT_LV
#undef DEMCAL_INT
}

}  // namespace demcal
