#!/usr/bin/env python3
"""swarmsim checkpoints and --resume (docs/checkpoints.md), from outside.

1. Kill and resume: a shipped online scenario runs once uninterrupted, then
   again killed with SIGKILL at random moments (seeded, so the moments are
   the same from run to run up to the machine's speed), resumed with
   `swarmsim --resume DIR` each time (several resumes in a row), until it
   finishes. Every output file of the two runs must be byte-identical
   (evaluations.csv, generations.csv, best.dot, best.png, migrations.csv, the
   trace).
2. Refusals: a changed scenario, a changed network file, a corrupt or
   truncated checkpoint and another annevo version each end a resume with
   exit code 2 and a message naming what differs; --force resumes over the
   changed scenario, network and version.

    tests/sim/kill_resume.py BUILD_DIR SOURCE_DIR [KILLS]"""
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

failures = []


def check(what, condition, detail=""):
    print(f"{'ok' if condition else 'FAILED'}: {what}" + (f"\n    {detail}" if detail and not condition else ""))
    if not condition:
        failures.append(what)


def outputs(folder):
    """Relative path -> bytes of every run output (not the manifest, the checkpoint or temporaries)."""
    files = {}
    for root, _, names in os.walk(folder):
        for name in names:
            rel = os.path.relpath(os.path.join(root, name), folder)
            if rel in ("manifest.json", "checkpoint.bin") or ".tmp" in name or name.startswith("."):
                continue
            with open(os.path.join(root, name), "rb") as f:
                files[rel] = f.read()
    return files


def shortened_exchange(source, folder):
    """swarm_exchange.xml with a broadcast every 2 s instead of 30 s (migrations within a short run)."""
    with open(os.path.join(source, "scenarios", "swarm_exchange.xml")) as f:
        text = f.read()
    text, n = re.subn(r'(<Param name="exchangeInterval" value=")\d+(")', r"\g<1>200\g<2>", text)
    assert n == 10, n
    path = os.path.join(folder, "exchange.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


def kill_and_resume(swarmsim, scenario, flags, folder, kills, rng, what):
    """Runs into folder/ref, then into folder/killed with `kills` SIGKILLs; returns the kills made."""
    ref = os.path.join(folder, "ref")
    start = time.monotonic()
    r = subprocess.run([swarmsim, scenario, "--output", ref, "--quiet", "--trace", os.path.join(ref, "trace.csv")]
                       + flags, capture_output=True, text=True)
    wall = time.monotonic() - start
    check(f"{what}: the uninterrupted run finishes", r.returncode == 0, r.stderr)
    killed = os.path.join(folder, "killed")
    os.mkdir(killed)
    first = [swarmsim, scenario, "--output", killed, "--quiet", "--trace", os.path.join(killed, "trace.csv")] + flags
    made, resumes, command = 0, 0, first
    while True:
        p = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if made < kills:
            # Anywhere from the start to a third of the whole run's time.
            time.sleep(rng.uniform(0.02, max(0.05, wall / 3)))
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
                made += 1
        err = p.communicate()[1]
        if p.returncode == 0:
            break
        if p.returncode != -signal.SIGKILL:
            check(f"{what}: a resumed run ends by exit 0 or SIGKILL", False, f"exit {p.returncode}: {err}")
            return made
        command = [swarmsim, "--resume", killed, "--quiet"]
        resumes += 1
        if not os.path.exists(os.path.join(killed, "checkpoint.bin")):
            command = first  # killed before the first checkpoint: start again
            shutil.rmtree(killed)
            os.mkdir(killed)
    a, b = outputs(ref), outputs(killed)
    check(f"{what}: the same output files ({sorted(a)})", sorted(a) == sorted(b), f"{sorted(a)} vs {sorted(b)}")
    for name in sorted(a):
        check(f"{what}: {name} byte-identical after {made} kills", a[name] == b.get(name),
              f"{len(a[name])} bytes vs {len(b.get(name, b''))}")
    print(f"{what}: {made} kill points, {resumes} resumes, uninterrupted run {wall:.1f} s")
    return made


def refused(swarmsim, folder, message, what, force_works):
    r = subprocess.run([swarmsim, "--resume", folder, "--quiet"], capture_output=True, text=True)
    check(f"{what}: refused with exit 2", r.returncode == 2, f"exit {r.returncode}: {r.stderr}")
    check(f"{what}: the message says '{message}'", message in r.stderr, r.stderr)
    if force_works is not None:
        r = subprocess.run([swarmsim, "--resume", folder, "--quiet", "--force"], capture_output=True, text=True)
        check(f"{what}: --force {'resumes' if force_works else 'does not help'}",
              (r.returncode == 0) == force_works, f"exit {r.returncode}: {r.stderr}")


def refusals(swarmsim, source, folder):
    # A run with a network file: the saved wall follower, watched (scenario and net copied).
    os.makedirs(os.path.join(folder, "nets"))
    shutil.copy(os.path.join(source, "scenarios", "nets", "wall_follower.dot"), os.path.join(folder, "nets"))
    scenario = os.path.join(folder, "watch.xml")
    shutil.copy(os.path.join(source, "scenarios", "watch_saved_network.xml"), scenario)
    run = os.path.join(folder, "run")
    r = subprocess.run([swarmsim, scenario, "--seconds", "6", "--checkpoint-every", "2", "--output", run, "--quiet"],
                       capture_output=True, text=True)
    check("refusals: the watched run finishes", r.returncode == 0, r.stderr)
    ckpt = os.path.join(run, "checkpoint.bin")
    with open(ckpt, "rb") as f:
        good = f.read()
    r = subprocess.run([swarmsim, "--resume", run, "--quiet"], capture_output=True, text=True)
    check("refusals: an unchanged folder resumes", r.returncode == 0, r.stderr)

    def edit(path, transform):
        with open(path, "rb") as f:
            old = f.read()
        with open(path, "wb") as f:
            f.write(transform(old))
        return old

    old = edit(scenario, lambda b: b + b"<!-- edited -->\n")
    refused(swarmsim, run, "changed since the checkpoint", "a changed scenario", True)
    edit(scenario, lambda b: old)
    net = os.path.join(folder, "nets", "wall_follower.dot")
    old = edit(net, lambda b: b + b"// edited\n")
    refused(swarmsim, run, "wall_follower.dot (the run's network) changed", "a changed network file", True)
    edit(net, lambda b: old)
    edit(ckpt, lambda b: good[:-40] + bytes(x ^ 0xFF for x in good[-40:]))
    refused(swarmsim, run, "corrupt", "a corrupt checkpoint", None)
    edit(ckpt, lambda b: good[: len(good) * 2 // 3])
    refused(swarmsim, run, "truncated", "a truncated checkpoint", None)
    # Another annevo version: the header's version string (after the 16-byte
    # magic and the u64 format), its digits changed, same length.
    length = int.from_bytes(good[24:32], "little")
    v = good[32:32 + length]
    other = bytes(c if c == ord(".") else ord("9") for c in v)
    check("refusals: the header names a version", re.fullmatch(rb"[0-9][0-9A-Za-z.+-]*", v) is not None, v)
    edit(ckpt, lambda b: good[:32] + other + good[32 + length:])
    refused(swarmsim, run, "annevo version " + other.decode(), "another annevo version", True)
    edit(ckpt, lambda b: good)
    # A --seeds folder resumes per seed.
    seeds = os.path.join(folder, "seeds")
    r = subprocess.run([swarmsim, scenario, "--seconds", "3", "--checkpoint-every", "1", "--seeds", "1-2",
                        "--output", seeds, "--quiet"], capture_output=True, text=True)
    check("refusals: a --seeds run finishes", r.returncode == 0, r.stderr)
    refused(swarmsim, seeds, "resumes on its own", "a --seeds folder", None)
    r = subprocess.run([swarmsim, "--resume", os.path.join(seeds, "seed-2"), "--quiet"], capture_output=True,
                       text=True)
    check("refusals: one seed's folder resumes", r.returncode == 0, r.stderr)


def main():
    build, source = sys.argv[1], sys.argv[2]
    kills = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    swarmsim = os.path.join(build, "src", "sim", "swarmsim")
    rng = random.Random(20261222)
    total = 0
    with tempfile.TemporaryDirectory() as tmp:
        folder = os.path.join(tmp, "exchange")
        os.mkdir(folder)
        total += kill_and_resume(swarmsim, shortened_exchange(source, tmp), ["--seconds", "24", "--checkpoint-every",
                                 "1.5"], folder, kills, rng, "swarm_exchange.xml")
        folder = os.path.join(tmp, "wall")
        os.mkdir(folder)
        total += kill_and_resume(swarmsim, os.path.join(source, "scenarios", "wall_following.xml"),
                                 ["--seconds", "60", "--checkpoint-every", "3"], folder, kills, rng,
                                 "wall_following.xml")
        folder = os.path.join(tmp, "refusals")
        os.mkdir(folder)
        refusals(swarmsim, source, folder)
    print(f"{total} kill points in all")
    if failures:
        raise SystemExit(f"kill_resume: {len(failures)} failed")


if __name__ == "__main__":
    main()
