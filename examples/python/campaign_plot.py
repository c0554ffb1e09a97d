"""A campaign from Python, plotted: success % against the human's uncertainty, with 99% intervals.

Runs carepath's simulation (the GIL released, all cores) for the paper profile with validation at every step,
prints the per-level table (a pandas DataFrame when pandas is installed) and, when matplotlib is installed,
writes a PNG.

    PYTHONPATH=build/python python3 examples/python/campaign_plot.py [--episodes 2000] [--out success.png]
"""

import argparse
import pathlib
import sys

import carepath

HERE = pathlib.Path(__file__).resolve().parent
BUNGALOW = HERE.parent / "environments" / "bungalow.json"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--environment", default=str(BUNGALOW))
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("--profile", default="paper")
    parser.add_argument("--out", default="success.png")
    args = parser.parse_args()

    env = carepath.core.Environment.load(args.environment)

    def progress(done, total):
        print(f"\r{done}/{total} episodes", end="", file=sys.stderr, flush=True)

    result = carepath.planner.simulate(env, profile=args.profile, episodes=args.episodes, progress=progress)
    print(file=sys.stderr)
    rows = result.records()
    try:
        frame = result.to_dataframe()
        print(frame[["uncertainty", "success_percent", "success_low99", "success_high99", "redirect_percent",
                     "mean_steps"]].to_string(index=False))
    except ImportError:
        for r in rows:
            print(f"{r['uncertainty']:4.1f}  {r['success_percent']:7.3f}%  [{r['success_low99']:.3f}, "
                  f"{r['success_high99']:.3f}]")
    print(f"{result.episodes} episodes a level, {result.wall_seconds:.2f} s on {result.threads} threads")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt install python3-matplotlib): no plot")
        return
    u = [r["uncertainty"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.fill_between(u, [r["success_low99"] for r in rows], [r["success_high99"] for r in rows], alpha=0.3,
                    label="99% interval")
    ax.plot(u, [r["success_percent"] for r in rows], marker="o", label=f"success ({args.profile})")
    ax.set_xlabel("human uncertainty")
    ax.set_ylabel("success %")
    ax.set_title(f"{result.environment}: {result.mission}, {result.episodes} episodes a level")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
