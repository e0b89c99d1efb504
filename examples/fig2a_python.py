#!/usr/bin/env python3
"""fig2a from Python: T1tr/T2tr and T1rot/T2rot of an equal-density impurity
(m1/m2 = (sigma1/sigma2)^3) against sigma1/sigma2 at alpha = 0.9, beta = -0.5, kappa = 2/5:
the Maxwellian theory's lines (roughgas.sweep) and one DSMC point (roughgas.dsmc) with its
error bars, drawn with matplotlib if it is installed (else the numbers are printed).

    pip install .                      # once, from the repository's top directory
    python3 examples/fig2a_python.py [OUT.png] [--quick]

--quick runs a shorter DSMC (about a second); the default runs until the ratios are
stationary to 1 % (tens of seconds on 2 cores).
"""

import sys

import roughgas


def main():
    quick = "--quick" in sys.argv
    out = next((a for a in sys.argv[1:] if not a.startswith("--")), "fig2a_python.png")
    physics = dict(alpha=0.9, beta=-0.5, kappa=0.4)
    theory = roughgas.sweep(vary="size_ratio", start=0.5, stop=3.0, points=1000,
                            mass_law="equal_density", **physics)
    ok = theory["status"] == "hcs"
    size = 1.25
    settings = dict(hosts=2000, impurities=2000, collisions_per_particle=200, replicas=2) if quick \
        else dict(until_stationary=True, collisions_per_particle=40000)
    run = roughgas.dsmc(size_ratio=size, mass_law="equal_density", quiet=True, **settings, **physics)
    tau_tr, tau_rot = run["tau_tr"], run["tau_rot"]
    print(f"DSMC at sigma1/sigma2 = {size}: T1tr/T2tr = {tau_tr['mean']:.4f} +- {tau_tr['stderr']:.4f}, "
          f"T1rot/T2rot = {tau_rot['mean']:.4f} +- {tau_rot['stderr']:.4f} "
          f"(theory {run['theory']['tau_tr']:.4f}, {run['theory']['tau_rot']:.4f}; stationary: {run['stationary']})")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure drawn (pip install matplotlib); the theory at a few sizes:")
        for k in range(0, 1000, 111):
            print(f"  sigma1/sigma2 = {theory['varied_size_ratio'][k]:.4f}: "
                  f"T1tr/T2tr = {theory['tau_tr'][k]:.6g}, T1rot/T2rot = {theory['tau_rot'][k]:.6g}")
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    s = theory["varied_size_ratio"]
    ax.plot(s[ok], theory["tau_tr"][ok], color="C0", label="T1tr/T2tr (Maxwellian theory)")
    ax.plot(s[ok], theory["tau_rot"][ok], color="C1", label="T1rot/T2rot (Maxwellian theory)")
    ax.errorbar([size], [tau_tr["mean"]], yerr=[tau_tr["stderr"]], fmt="o", color="C0", label="DSMC")
    ax.errorbar([size], [tau_rot["mean"]], yerr=[tau_rot["stderr"]], fmt="s", color="C1", label="DSMC")
    ax.set_yscale("log")
    ax.set_xlabel("sigma1/sigma2 (m1/m2 = (sigma1/sigma2)^3)")
    ax.set_ylabel("temperature ratio")
    ax.set_title("fig2a: alpha = 0.9, beta = -0.5, kappa = 2/5")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
