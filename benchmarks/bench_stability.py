"""Speed of the linear stability map. Prints; asserts nothing.

    python benchmarks/bench_stability.py

A 500-point map of the default gait after compile (target <= 0.5 s), the same with the default
compliant stem (12 states; target <= 0.5 s), the critical-friction bisection on each, and the
support-damping calibration to an onset at 0.30.
"""
import time

import squeaklab
from squeaklab.linear.stability import calibrate_damping, critical_friction


def best_of(n, fn):
    times = []
    for _ in range(n):
        start = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - start)
    return min(times), value


def main() -> None:
    squeaklab.stability(points=10)                                   # compile / load the kernels
    wall, m = best_of(5, lambda: squeaklab.stability(points=500))
    print(f"500-point map of the default gait: {1e3 * wall:.1f} ms (target <= 500 ms); unstable over "
          f"{100 * m.unstable.mean():.1f} % of the gait")
    stem = ["stem.model=compliant"]
    wall, m = best_of(5, lambda: squeaklab.stability(points=500, overrides=stem))
    print(f"500-point map with the compliant stem: {1e3 * wall:.1f} ms (target <= 500 ms); self-excited over "
          f"{100 * m.self_excited.mean():.1f} % of the gait")
    coulomb = stem + ["friction.law=coulomb"]
    wall, cf = best_of(3, lambda: critical_friction(overrides=coulomb))
    print(f"critical Coulomb friction with the compliant stem: {cf.value:.4g} ({cf.mechanism}) in {wall:.2f} s")
    damped = {"support": {"damping_N_s_m": 8421.6}}
    wall, cf = best_of(3, lambda: critical_friction(damped))
    print(f"critical friction with 8.42e3 N s/m support damping: {cf.value:.4g} in {wall:.2f} s")
    wall, cal = best_of(1, lambda: calibrate_damping(0.30))
    print(f"calibration to an onset at 0.30: {cal.damping_N_s_m:.5g} N s/m in {wall:.2f} s "
          f"(modal damping ratio {cal.modal_damping_ratio:.3g} of the pendulum mode)")


if __name__ == "__main__":
    main()
