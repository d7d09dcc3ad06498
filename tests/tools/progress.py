#!/usr/bin/env python3
"""--progress of annevo and swarmsim (src/cli/progress.h), seen from outside:
auto shows a live line when stderr is a terminal (a pty here) even when
stdout is a file, and nothing when stderr is a pipe; always writes whole
lines into a pipe; never and --quiet write none.

    tests/tools/progress.py BUILD_DIR SOURCE_DIR"""
import os
import pty
import subprocess
import sys
import tempfile


def run(cmd, stderr_tty):
    """(stdout, stderr) of cmd, stderr on a pty or a pipe."""
    with tempfile.TemporaryFile() as out:
        if stderr_tty:
            master, slave = pty.openpty()
            p = subprocess.Popen(cmd, stdout=out, stderr=slave, stdin=subprocess.DEVNULL)
            os.close(slave)
            err = b""
            while True:
                try:
                    chunk = os.read(master, 4096)
                except OSError:  # EIO: the child closed the pty
                    break
                if not chunk:
                    break
                err += chunk
            os.close(master)
            p.wait()
        else:
            p = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
            err = p.stderr
        out.seek(0)
        if p.returncode != 0:
            raise SystemExit(f"progress: {' '.join(cmd)} exited {p.returncode}:\n{err.decode(errors='replace')}")
        return out.read().decode(), err.decode(errors="replace")


def main():
    build, source = sys.argv[1], sys.argv[2]
    annevo = [os.path.join(build, "src", "tools", "annevo"), "benchmark", "--task", "spv", "--algorithm",
              "random-search", "--runs", "6", "--param", "WeightRange=3", "--max-evaluations", "3000"]
    failures = []

    def check(what, condition):
        print(f"{'ok' if condition else 'FAILED'}: {what}")
        if not condition:
            failures.append(what)

    out, err = run(annevo, stderr_tty=True)
    check("annevo auto, stderr a terminal, stdout a file: a live line", "\r\x1b[Kannevo: runs " in err and "done" in err)
    check("annevo auto: the line is erased at the end", err.endswith("\r\x1b[K"))
    check("annevo auto: stdout has the results only", "solved" in out and "annevo: runs" not in out)
    out, err = run(annevo, stderr_tty=False)
    check("annevo auto, stderr a pipe: nothing", err == "")
    out, err = run(annevo + ["--progress", "always"], stderr_tty=False)
    lines = err.splitlines()
    check("annevo always, stderr a pipe: whole lines", lines and all(l.startswith("annevo: runs ") for l in lines)
          and "\r" not in err and lines[-1].startswith("annevo: runs 6/6 done"))
    out, err = run(annevo + ["--progress", "never"], stderr_tty=True)
    check("annevo never: nothing on a terminal", "annevo: runs" not in err)

    swarmsim = [os.path.join(build, "src", "sim", "swarmsim"),
                os.path.join(source, "scenarios", "epuck_arena.xml"), "--steps", "400"]
    if os.path.exists(swarmsim[0]):
        with tempfile.TemporaryDirectory() as d:
            out, err = run(swarmsim + ["--output", os.path.join(d, "a")], stderr_tty=True)
            check("swarmsim auto, stderr a terminal: simulated time and ETA",
                  "\r\x1b[Kswarmsim: " in err and "s simulated" in err and "to go" in err)
            out, err = run(swarmsim + ["--output", os.path.join(d, "b"), "--progress", "always"], stderr_tty=False)
            check("swarmsim always, stderr a pipe: whole lines", "s simulated" in err and "\r" not in err)
            out, err = run(swarmsim + ["--output", os.path.join(d, "c"), "--quiet", "--progress", "always"],
                           stderr_tty=True)
            check("swarmsim --quiet: no progress", "s simulated" not in err)
        # An evolving robot: its generation, evaluations and fitness figures.
        with tempfile.TemporaryDirectory() as d:
            evolving = [swarmsim[0], os.path.join(source, "scenarios", "food_gathering.xml"), "--seconds", "300",
                        "--output", os.path.join(d, "online")]
            out, err = run(evolving, stderr_tty=True)
            check("swarmsim evolving online: generation, evaluations, best and mean fitness",
                  "1 robot: generation " in err and " evaluations, best " in err and ", mean last " in err)
            offline = [swarmsim[0], os.path.join(source, "scenarios", "offline_obstacle_avoidance.xml"),
                       "--output", os.path.join(d, "offline")]
            out, err = run(offline, stderr_tty=True)
            check("swarmsim offline: evaluation worlds, generation, best",
                  "swarmsim: offline, " in err and " evaluation worlds in " in err and ": generation " in err
                  and ", best " in err)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
