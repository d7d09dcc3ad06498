#!/usr/bin/env python3
"""annevo experiment keeps every finished run: killed with SIGKILL at random
moments and continued with --resume, it writes the bytes of an uninterrupted
run (the JSON apart from its "timing" objects, which are CPU times; the
Markdown table exactly). Every third kill point kills the resumed run too and
resumes again. A run killed before its first run finished has no file yet and
is started again from nothing, as a user would.

    tests/tools/experiment_resume.py BUILD_DIR [KILL_POINTS]

The kill times are random (seed printed; ANNEVO_KILL_SEED repeats them)."""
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
    if failures == 0:
        subprocess.run(["rm", "-rf", work])
    else:
        print(f"experiment_resume: files kept in {work}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
