#!/usr/bin/env python3
"""Where demcal's step stands against this machine's limits, pass by pass (a roofline).

    roofline.py MACHINE.csv SUMMARY.json [SUMMARY.json ...]

MACHINE.csv is the output of machine_roofline (reports/bench/machine_roofline.cpp: STREAM
bandwidths, arithmetic, square-root and division rates). Each SUMMARY.json is the summary of a
`demcal run` of a benchmark scene (data/bench/*.toml), which gives the time of each pass
(step_time_by_pass_s), the steps, the particles and, at the end of the run, the listed pairs,
the contacts and the wall candidates.

The cost model counts, per particle-step, the bytes each pass must move between the cache
and the core and the arithmetic it must do, for the paper-style pair kernel of these scenes
(Hertz-Mindlin with the restitution dashpot, rotation, Coulomb friction, no bonds; the
integration with gravity and no damping), read off solver/step_kernels.inc:

pair pass (pass 1)
  per particle: pos, vel, omega, radius, two row offsets read; force and torque written (80 B)
  per listed pair: partner index, sum of radii, stored shear (read and written), the stored
    force for the partner (24 B written): 52 B; 6 flops (the distance test)
  per pair in contact, also: k_n, k_s, mu, dashpot constant (32 B); 46 flops, 3 square roots,
    1 division
  per wall candidate: wall index, shear (read, written), force (written): 36 B; per wall
    contact ~60 flops, 4 square roots, 1 division
  The partner's position, velocity, spin and radius (48 B) are taken to come from the cache
  (partners are neighbours in the Morton order); counting them too gives the upper figure.
integration pass (pass 2)
  per particle: 174 B (flags, own force and torque, contact force written, mass, inverse mass
  and inertia, velocity, spin and position read and written, radius, position at the build);
  23 flops
  per pair where the particle is the second: index and stored force (28 B); 3 flops

Bounds: memory time = bytes / bandwidth (the L3 triad bandwidth while the scene's arrays fit
the L3, about 500 B per particle; main memory beyond), compute time = flops / rate + (square
roots + divisions) / their rate, for two codes: the scalar code demcal is (unfused mul/add
rate, scalar sqrt and div) and a packed AVX2 code (half the packed FMA peak, since the kernel
has few fusable pairs, packed sqrt and div). The bound of a pass is the larger of its memory
and compute times; "fraction" is bound / measured time. Counts of contacts are those at the
end of the run: for settle, whose pile forms during the run, they overstate the average work,
so its fractions are upper estimates. Rebuilds are timed but not modelled.
The "scalar" rates (machine_roofline.cpp) are of std::sqrt and / as compiled, in dependent
chains, so they understate scalar throughput: the scalar bound is an estimate, not a limit
(the four-lane kernel, since 2026-12-18, runs faster than it). The SIMD fraction is the one
against a limit.
"""
import csv
import json
import sys

L3_BYTES = 32 * 1024 * 1024
BYTES_PER_PARTICLE_FOOTPRINT = 500  # all arrays of a particle and its pairs, roughly


def machine(path):
    m = {}
    for r in csv.DictReader(open(path)):
        m[(r["measure"], int(r["threads"]))] = float(r["value"])
    return m


def rate(m, name, threads):
    if (name, threads) in m:
        return m[(name, threads)]
    # a figure measured at 1 thread, scaled (only used if the machine file lacks the count)
    return m[(name, 1)] * threads


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    m = machine(sys.argv[1])
    print("pass-by-pass roofline (per particle-step; fractions = bound / measured time)")
    print(f"{'scene':10} {'thr':>3} {'pass':10} {'ns meas':>8} {'B':>6} {'flop':>5} {'sqrt+div':>8} "
          f"{'mem ns':>7} {'scal ns':>7} {'simd ns':>7} {'frac scalar':>11} {'frac simd':>9}")
    for path in sys.argv[2:]:
        s = json.load(open(path))
        name = s["scene"].split("/")[-1].replace(".toml", "")
        th = int(s["threads"])
        n = s["active_particles"]
        steps = s["steps_run"]
        ps = n * steps
        pairs = s["listed_pairs"] / n
        contacts = s["contacts"] / n  # each contact is one listed pair
        wpairs = s["listed_wall_pairs"] / n
        wcont = s["wall_contacts"] / n
        t = s["step_time_by_pass_s"]
        bw = rate(m, "stream_triad_l3", th) if n * BYTES_PER_PARTICLE_FOOTPRINT <= L3_BYTES \
            else rate(m, "stream_triad_memory", th)
        scalar = rate(m, "scalar_mul_add", th)
        simd = 0.5 * rate(m, "packed_fma", th)
        sq_s = rate(m, "scalar_sqrt", th)
        sq_p = rate(m, "packed_sqrt", th)
        dv_s = rate(m, "scalar_div", th)
        dv_p = rate(m, "packed_div", th)
        passes = {
            "pairs": (80 + 52 * pairs + 32 * contacts + 36 * wpairs,
                      6 * pairs + 46 * contacts + 60 * wcont,
                      3 * contacts + 4 * wcont, contacts + wcont, t["pair_forces"]),
            "integrate": (174 + 28 * pairs, 23 + 3 * pairs, 0.0, 0.0, t["integrate"]),
        }
        tot_meas = tot_bound_s = tot_bound_p = 0.0
        for pname, (b, fl, nsq, ndv, secs) in passes.items():
            meas = secs / ps * 1e9
            mem = b / bw * 1e9
            cs = (fl / scalar + nsq / sq_s + ndv / dv_s) * 1e9
            cp = (fl / simd + nsq / sq_p + ndv / dv_p) * 1e9
            bs, bp = max(mem, cs), max(mem, cp)
            tot_meas += meas
            tot_bound_s += bs
            tot_bound_p += bp
            print(f"{name:10} {th:3d} {pname:10} {meas:8.2f} {b:6.0f} {fl:5.0f} {nsq + ndv:8.1f} "
                  f"{mem:7.2f} {cs:7.2f} {cp:7.2f} {bs / meas:11.2f} {bp / meas:9.2f}")
        other = (t["rebuild"] + t["other"]) / ps * 1e9
        tot_meas += other
        print(f"{name:10} {th:3d} {'rebuild+':10} {other:8.2f}   (not modelled)")
        print(f"{name:10} {th:3d} {'step':10} {tot_meas:8.2f}   pairs/particle {pairs:.2f}, contacts "
              f"{contacts:.2f}; bound {1e9 / tot_bound_s:.3g} psps scalar, {1e9 / tot_bound_p:.3g} "
              f"psps SIMD; measured {1e9 / tot_meas:.3g} psps = {tot_bound_s / tot_meas:.2f} of "
              f"the scalar bound, {tot_bound_p / tot_meas:.2f} of the SIMD bound")


if __name__ == "__main__":
    main()
