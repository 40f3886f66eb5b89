"""A seed sweep on Ray: train one blocker replica per seed as Ray tasks, evaluate every replica as Ray
tasks, and print the study table (the files and table of ``cargo xtask train --seeds ...`` followed by
``cargo xtask study``).

    pip install ./crates/polo-py "ray==2.61.0"
    python examples/python/ray_sweep.py --seeds 1,2,3,4 --trials 200 --out runs/ray-sweep

Without ``--address`` (and without ``RAY_ADDRESS`` set) it starts a local Ray of ``--cpus`` CPUs. On a
cluster, install fishpolo on every node and pass the head's Ray client address,
``--address ray://head:10001``, or run the script on a cluster node with ``--address auto``. The run
folder is written by this process, so workers need no shared disk. ``--backend local`` runs the same
tasks on threads of this process instead, and writes the same files byte for byte.
"""

import argparse
import contextlib

from fishpolo import distributed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="1,2,3,4", help="training seeds, comma separated")
    parser.add_argument("--trials", type=int, default=200, help="training trials per replica (the paper: 1000)")
    parser.add_argument("--max-steps", type=int, default=3000, help="control steps per trial (at most 3000)")
    parser.add_argument("--selection", choices=["on", "off"], default="off",
                        help="the end-of-training policy selection (on: the project's default, slower)")
    parser.add_argument("--eval-trials", type=int, default=200, help="evaluation trials per blocker")
    parser.add_argument("--range", default="reporting", choices=["tuning", "reporting", "confirmation", "holdout"])
    parser.add_argument("--out", default="runs/ray-sweep", help="run folder")
    parser.add_argument("--overwrite", action="store_true", help="replace another run's files in --out")
    parser.add_argument("--backend", choices=["ray", "local"], default="ray")
    parser.add_argument("--address", default=None, help="Ray cluster address (default: $RAY_ADDRESS, else a local Ray)")
    parser.add_argument("--cpus", type=int, default=None, help="CPUs of a local Ray or thread pool (default: all)")
    args = parser.parse_args()

    seeds = [int(s) for s in args.seeds.split(",")]
    engine = dict(backend=args.backend, address=args.address, num_cpus=args.cpus)
    # One Ray for both steps: its workers stay warm between them.
    ray = distributed.ray_session(args.address, args.cpus) if args.backend == "ray" else contextlib.nullcontext()
    with ray:
        distributed.train_study(
            seeds, args.out, trials=args.trials, max_steps=args.max_steps, selection=args.selection == "on",
            overwrite=args.overwrite, **engine,
        )
        report = distributed.evaluate_study(args.out, range=args.range, trials=args.eval_trials, **engine)
    print(report.text)
    print(f"wrote {args.out} (study.md, study.csv)")


if __name__ == "__main__":
    main()
