# The benchmark scene variants, in one place for the scripts that run them (sourced by
# lammps_comparison.sh and model_cost.sh; needs $root, the project root).
#
#   write_bench_variant NAME OUT [STEPS]
#
# writes the scene NAME to OUT (put it in data/bench/, beside the originals, so that their
# relative particle paths still work), with `steps` set to STEPS when given. NAME is one of
# the scenes of data/bench (settle, compress, bonded) or a variant of them:
#   compress_norotation   the dense pile with the simulation's rotation = false
#   compress_nodashpot    restitution 1.0 (no contact dashpot)
#   compress_bare         both of those
#   compress_rolling      rolling resistance, rolling_friction 0.1
#   compress_fixed_spin   the material's rotation = false (grains that never spin)
#   compress_dashpot_c    a constant dashpot coefficient 0.5 N s/m instead of the restitution
#                         form (c_n of the same order as c sqrt(S_n m*) on this pile)
#   compress_linear       the linear law, k_n = k_s = 2e3 N/m (keeps dt = 1e-5 s below the
#                         critical step of these grains)
#   bonded_parallel       the bonded pile with parallel bonds about as stiff and strong as the
#                         contact bonds: a cement 1 mm thick (the grain size),
#                         kn_bar A = 5e5 Pa/m x 2 R t = 1 N/m for R = 1 mm against
#                         E_b pi r^2 / L = 0.8 N/m
write_bench_variant() {
  local name=$1 out=$2 steps=${3:-}
  local b=$root/data/bench
  local e=()
  [ -n "$steps" ] && e+=(-e "s/^steps = .*/steps = $steps/")
  local src=compress
  case $name in
    settle|compress|bonded) src=$name ;;
    compress_norotation) e+=(-e 's/^skin = .*/&\nrotation = false/') ;;
    compress_nodashpot) e+=(-e 's/^restitution = .*/restitution = 1.0/') ;;
    compress_bare) e+=(-e 's/^skin = .*/&\nrotation = false/' -e 's/^restitution = .*/restitution = 1.0/') ;;
    compress_rolling) e+=(-e 's/^friction = .*/&\nrolling_friction = 0.1/') ;;
    compress_fixed_spin) e+=(-e 's/^friction = .*/&\nrotation = false/') ;;
    compress_dashpot_c) e+=(-e 's/^restitution = .*/dashpot_coefficient = 0.5/') ;;
    compress_linear)
      e+=(-e 's/^contact = .*/contact = "linear"\nnormal_stiffness = 2.0e3\nshear_stiffness = 2.0e3/'
          -e '/^shear_modulus/d' -e '/^poisson_ratio/d') ;;
    bonded_parallel)
      src=bonded
      e+=(-e 's/^\[bonds\]/[bonds]\nmodel = "parallel"\nradius_multiplier = 1.0\nnormal_stiffness = 5.0e5\nshear_stiffness = 5.0e5\ncohesion = 1.0e5\nfriction_angle_deg = 0.0\nthickness = 1.0e-3/'
          -e '/^youngs_modulus/d' -e '/^shear_modulus = 5/d' -e '/^shear_strength/d') ;;
    *) echo "write_bench_variant: unknown scene $name" >&2; return 2 ;;
  esac
  sed -e '' "${e[@]}" "$b/$src.toml" > "$out"
}
