#!/usr/bin/env python3
"""Tunes and verifies UCHOSMA on a plant that is not in the repository: a damped pendulum,
given as a chain of integrators with expressions (docs/python.md, "Example").

    x1' = x2,   x2' = f + g (u + d),   f = -2 sin(x1) - 0.1 x2,   g = 1/(m l^2) = 1/(0.5 * 1^2)

f is not compensated by the law: it is part of the lumped disturbance F = f + g d, so Δ must
bound |dF/dt| over the scenario (lib/src/plants/KEYS.md "chain"); check_conditions compares the
declared Δ with the rate observed on the reference trajectory and warns when it is below.

    python3 examples/python/tune_a_pendulum.py [OUT_DIR] [--budget N]

writes OUT_DIR/worst_trajectory.png, OUT_DIR/settling_map.png and the verifier's report folder
OUT_DIR/report/. All numbers are our choice for the example.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import uchosma  # noqa: E402

PENDULUM = {
    "name": "damped_pendulum",
    "plant": {"kind": "chain", "order": 2, "f": "-2*sin(x1) - 0.1*x2", "g": "2"},
    # |d/dt (f + g d)| <= 2|x2| + 0.1|x2'| + 2*0.6 on the box below: Δ = 4 with margin
    "disturbance": {"d": "0.3*sin(2*t)", "Delta": 4.0},
    "controller": {"kind": "uchosma", "alpha": 0.5, "k": [4.0, 5.0], "eta": [0.5, 0.5],
                   "lambda": [6.0, 12.0], "mu": [1.0, 1.0]},
    "scenario": {"ic_box": [[-0.5, 0.5], [-0.5, 0.5]], "grid": [5, 5], "horizon": 6.0, "eps": 1e-3},
    "simulation": {"method": "implicit", "step": 1e-3},
    "tuning": {"free": ["k", "eta", "alpha", "lambda"], "u_max": 40.0, "hurwitz_margin": 0.1,
               "bounds": {"k": [0.5, 30.0], "eta": [0.05, 0.99], "alpha": [0.5, 0.9], "lambda": [0.5, 40.0]}},
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", nargs="?", default="pendulum_out", help="output folder")
    parser.add_argument("--budget", type=int, default=200, help="tuning evaluations")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    problem = uchosma.problem_from_dict(PENDULUM)
    conditions = uchosma.check_conditions(problem)
    print("start gains: conditions", conditions["verdict"])
    for c in conditions["conditions"]:
        print(f"  {c['id']:16s} {'holds' if c['holds'] else 'FAILS'}  margin {c['margin']:.4g}")
    for w in conditions["warnings"]:
        print("  warning:", w)

    def progress(p):
        if p["evaluations"] % 20 == 0:
            print(f"  tuning: {p['evaluations']}/{p['budget']} evaluations, best {p['best']:.4g}")

    tuned = uchosma.tune(problem, budget=args.budget, seed=1, callback=progress)
    print("tune:", tuned["termination"], "worst settling time", tuned["start_full"]["worst_settling_time"], "->",
          tuned["tuned_full"]["worst_settling_time"])
    problem = uchosma.with_gains(problem, tuned)
    print("tuned gains: conditions", uchosma.check_conditions(problem)["verdict"])

    # a light verification for the example (the program's defaults are heavier)
    report = uchosma.verify(problem, adversarial_starts=1, adversarial_evaluations=20, lemma1=False,
                            uniformity_max_exponent=2, out_dir=out / "report")
    worst = report["worst_case"]
    print("verify:", report["verdict"], "; worst case", worst["status"], worst["settling_time"], "s from", worst["ic"])
    for reason in report["reasons"]:
        print("  ", reason)

    # the worst trajectory, simulated again from its initial condition
    run = uchosma.simulate(problem, worst["ic"])
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    for i in range(run["e"].shape[1]):
        ax1.plot(run["t"], run["e"][:, i], label=f"e{i + 1}")
    ax1.set_ylabel("chain coordinates")
    ax1.legend()
    ax2.plot(run["t"], run["u"][:, 0], color="k", lw=0.8)
    ax2.set_ylabel("u")
    ax2.set_xlabel("t [s]")
    if run["settling_time"] is not None:
        for ax in (ax1, ax2):
            ax.axvline(run["settling_time"], ls="--", color="grey")
    fig.suptitle(f"{problem.name}: worst case from {np.round(worst['ic'], 3).tolist()}")
    fig.savefig(out / "worst_trajectory.png", dpi=100)
    plt.close(fig)

    # the settling map over the IC grid: report.json's settling times (null: not settled) of the
    # grid points, in the order of problem.initial_conditions (row-major, e2 fastest)
    times = np.array([np.nan if t is None else t for t in worst["settling_map"]])
    ics = np.array(problem.initial_conditions[: len(times)])
    fig, ax = plt.subplots(figsize=(6, 5))
    sc = ax.scatter(ics[:, 0], ics[:, 1], c=times, s=300, marker="s", cmap="viridis")
    ax.scatter(ics[np.isnan(times), 0], ics[np.isnan(times), 1], s=300, marker="x", color="red")
    fig.colorbar(sc, ax=ax, label="settling time [s]")
    ax.set_xlabel("e1(0)")
    ax.set_ylabel("e2(0)")
    ax.set_title("settling map (red x: not settled)")
    fig.savefig(out / "settling_map.png", dpi=100)
    plt.close(fig)
    print("figures in", out)


if __name__ == "__main__":
    main()
