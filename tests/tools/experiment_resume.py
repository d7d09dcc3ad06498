#!/usr/bin/env python3
"""annevo experiment keeps every finished run: killed with SIGKILL at random
moments and continued with --resume, it writes the bytes of an uninterrupted
run (the JSON apart from its "timing" objects, which are CPU times; the
Markdown table exactly). SIGINT, SIGTERM and SIGHUP end it with its manifest
saying "interrupted" and nothing half-written. Every third kill point kills the resumed run too and
resumes again. A run killed before its first run finished has no file yet and
is started again from nothing, as a user would.

    tests/tools/experiment_resume.py BUILD_DIR [KILL_POINTS]

The kill times are random (seed printed; ANNEVO_KILL_SEED repeats them)."""
import json
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time

EXPERIMENT = """{
  "title": "kill and resume", "task": "spv", "algorithm": "random-search",
  "runs": 8, "seed": 3, "max_evaluations": 2500, "columns": ["WeightRange"],
  "rows": [{"params": {"WeightRange": "3"}},
           {"params": {"WeightRange": "10"}},
           {"params": {"WeightRange": "3"}, "seed": 5}]
}
"""


def without_timing(text):
    return re.sub(r'"timing": \{[^{}]*\}', '"timing": {}', text)


def main():
    build = sys.argv[1]
    points = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    annevo = os.path.join(build, "src", "tools", "annevo")
    seed = int(os.environ.get("ANNEVO_KILL_SEED", random.SystemRandom().randrange(1 << 30)))
    rng = random.Random(seed)
    work = tempfile.mkdtemp(prefix="annevo-resume-")
    exp = os.path.join(work, "exp.json")
    with open(exp, "w") as f:
        f.write(EXPERIMENT)

    def command(out, md, *extra):
        return [annevo, "experiment", exp, "--threads", "2", "--markdown", md, *extra] + (["--json", out] if out else [])

    start = time.monotonic()
    ref, ref_md = os.path.join(work, "ref.json"), os.path.join(work, "ref.md")
    subprocess.run(command(ref, ref_md), check=True, stdout=subprocess.DEVNULL)
    length = time.monotonic() - start
    expected_json, expected_md = without_timing(open(ref).read()), open(ref_md).read()
    print(f"experiment_resume: uninterrupted run {length:.2f} s; kill seed {seed}")

    def killed_after(cmd, seconds):
        """Runs cmd, SIGKILLs it after `seconds`; True if it was still running."""
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            p.wait(timeout=seconds)
            return False
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGKILL)
            p.wait()
            return True

    failures, kills = 0, 0
    for k in range(points):
        out, md = os.path.join(work, f"k{k}.json"), os.path.join(work, f"k{k}.md")
        at = rng.uniform(0.0, length)
        notes = [f"killed at {at:.2f} s"]
        kills += killed_after(command(out, md), at)
        if k % 3 == 2 and os.path.exists(out):  # kill the resumed run too
            again = rng.uniform(0.0, length / 2)
            if killed_after(command(None, md, "--resume", out), again):
                kills += 1
                notes.append(f"its resume killed at {again:.2f} s")
        if not os.path.exists(out):
            notes.append("no file yet: started again")
            subprocess.run(command(out, md), check=True, stdout=subprocess.DEVNULL)
        elif '"complete": true' in open(out).read():
            notes.append("already complete")
            if not os.path.exists(md):  # killed between the JSON and the table
                subprocess.run(command(out, md), check=True, stdout=subprocess.DEVNULL)
        else:
            done = len(re.findall(r'"row": \d+', open(out).read()))
            notes.append(f"{done} runs finished before")
            r = subprocess.run(command(None, md, "--resume", out), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True)
            if r.returncode != 0:
                print(f"point {k}: --resume failed ({r.returncode}):\n{r.stdout}")
                failures += 1
                continue
        same = without_timing(open(out).read()) == expected_json and open(md).read() == expected_md
        print(f"point {k}: {', '.join(notes)}: {'identical' if same else 'DIFFERENT'}")
        failures += 0 if same else 1
    print(f"experiment_resume: {points} kill points ({kills} kills), {points - failures} identical to the "
          f"uninterrupted run")

    # SIGINT, SIGTERM and SIGHUP end it at once: exit 128 + the signal, the
    # manifest says "interrupted" (with the machine), nothing but the files
    # it names is left in its folder, and --resume gives the same bytes.
    for k, sig in enumerate([signal.SIGINT, signal.SIGTERM, signal.SIGHUP]):
        folder = os.path.join(work, f"signal{k}")
        os.mkdir(folder)
        out, md = os.path.join(folder, "out.json"), os.path.join(folder, "out.md")
        manifest = os.path.join(folder, "out.manifest.json")
        at = rng.uniform(length / 4, length * 3 / 4)
        p = subprocess.Popen(command(out, md), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(at)
        p.send_signal(sig)
        _, err = p.communicate()
        problems = []
        if p.returncode == 0:
            print(f"signal point {k}: finished before signal {sig.name} at {at:.2f} s")
            continue
        if p.returncode != 128 + sig:
            problems.append(f"exit {p.returncode}, expected {128 + sig}")
        record = json.load(open(manifest))
        if record.get("ended") != "interrupted" or "end" not in record or "hostname" not in record.get("machine", {}):
            problems.append(f"manifest ended {record.get('ended')!r}, machine {record.get('machine')!r}")
        if f"interrupted by signal {int(sig)}" not in err:
            problems.append(f"stderr: {err!r}")
        left = sorted(set(os.listdir(folder)) - {"out.json", "out.manifest.json"})
        if left:
            problems.append(f"left behind: {left}")
        if os.path.exists(out):
            r = subprocess.run(command(None, md, "--resume", out), stdout=subprocess.DEVNULL)
            if r.returncode != 0 or without_timing(open(out).read()) != expected_json or open(md).read() != expected_md:
                problems.append("--resume did not give the uninterrupted run's bytes")
        print(f"signal point {k}: {sig.name} at {at:.2f} s: {'; '.join(problems) if problems else 'ok'}")
        failures += 1 if problems else 0
    if failures == 0:
        subprocess.run(["rm", "-rf", work])
    else:
        print(f"experiment_resume: files kept in {work}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
