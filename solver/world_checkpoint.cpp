// Checkpoint of a World: the complete dynamic state in a small binary format.
//
// Layout (little-endian, as the machine writes it): magic "DEMCALCK", format version, then
// counts and arrays. Contact history is stored as (i, j, shear force) for every listed pair
// with a non-zero stored force, so a restarted world rebuilds its neighbour list and carries
// the history over exactly as an uninterrupted run would: the forces, and hence every later
// state, are bitwise identical.
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "solver/world.h"

namespace demcal {

namespace {

constexpr char kMagic[8] = {'D', 'E', 'M', 'C', 'A', 'L', 'C', 'K'};
// Version 2: the paper's models. Version 3 (written only when a scene has rolling resistance
// or parallel bonds, so that other checkpoints stay byte-identical) adds the rolling moments
// of the listed contacts and the force, shear force and moment of every parallel bond.
constexpr uint32_t kVersion = 2;
constexpr uint32_t kVersionExtended = 3;

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  put<uint64_t>(o, v.size());
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}
template <class T>
T get(std::istream& in) {
  T v{};
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw std::runtime_error("checkpoint is truncated");
  return v;
}
template <class T>
std::vector<T> get_vec(std::istream& in, uint64_t expected = UINT64_MAX) {
  const uint64_t n = get<uint64_t>(in);
  if (expected != UINT64_MAX && n != expected)
    throw std::runtime_error("checkpoint does not match this scene (array of " +
                             std::to_string(n) + " items, expected " + std::to_string(expected) +
                             ")");
  if (n > (uint64_t{1} << 34)) throw std::runtime_error("checkpoint is corrupt");
  std::vector<T> v(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
  if (!in) throw std::runtime_error("checkpoint is truncated");
  return v;
}

// Bonds and breaks are written field by field (no struct padding in the file, so that equal
// states give byte-identical checkpoints).
void put_bonds(std::ostream& o, const std::vector<Bond>& bonds) {
  put<uint64_t>(o, bonds.size());
  for (const Bond& b : bonds) {
    put(o, b.i);
    put(o, b.j);
    put(o, b.length);
    put(o, b.normal_stiffness);
    put(o, b.shear_stiffness);
    put(o, b.max_tension);
    put(o, b.max_shear);
    // Flags: bit 0 the Coulomb criterion, bit 1 the bond-and-contact shear spring, bit 2 a
    // compressive strength (its S A follows). A paper bond writes 0 or 1, as before.
    const bool crush = b.max_compression > 0.0;
    put<uint8_t>(o, static_cast<uint8_t>((b.coulomb ? 1 : 0) | (b.add_contact_shear ? 2 : 0) |
                                         (crush ? 4 : 0)));
    if (crush) put(o, b.max_compression);
    put<uint8_t>(o, b.intact ? 1 : 0);
  }
}
std::vector<Bond> get_bonds(std::istream& in) {
  const uint64_t n = get<uint64_t>(in);
  if (n > (uint64_t{1} << 32)) throw std::runtime_error("checkpoint is corrupt");
  std::vector<Bond> v(n);
  for (Bond& b : v) {
    b.i = get<int32_t>(in);
    b.j = get<int32_t>(in);
    b.length = get<double>(in);
    b.normal_stiffness = get<double>(in);
    b.shear_stiffness = get<double>(in);
    b.max_tension = get<double>(in);
    b.max_shear = get<double>(in);
    const uint8_t flags = get<uint8_t>(in);
    if (flags > 7) throw std::runtime_error("checkpoint is corrupt (bond flags)");
    b.coulomb = (flags & 1) != 0;
    b.add_contact_shear = (flags & 2) != 0;
    if (flags & 4) b.max_compression = get<double>(in);
    b.intact = get<uint8_t>(in) != 0;
  }
  return v;
}
void put_breaks(std::ostream& o, const std::vector<BondBreak>& breaks) {
  put<uint64_t>(o, breaks.size());
  for (const BondBreak& b : breaks) {
    put(o, b.step);
    put(o, b.bond);
    put(o, b.i);
    put(o, b.j);
    put(o, b.position);
    put<uint8_t>(o, static_cast<uint8_t>(b.mode));
  }
}
std::vector<BondBreak> get_breaks(std::istream& in) {
  const uint64_t n = get<uint64_t>(in);
  if (n > (uint64_t{1} << 32)) throw std::runtime_error("checkpoint is corrupt");
  std::vector<BondBreak> v(n);
  for (BondBreak& b : v) {
    b.step = get<int64_t>(in);
    b.bond = get<int32_t>(in);
    b.i = get<int32_t>(in);
    b.j = get<int32_t>(in);
    b.position = get<Vec2>(in);
    const uint8_t mode = get<uint8_t>(in);
    if (mode > 2) throw std::runtime_error("checkpoint is corrupt (break mode)");
    b.mode = static_cast<BreakMode>(mode);
  }
  return v;
}

}  // namespace

void World::save_state(std::ostream& out) const {
  const bool rolling = choice_.rolling;
  const bool parallel = bond_model_ == BondModel::kParallel && !parallel_.empty();
  out.write(kMagic, sizeof(kMagic));
  put(out, rolling || parallel ? kVersionExtended : kVersion);
  put<int64_t>(out, step_);
  put<double>(out, dt_);
  put<double>(out, last_kinetic_);
  put_vec(out, pos_);
  put_vec(out, vel_);
  put_vec(out, omega_);
  put_vec(out, active_);
  // Group motion and wall state (a servo may have changed them).
  put<uint64_t>(out, groups_.size());
  for (const Group& g : groups_) {
    put(out, g.velocity);
    put(out, g.spin);
  }
  put<uint64_t>(out, walls_.size());
  for (const LineWall& w : walls_) {
    put(out, w.p1);
    put(out, w.p2);
    put(out, w.velocity);
    put(out, w.displacement);
    put(out, w.force);
  }
  std::vector<double> friction;
  for (const Material& m : materials_.materials()) friction.push_back(m.friction);
  put_vec(out, friction);
  put_bonds(out, bonds_);
  put_breaks(out, breaks_);
  put_vec(out, contact_force_);
  // Contact history.
  std::vector<int32_t> hi, hj;
  std::vector<double> hs, hr;
  const int n = num_particles();
  if (!row_start_.empty())
    for (int i = 0; i < n; ++i)
      for (int p = row_start_[i]; p < row_start_[i + 1]; ++p)
        if (pair_shear_[p] != 0.0 || (rolling && pair_roll_[p] != 0.0)) {
          hi.push_back(i);
          hj.push_back(pair_j_[p]);
          hs.push_back(pair_shear_[p]);
          if (rolling) hr.push_back(pair_roll_[p]);
        }
  put_vec(out, hi);
  put_vec(out, hj);
  put_vec(out, hs);
  std::vector<int32_t> wi, ww;
  std::vector<double> ws, wr;
  if (!wrow_start_.empty())
    for (int i = 0; i < n; ++i)
      for (int c = wrow_start_[i]; c < wrow_start_[i + 1]; ++c)
        if (wc_shear_[c] != 0.0 || (rolling && wc_roll_[c] != 0.0)) {
          wi.push_back(i);
          ww.push_back(wc_wall_[c]);
          ws.push_back(wc_shear_[c]);
          if (rolling) wr.push_back(wc_roll_[c]);
        }
  put_vec(out, wi);
  put_vec(out, ww);
  put_vec(out, ws);
  if (rolling || parallel) {
    put<uint8_t>(out, rolling ? 1 : 0);
    put<uint8_t>(out, parallel ? 1 : 0);
    if (rolling) {
      put_vec(out, hr);
      put_vec(out, wr);
    }
    if (parallel) {
      std::vector<double> state;
      state.reserve(3 * parallel_.size());
      for (const ParallelBond& pb : parallel_) {
        state.push_back(pb.normal_force);
        state.push_back(pb.shear_force);
        state.push_back(pb.moment);
      }
      put_vec(out, state);
    }
  }
  if (!out) throw std::runtime_error("could not write the checkpoint");
}

void World::load_state(std::istream& in) {
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw std::runtime_error("not a demcal checkpoint");
  const uint32_t version = get<uint32_t>(in);
  if (version != kVersion && version != kVersionExtended)
    throw std::runtime_error("unsupported checkpoint version");
  const std::size_t n = radius_.size();
  step_ = get<int64_t>(in);
  dt_ = get<double>(in);
  last_kinetic_ = get<double>(in);
  pos_ = get_vec<Vec2>(in, n);
  vel_ = get_vec<Vec2>(in, n);
  omega_ = get_vec<double>(in, n);
  active_ = get_vec<uint8_t>(in, n);
  if (get<uint64_t>(in) != groups_.size())
    throw std::runtime_error("checkpoint does not match this scene (groups)");
  for (Group& g : groups_) {
    g.velocity = get<Vec2>(in);
    g.spin = get<double>(in);
  }
  if (get<uint64_t>(in) != walls_.size())
    throw std::runtime_error("checkpoint does not match this scene (walls)");
  for (LineWall& w : walls_) {
    w.p1 = get<Vec2>(in);
    w.p2 = get<Vec2>(in);
    w.velocity = get<Vec2>(in);
    w.displacement = get<Vec2>(in);
    w.force = get<Vec2>(in);
  }
  const auto friction = get_vec<double>(in, materials_.size());
  for (int m = 0; m < materials_.size(); ++m)
    if (materials_[m].friction != friction[m]) materials_.set_friction(m, friction[m]);
  bonds_ = get_bonds(in);
  breaks_ = get_breaks(in);
  contact_force_ = get_vec<Vec2>(in, n);
  bonds_intact_ = 0;
  for (const Bond& b : bonds_) bonds_intact_ += b.intact ? 1 : 0;
  num_active_ = 0;
  for (uint8_t a : active_) num_active_ += a ? 1 : 0;
  const auto hi = get_vec<int32_t>(in);
  const auto hj = get_vec<int32_t>(in, hi.size());
  const auto hs = get_vec<double>(in, hi.size());
  const auto wi = get_vec<int32_t>(in);
  const auto ww = get_vec<int32_t>(in, wi.size());
  const auto ws = get_vec<double>(in, wi.size());
  const bool rolling = choice_.rolling;
  const bool parallel = bond_model_ == BondModel::kParallel && !parallel_.empty();
  std::vector<double> hr, wr;
  if ((rolling || parallel) != (version == kVersionExtended))
    throw std::runtime_error("checkpoint does not match this scene (rolling resistance or "
                             "parallel bonds)");
  if (version == kVersionExtended) {
    if ((get<uint8_t>(in) != 0) != rolling || (get<uint8_t>(in) != 0) != parallel)
      throw std::runtime_error("checkpoint does not match this scene (rolling resistance or "
                               "parallel bonds)");
    if (rolling) {
      hr = get_vec<double>(in, hi.size());
      wr = get_vec<double>(in, wi.size());
    }
    if (parallel) {
      if (bonds_.size() != parallel_.size())
        throw std::runtime_error("checkpoint does not match this scene (parallel bonds)");
      const auto state = get_vec<double>(in, 3 * parallel_.size());
      for (std::size_t k = 0; k < parallel_.size(); ++k) {
        parallel_[k].normal_force = state[3 * k];
        parallel_[k].shear_force = state[3 * k + 1];
        parallel_[k].moment = state[3 * k + 2];
      }
    }
  }
  // Present the saved history as the "old" lists of the next rebuild, which transfers it.
  row_start_.assign(n + 1, 0);
  for (int32_t i : hi) {
    if (i < 0 || static_cast<std::size_t>(i) >= n) throw std::runtime_error("checkpoint is corrupt");
    ++row_start_[i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) row_start_[i + 1] += row_start_[i];
  pair_j_ = hj;
  pair_shear_ = hs;  // saved in row order, so already grouped by i and sorted by j
  pair_roll_ = hr;
  wrow_start_.assign(n + 1, 0);
  for (int32_t i : wi) {
    if (i < 0 || static_cast<std::size_t>(i) >= n) throw std::runtime_error("checkpoint is corrupt");
    ++wrow_start_[i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) wrow_start_[i + 1] += wrow_start_[i];
  wc_wall_ = ww;
  wc_shear_ = ws;
  wc_roll_ = wr;
  status_ = WorldStatus{};
  ++version_;
  set_time_step(dt_);
  rebuild();
}

}  // namespace demcal
