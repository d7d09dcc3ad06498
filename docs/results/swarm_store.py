#!/usr/bin/env python3
"""The stored runs of docs/results/swarm.md: every robot's evaluations (end
time and fitness) and the networks it heard and took, for each condition
(a swarmsim --seeds folder), in one gzip-compressed CSV file,
docs/results/data/swarm.csv.gz. Fitness is stored with 6 significant digits;
the page's figures are computed from the stored values (swarm_summary.py and
swarm_plateau.py round run folders the same way, so a folder and its stored
copy print the same page).

    swarm_store.py write FILE NAME=DIR [NAME=DIR ...]
        store the runs of each folder under the condition NAME (replaces FILE)
    swarm_store.py check-prefix FILE NAME=DIR [NAME=DIR ...]
        a short re-run (the first seconds of some stored seeds): every robot's
        evaluations must be the stored ones, in order, as far as it ran

Columns: condition, seed, robot, times (the evaluations' end times, s),
fitness (their fitness, the same order), heard (the times at which the robot
heard a network completely, from migrations.csv), taken (for each of those a
1 if it took the network, else 0; "-" for a run without migrations.csv).
"""
import csv
import glob
import gzip
import io
import os
import re
import sys

COLUMNS = ["condition", "seed", "robot", "times", "fitness", "heard", "taken"]


def fail(msg):
    sys.exit("swarm_store.py: " + msg)


def rounded(x):
    """A fitness as stored: 6 significant digits."""
    return float(f"{x:.6g}")


def number_text(x):
    return f"{x:.6g}"


def read_run_folder(seed_dir):
    """({robot: [(end time, fitness)]}, {robot: [(time heard, taken)]} or None) of one seed folder."""
    robots = {}
    for path in sorted(glob.glob(os.path.join(seed_dir, "*", "evaluations.csv"))):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            fail(f"{path}: no evaluations")
        robots[rows[0]["robot"]] = [
            (float(r["time"]), rounded(float(r["fitness"]))) for r in rows if r["phase"] == "evolution"
        ]
    if not robots:
        fail(f"{seed_dir}: no */evaluations.csv")
    migrations = None
    path = os.path.join(seed_dir, "migrations.csv")
    if os.path.exists(path):
        migrations = {robot: [] for robot in robots}
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                if r["receiver"] not in migrations:
                    fail(f"{path}: receiver {r['receiver']!r} has no evaluations.csv")
                migrations[r["receiver"]].append((float(r["time"]), r["taken"] == "1"))
    return robots, migrations


def read_folder(folder):
    """{seed: (robots, migrations)} of a swarmsim --seeds folder."""
    runs = {}
    for d in glob.glob(os.path.join(folder, "seed-*")):
        m = re.fullmatch(r"seed-(\d+)", os.path.basename(d))
        if m:
            runs[int(m.group(1))] = read_run_folder(d)
    if not runs:
        fail(f"{folder}: no seed-K folders")
    return dict(sorted(runs.items()))


def load(path):
    """{condition: {seed: (robots, migrations)}} of a stored file; robots is
    {robot: [(end time, fitness)]}, migrations {robot: [(time, taken)]} or None."""
    try:
        with gzip.open(path, "rt", newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames != COLUMNS:
                fail(f"{path}: columns {reader.fieldnames}, expected {COLUMNS}")
            out = {}
            for line, r in enumerate(reader, start=2):
                try:
                    times = [float(x) for x in r["times"].split()]
                    fitness = [float(x) for x in r["fitness"].split()]
                    seed = int(r["seed"])
                except ValueError as e:
                    fail(f"{path}:{line}: {e}")
                if len(times) != len(fitness):
                    fail(f"{path}:{line}: {len(times)} times but {len(fitness)} fitness values")
                robots, migrations = out.setdefault(r["condition"], {}).setdefault(seed, ({}, {}))
                robots[r["robot"]] = list(zip(times, fitness))
                if r["taken"] != "-":
                    try:
                        heard = [float(x) for x in r["heard"].split()]
                    except ValueError as e:
                        fail(f"{path}:{line}: {e}")
                    if len(heard) != len(r["taken"]) or set(r["taken"]) - {"0", "1"}:
                        fail(f"{path}:{line}: taken must be one 0 or 1 per time heard")
                    migrations[r["robot"]] = [(t, k == "1") for t, k in zip(heard, r["taken"])]
    except (OSError, EOFError, gzip.BadGzipFile) as e:
        fail(f"{path}: {e}")
    for condition, runs in out.items():
        for seed, (robots, migrations) in list(runs.items()):
            runs[seed] = (robots, migrations or None)
        out[condition] = dict(sorted(runs.items()))
    return out


def condition(spec):
    """{seed: (robots, migrations)} of a condition given as a run folder or as FILE.csv.gz:NAME."""
    m = re.fullmatch(r"(.+\.csv\.gz):([^:/]+)", spec)
    if m is None:
        return read_folder(spec)
    stored = load(m.group(1))
    if m.group(2) not in stored:
        fail(f"{m.group(1)}: no condition {m.group(2)!r} (has {', '.join(sorted(stored))})")
    return stored[m.group(2)]


def named_folders(args):
    pairs = []
    for a in args:
        name, sep, folder = a.partition("=")
        if not sep or not name or not folder:
            fail(f"expected NAME=DIR, got {a!r}")
        pairs.append((name, folder))
    return pairs


def write(path, pairs):
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(COLUMNS)
    for name, folder in pairs:
        for seed, (robots, migrations) in read_folder(folder).items():
            for robot, evals in robots.items():
                heard = migrations[robot] if migrations is not None else None
                w.writerow(
                    [
                        name,
                        seed,
                        robot,
                        " ".join(repr(t) for t, _ in evals),
                        " ".join(number_text(f) for _, f in evals),
                        "" if heard is None else " ".join(repr(t) for t, _ in heard),
                        "-" if heard is None else "".join("1" if k else "0" for _, k in heard),
                    ]
                )
    tmp = f"{path}.tmp.{os.getpid()}"
    # mtime 0: the same runs give the same bytes.
    with open(tmp, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as f:
        f.write(text.getvalue().encode())
    os.replace(tmp, path)


def check_prefix(path, pairs):
    stored = load(path)
    compared = heard_count = 0
    for name, folder in pairs:
        if name not in stored:
            fail(f"{path}: no condition {name!r}")
        for seed, (robots, migrations) in read_folder(folder).items():
            if seed not in stored[name]:
                fail(f"{path}: condition {name!r} has no seed {seed}")
            kept, kept_migrations = stored[name][seed]
            if (migrations is None) != (kept_migrations is None):
                fail(f"{name} seed {seed}: migrations.csv {'missing' if migrations is None else 'not stored'}")
            if migrations is not None:
                end = max(t for evals in robots.values() for t, _ in evals)
                for robot, heard in migrations.items():
                    if heard != [m for m in kept_migrations.get(robot, []) if m[0] <= end]:
                        fail(f"{name} seed {seed} {robot}: the networks heard in the first {end:g} s are not the stored ones")
                    heard_count += len(heard)
            if set(robots) != set(kept):
                fail(f"{name} seed {seed}: robots {sorted(robots)}, stored {sorted(kept)}")
            for robot, evals in robots.items():
                if not evals:
                    fail(f"{folder}/seed-{seed}: {robot} has no evaluations")
                stored_evals = kept[robot]
                if evals != stored_evals[: len(evals)]:
                    k = next((i for i, (a, b) in enumerate(zip(evals, stored_evals)) if a != b), len(stored_evals))
                    got = evals[k] if k < len(evals) else None
                    kept_k = stored_evals[k] if k < len(stored_evals) else None
                    fail(f"{name} seed {seed} {robot}: evaluation {k + 1} is {got}, stored {kept_k}")
                compared += len(evals)
    print(f"swarm_store.py: {compared} evaluations and {heard_count} networks heard of the re-run are the stored ones")


def main():
    if len(sys.argv) < 4 or sys.argv[1] not in ("write", "check-prefix"):
        fail("usage: swarm_store.py write|check-prefix FILE NAME=DIR [NAME=DIR ...]")
    pairs = named_folders(sys.argv[3:])
    if sys.argv[1] == "write":
        write(sys.argv[2], pairs)
    else:
        check_prefix(sys.argv[2], pairs)


if __name__ == "__main__":
    main()
