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
//
// With AVX2 (pair_simd.h), a thread takes the pairs of its rows in chunks of kChunk and
// computes them four at a time, in pair order: each lane does the operations of the scalar
// code for one pair, in the same order and without fusion, and writes the pair's state and
// force. Contact and parallel bonds are computed in their lanes too; a lane whose bond breaks
// goes to the scalar code of that pair. Then each row sums its pairs' terms in
// pair order, as the scalar kernel does, in a branch-free scan (a data-dependent loop per row
// cost more than the arithmetic); a pair that is apart adds zeros, which leaves a sum bitwise
// unchanged (a sum that starts at +0.0 never becomes -0.0).
// So both paths give the same bits (tests/test_physics_determinism.cpp compares them;
// WorldOptions::vector_pairs = false selects the scalar kernel).
template <class Model>
void World::compute_pair_forces() {
  using Normal = typename Model::Normal;
  using Dashpot = typename Model::Dashpot;
  constexpr bool kRotation = Model::kRotation;
  constexpr bool kRolling = Model::kRolling;
  constexpr bool kContactBonds = Model::kBonds == contact::BondKind::kContact;
  constexpr bool kParallelBonds = Model::kBonds == contact::BondKind::kParallel;
  constexpr bool kMoments = kParallelBonds || kRolling;
  const double dt = dt_;
  const Vec2* pos = pos_.data();
  const Vec2* vel = vel_.data();
  const double* omega = omega_.data();
  const double* radius = radius_.data();
  const int32_t* row = row_start_.data();
  [[maybe_unused]] const int32_t* pi = pair_i_.data();  // the vector kernel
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

  // What pair p adds to the sums of its row particle i: the force on i, the torque of the
  // contact's shear force (ai F_s) and the moment of a parallel bond or rolling resistance,
  // added in that order.
  struct RowTerms {
    double fx = 0.0, fy = 0.0, t_contact = 0.0, t_moment = 0.0;
  };
  // Pair p of row i (the scalar code). Writes the pair's state and force; returns false for a
  // pair that adds nothing to i (apart, or a bond that broke with the pair apart).
  auto pair_scalar = [=, this](int p, int i, const Vec2 xi, const Vec2 vi, double wi, double ri,
                         std::vector<BondBreak>& my_breaks,
                         RowTerms& out) __attribute__((always_inline)) -> bool {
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
      return false;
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
            return false;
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
    out.fx = f.x;
    out.fy = f.y;
    double tj = aj * fs;
    if constexpr (kRotation) out.t_contact = ai * fs;
    if constexpr (kMoments) {
      const double m = m_bond + m_roll;  // moments on i; j receives -m
      out.t_moment = m;
      tj -= m;
    }
    pforce[p] = PairForce{f.x, f.y, tj};
    return true;
  };

  // The line-wall contacts of particle i, added to its sums.
  auto walls_of = [=, this](int i, const Vec2 xi, const Vec2 vi, double wi, double ri, Vec2& fi,
                      double& ti) {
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
  };

  // Row i with the scalar code.
  auto row_scalar = [=, this](int i, std::vector<BondBreak>& my_breaks) {
    Vec2 fi{0.0, 0.0};
    double ti = 0.0;
    const Vec2 xi = pos[i];
    const Vec2 vi = vel[i];
    const double wi = kRotation ? omega[i] : 0.0;
    const double ri = radius[i];
    const int pend = row[i + 1];
    for (int p = row[i]; p < pend; ++p) {
      RowTerms r;
      if (!pair_scalar(p, i, xi, vi, wi, ri, my_breaks, r)) continue;
      fi.x += r.fx;
      fi.y += r.fy;
      if constexpr (kRotation) ti += r.t_contact;
      if constexpr (kMoments) ti += r.t_moment;
    }
    if (any_walls) walls_of(i, xi, vi, wi, ri, fi, ti);
    force_own_[i] = fi;
    if constexpr (kRotation) torque_own_[i] = ti;
  };

#if DEMCAL_PAIR_SIMD
  static_assert(sizeof(PairForce) == 3 * sizeof(double), "PairForce is three packed doubles");
  constexpr int kChunk = 256;  // pairs per chunk: their terms (8 KB) stay in L1
  // Pair p of row i with the scalar code; its terms {fx, fy, t_contact, t_moment} into out.
  auto scalar_lane = [=, this](int p, int i, double* out, std::vector<BondBreak>& my_breaks) {
    RowTerms r;
    pair_scalar(p, i, pos[i], vel[i], kRotation ? omega[i] : 0.0, radius[i], my_breaks, r);
    out[0] = r.fx;
    out[1] = r.fy;
    out[2] = r.t_contact;
    out[3] = r.t_moment;
  };
  const Bond no_bond = [] { Bond b; b.intact = false; return b; }();
  const ParallelBond no_parallel{};
  // Pairs p .. p + 3 (lanes) of rows li[0..3]; their terms into buf (4 doubles per pair).
  auto pairs4 = [=, this](int p, const int32_t* li, double* buf, std::vector<BondBreak>& my_breaks) {
    using namespace simd;
    const int32_t* jj = pj + p;
    // Lanes with an intact bond: the bond is computed in its lane (its constants and state are
    // gathered here); a bond that breaks goes to the scalar code (fallback).
    int fallback = 0, bonded = 0, coulomb = 0, add_shear = 0;
    // The lanes' bonds (a lane without one reads the zeros of no_bond, masked out below).
    const Bond* bp[kLanes] = {&no_bond, &no_bond, &no_bond, &no_bond};
    const ParallelBond* qp[kLanes] = {&no_parallel, &no_parallel, &no_parallel, &no_parallel};
    if constexpr (Model::kAnyBonds) {
      // Without branches: whether a listed pair is bonded is as good as random here.
      for (int l = 0; l < kLanes; ++l) {
        const int b = pbond[p + l];
        const Bond* bd = b >= 0 ? bonds + b : &no_bond;
        const int has = bd->intact;  // no_bond is not intact
        bonded |= has << l;
        bp[l] = bd;
        if constexpr (kContactBonds) {
          coulomb |= (has & bd->coulomb) << l;
          add_shear |= (has & bd->add_contact_shear) << l;
        } else {
          qp[l] = b >= 0 ? parallel + b : &no_parallel;
        }
      }
    }
    V xj, yj, xi, yi;
    gather_xy(pos, jj, xj, yj);
    gather_xy(pos, li, xi, yi);
    const V sr = load(psum + p);
    const V dx = xj - xi, dy = yj - yi;
    const V d2 = dx * dx + dy * dy;
    // Apart: no bond and no overlap (or coincident centres, which have no normal).
    const V bonded_lanes = mask_of(bonded);
    const V apart = mask_or(mask_andnot(ge(d2, sr * sr), bonded_lanes), eq(d2, zero()));
    if (bits(apart) == 0xF) {  // (no lane has gone to the scalar code yet)
      const V z = zero();
      store(pshear + p, z);
      if constexpr (kRolling) store(proll + p, z);
      store_xyz(reinterpret_cast<double*>(pforce + p), z, z, z);
      store_aos4(buf, z, z, z, z);
      return;
    }
    V vxj, vyj, vxi, vyi;
    gather_xy(vel, jj, vxj, vyj);
    gather_xy(vel, li, vxi, vyi);
    const V d = sqrt(d2);
    const V inv = splat(1.0) / d;
    const V nx = dx * inv, ny = dy * inv;
    const V tx = neg(ny), ty = nx;
    const V un = sr - d;
    const V dvx = vxj - vxi, dvy = vyj - vyi;
    V vt = dvx * tx + dvy * ty;
    V ai = gather(radius, li), aj = gather(radius, jj);
    V wi = zero(), wj = zero();
    // omega_j once: for the rotation terms and for a parallel bond's dw = omega_j - wi.
    if constexpr (kRotation || kParallelBonds) wj = gather(omega, jj);
    if constexpr (kRotation) {
      wi = gather(omega, li);
      ai = ai - splat(0.5) * un;
      aj = aj - splat(0.5) * un;
      vt = vt - (wi * ai + wj * aj);
    }
    const V in_contact = gt(un, zero());
    const V kn = load(pkn + p), ks = load(pks + p);
    V fn, kshear;
    if constexpr (Model::kLaw == ContactLaw::kHertzMindlin) {
      const V root = sqrt(un);
      fn = kn * un * root;
      kshear = ks * root;
      if constexpr (Dashpot::kKind == contact::DashpotKind::kHertz)
        fn = fn - load(pdamp + p) * sqrt(root) * (dvx * nx + dvy * ny);
    } else {
      fn = kn * un;
      kshear = ks;
    }
    if constexpr (Dashpot::kKind == contact::DashpotKind::kConstant)
      fn = fn - load(pdamp + p) * (dvx * nx + dvy * ny);
    fn = select(in_contact, fn, zero());
    kshear = select(in_contact, kshear, zero());
    const V fs_old = load(pshear + p);
    // The contact bond (contact::contact_bond_step) in the bonded lanes.
    V fn_bond = zero(), fs_bond = zero();
    if constexpr (kContactBonds) {
      if (bonded) {
        const V stretch = d - member(bp, &Bond::length);
        const V tension = select(gt(stretch, zero()), member(bp, &Bond::normal_stiffness) * stretch, zero());
        const V k_bond = member(bp, &Bond::shear_stiffness) + select(mask_of(add_shear), kshear, zero());
        fs_bond = fs_old + k_bond * vt * splat(dt);
        const V broke_t = ge(tension, member(bp, &Bond::max_tension));
        const V max_shear = member(bp, &Bond::max_shear);
        const V limit = select(mask_of(coulomb),
                               max_shear + load(pmu + p) * select(gt(fn, zero()), fn, zero()),
                               max_shear);
        const V broke_s = ge(abs(fs_bond), limit);
        const V comp = member(bp, &Bond::max_compression);
        const V broke_c = mask_and(gt(comp, zero()), ge(fn, comp));
        fallback |= bits(mask_or(mask_or(broke_t, broke_s), broke_c)) & bonded;
        fn_bond = fn - tension;
      }
    }
    // The parallel bond (contact::parallel_bond_step) in the bonded lanes.
    V pb_fn = zero(), pb_fs = zero(), pb_m = zero();
    if constexpr (kParallelBonds) {
      if (bonded) {
        pb_fn = member(qp, &ParallelBond::normal_stiffness) * (member(bp, &Bond::length) - d);
        pb_fs = member(qp, &ParallelBond::shear_force) + member(qp, &ParallelBond::shear_stiffness) * vt * splat(dt);
        pb_m = member(qp, &ParallelBond::moment) + member(qp, &ParallelBond::bending_stiffness) * (wj - wi) * splat(dt);
        const V area = member(qp, &ParallelBond::area);
        const V sigma = neg(pb_fn) / area + abs(pb_m) * member(qp, &ParallelBond::radius) / member(qp, &ParallelBond::inertia);
        const V broke_t = ge(sigma, member(qp, &ParallelBond::tensile_strength));
        const V broke_s = ge(abs(pb_fs) / area, member(qp, &ParallelBond::cohesion) + pb_fn / area * member(qp, &ParallelBond::tan_friction));
        fallback |= bits(mask_or(broke_t, broke_s)) & bonded;
      }
    }
    fn = select(lt(fn, zero()), zero(), fn);
    const V lim = load(pmu + p) * fn;
    const V v = fs_old + kshear * vt * splat(dt);
    V fs = select(lt(v, neg(lim)), neg(lim), v);
    fs = select(gt(v, lim), lim, fs);
    V m_roll = zero();
    V roll_old = zero();
    if constexpr (kRolling) {
      roll_old = load(proll + p);
      const V rlim = load(proll_limit + p) * fn;
      const V mv = roll_old + load(proll_k + p) * kshear * (wj - wi) * splat(dt);
      m_roll = select(lt(mv, neg(rlim)), neg(rlim), mv);
      m_roll = select(gt(mv, rlim), rlim, m_roll);
    }
    V roll_store = m_roll;
    if constexpr (kContactBonds) {
      if (bonded) {  // an intact bond replaces the contact's tension, shear and rolling
        const V bm = bonded_lanes;
        fn = select(bm, fn_bond, fn);
        fs = select(bm, fs_bond, fs);
        m_roll = select(bm, zero(), m_roll);
        roll_store = select(bm, roll_old, roll_store);  // not written by a bonded pair
      }
    }
    if constexpr (kParallelBonds) {
      const V open = le(un, zero());  // the contact part of a pair apart is open
      fn = select(open, zero(), fn);
      fs = select(open, zero(), fs);
      m_roll = select(open, zero(), m_roll);
      roll_store = m_roll;
    }
    fs = select(apart, zero(), fs);  // the contact's shear force (stored)
    V ft = fs;                       // with an intact parallel bond's added
    V m_bond = zero();
    if constexpr (kParallelBonds) {
      if (bonded) {
        const V bm = bonded_lanes;
        fn = select(bm, fn + pb_fn, fn);
        ft = select(bm, fs + pb_fs, fs);
        m_bond = select(bm, pb_m, zero());
      }
    }
    V fx = ft * tx - fn * nx;
    V fy = ft * ty - fn * ny;
    V tj = aj * ft;
    V t1 = ai * ft;
    V t2 = zero();
    roll_store = select(apart, zero(), roll_store);
    if constexpr (kMoments) {
      m_roll = select(apart, zero(), m_roll);
      t2 = m_bond + m_roll;  // as the scalar code
      tj = tj - t2;
    }
    fx = select(apart, zero(), fx);
    fy = select(apart, zero(), fy);
    tj = select(apart, zero(), tj);
    t1 = select(apart, zero(), t1);
    t2 = select(apart, zero(), t2);
    store(pshear + p, fs);
    if constexpr (kRolling) store(proll + p, roll_store);
    store_xyz(reinterpret_cast<double*>(pforce + p), fx, fy, tj);
    store_aos4(buf, fx, fy, t1, t2);
    if constexpr (kParallelBonds) {
      // The new state of the bonds that hold (not of a lane with coincident centres, which
      // the scalar code leaves alone).
      const int holds = bonded & ~fallback & ~bits(apart);
      if (holds) {
        alignas(32) double nfn[kLanes], nfs[kLanes], nm[kLanes];
        _mm256_store_pd(nfn, pb_fn);
        _mm256_store_pd(nfs, pb_fs);
        _mm256_store_pd(nm, pb_m);
        for (int l = 0; l < kLanes; ++l) {
          if (!(holds & (1 << l))) continue;
          ParallelBond& pb = parallel[pbond[p + l]];
          pb.normal_force = nfn[l];
          pb.shear_force = nfs[l];
          pb.moment = nm[l];
        }
      }
    }
    if (fallback != 0) {
      alignas(32) double old_fs[kLanes], old_roll[kLanes];
      _mm256_store_pd(old_fs, fs_old);
      _mm256_store_pd(old_roll, roll_old);
      for (int l = 0; l < kLanes; ++l) {
        if (!(fallback & (1 << l))) continue;
        pshear[p + l] = old_fs[l];  // the state before this step, for the scalar code
        if constexpr (kRolling) proll[p + l] = old_roll[l];
        scalar_lane(p + l, li[l], buf + 4 * l, my_breaks);
      }
    }
  };
#endif

  const bool vector_pairs = DEMCAL_PAIR_SIMD && options_.vector_pairs;
  const int* part = balance_pairs_.bounds();
  const int nparts = balance_pairs_.parts();
#pragma omp parallel num_threads(threads_)
  {
    std::vector<BondBreak>& my_breaks = thread_breaks_[thread_id()];
    const int nt = team_size();
    const double t0 = nparts > 1 ? wall_seconds() : 0.0;
#if DEMCAL_PAIR_SIMD
    // A block's pairs in chunks (their terms stay in L1), then each row's sums: a scan over
    // the block's pairs in order that starts a row's sum at +0.0 at its first pair and stores
    // the running sum for the row at every pair (the last store is the row's sum; rows
    // without pairs keep the zeros written first). Lanes of the sums: fx, fy, torque.
    alignas(32) double buf[4 * kChunk];
    for (int blk = thread_id(); vector_pairs && blk < nparts; blk += nt) {
      const int i0 = part[blk], i1 = part[blk + 1];
      for (int r = i0; r < i1; ++r) {
        force_own_[r] = Vec2{0.0, 0.0};
        if constexpr (kRotation) torque_own_[r] = 0.0;
      }
      const int pa = row[i0], pb = row[i1];
      simd::V acc = simd::zero();
      int prev = -1;
      for (int c0 = pa; c0 < pb; c0 += kChunk) {
        const int c1 = std::min(c0 + kChunk, pb);
        int p = c0;
        for (; p + simd::kLanes <= c1; p += simd::kLanes)
          pairs4(p, pi + p, buf + 4 * (p - c0), my_breaks);
        for (; p < c1; ++p) scalar_lane(p, pi[p], buf + 4 * (p - c0), my_breaks);
        for (p = c0; p < c1; ++p) {
          const int r = pi[p];
          const simd::V term = simd::load(buf + 4 * (p - c0));
          const simd::V first = _mm256_castsi256_pd(_mm256_set1_epi64x(-int64_t{r != prev}));
          acc = simd::select(first, simd::zero(), acc);
          prev = r;
          // + {fx, fy, t_contact, t_moment}, then + {0, 0, t_moment, 0}: the scalar order in
          // the lanes read (fx, fy, torque); lane 3 is never read.
          acc = acc + term;
          if constexpr (kMoments)
            acc = acc + _mm256_blend_pd(simd::zero(), _mm256_permute4x64_pd(term, 0xFF), 0x4);
          _mm_storeu_pd(&force_own_[r].x, _mm256_castpd256_pd128(acc));
          if constexpr (kRotation) torque_own_[r] = _mm256_cvtsd_f64(_mm256_permute4x64_pd(acc, 0x2));
        }
      }
      if (any_walls) {
        for (int r = i0; r < i1; ++r) {
          if (wrow[r] == wrow[r + 1]) continue;
          Vec2 fi = force_own_[r];
          double ti = kRotation ? torque_own_[r] : 0.0;
          walls_of(r, pos[r], vel[r], kRotation ? omega[r] : 0.0, radius[r], fi, ti);
          force_own_[r] = fi;
          if constexpr (kRotation) torque_own_[r] = ti;
        }
      }
    }
#endif
    for (int blk = thread_id(); !vector_pairs && blk < nparts; blk += nt)
      for (int i = part[blk]; i < part[blk + 1]; ++i) row_scalar(i, my_breaks);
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
