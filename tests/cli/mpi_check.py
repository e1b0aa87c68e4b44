#!/usr/bin/env python3
"""The programs under MPI (docs/cluster.md): `mpirun -n 3` against the same command run alone.

  mpi_check.py verify MPIRUN VERIFY PROBLEM WORK   report.json, --json and every report file
                                                   identical to the one-process run ("timing" aside)
  mpi_check.py tune MPIRUN TUNE PROBLEM WORK       gains.json, history.csv, summary.json and
                                                   checkpoint.json identical (times aside)
  mpi_check.py sim MPIRUN SIM PROBLEM WORK         --json and --csv over 12 ICs (the problem's, with
                                                   its ics replaced) identical
  mpi_check.py bad MPIRUN VERIFY PROBLEM WORK      a bad problem file, and a file only rank 1 cannot
                                                   read: every rank exits 2, the message once
  mpi_check.py interrupt MPIRUN TUNE PROBLEM WORK  SIGTERM to every rank of a tune: exit 130, gains
                                                   and checkpoint written; --resume, alone and under
                                                   mpirun, ends with the gains of an uninterrupted run

Every MPI run sets UCHOSMA_CLUSTER_STATS and checks that it ran as one session of 3 ranks, each
reporting its share, with at least one loop distributed, so that a build or a launch without MPI
cannot pass by comparing one process with itself. Which ranks run a loop's chunks depends on who
asks first, so on a busy machine rank 0 may run every item of a small loop: that is not checked."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

mode, mpirun, prog, problem, work = sys.argv[1:6]
RANKS = 3
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def mpi_cmd(cmd, extra=()):
    # --oversubscribe: 3 ranks on a machine with fewer cores; --allow-run-as-root only for root.
    flags = ["-n", str(RANKS), "--oversubscribe"]
    if os.geteuid() == 0:
        flags.append("--allow-run-as-root")
    return [mpirun] + flags + list(extra) + cmd


def run(cmd, timeout=120, env=None):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout, env=e)
    return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")


def run_mpi(cmd, timeout=120):
    rc, out, err = run(mpi_cmd(cmd), timeout, {"UCHOSMA_CLUSTER_STATS": "1"})
    check_distributed(err)
    return rc, out, err


def check_distributed(err):
    m = re.search(r"uchosma cluster stats: (\d+) ranks, (\d+) loops \((\d+) distributed\)", err)
    if not m:
        failures.append("no cluster statistics on stderr: the run was not an MPI run of 3 ranks\n" + err[-2000:])
        return
    ranks, distributed = int(m.group(1)), int(m.group(3))
    jobs = [float(x) for x in re.findall(r"rank \d+: chunks \d+  items (\d+)", err)]
    # Chunks go to whoever asks first: on a busy machine (ctest -j2) rank 0 ran all 12 items of
    # uchosma-sim's one loop, so only the session (3 ranks, each reporting) and a distributed loop
    # are required.
    if ranks != RANKS or distributed == 0 or len(jobs) != RANKS:
        failures.append(f"the loops were not shared by {RANKS} ranks: {m.group(0)}; items per rank {jobs}")
    else:
        print(f"MPI: {ranks} ranks, {distributed} distributed loops, items per rank {jobs}")


def strip(v, keys):
    if isinstance(v, dict):
        return {k: strip(x, keys) for k, x in v.items() if k not in keys}
    if isinstance(v, list):
        return [strip(x, keys) for x in v]
    return v


def compare_trees(a, b, json_keys=("timing",), skip=()):
    """Every file under a and b: the same names; JSON equal without json_keys, others byte-identical."""
    names = sorted(os.path.relpath(os.path.join(d, f), a) for d, _, fs in os.walk(a) for f in fs)
    names_b = sorted(os.path.relpath(os.path.join(d, f), b) for d, _, fs in os.walk(b) for f in fs)
    if names != names_b:
        failures.append(f"different files: {names} vs {names_b}")
        return
    if not names:
        failures.append(f"{a}: no files written")
    for n in names:
        if n in skip:
            continue
        x, y = (open(os.path.join(d, n), "rb").read() for d in (a, b))
        if n.endswith(".json"):
            x, y = (json.dumps(strip(json.loads(t), json_keys), indent=1) for t in (x, y))
        if x != y:
            failures.append(f"{n} differs between one process and {RANKS} ranks")
        else:
            print(f"{n}: identical ({len(x)} bytes{', without ' + '/'.join(json_keys) if n.endswith('.json') else ''})")


def expect_same_code(a, b, what):
    if a[0] != b[0]:
        failures.append(f"{what}: exit {a[0]} alone, {b[0]} under mpirun\n{b[2][-2000:]}")


if mode == "verify":
    outs = {}
    for label in ("alone", "mpi"):
        d = os.path.join(work, label)
        # alone on 2 threads, each rank on 1: neither the ranks nor the threads may change a result
        cmd = [prog, problem, "--quiet", "--seed", "7", "--threads", "2" if label == "alone" else "1",
               "--uniformity-max", "3", "--json", os.path.join(d, "result.json"), "--out", os.path.join(d, "report")]
        outs[label] = run(cmd) if label == "alone" else run_mpi(cmd)
        if outs[label][0] not in (0, 1, 3):
            failures.append(f"{label}: exit {outs[label][0]}\n{outs[label][2][-2000:]}")
    expect_same_code(outs["alone"], outs["mpi"], "uchosma-verify")
    # report.md and report.html print the stage times; report.json has them under "timing".
    compare_trees(os.path.join(work, "alone"), os.path.join(work, "mpi"),
                  skip=("report/report.md", "report/report.html"))
elif mode == "tune":
    outs = {}
    for label in ("alone", "mpi"):
        d = os.path.join(work, label)
        cmd = [prog, problem, "--budget", "40", "--seed", "3", "--threads", "1", "--verify", "conditions",
               "--quiet", "--out", d]
        outs[label] = run(cmd) if label == "alone" else run_mpi(cmd)
        if outs[label][0] != 0:
            failures.append(f"{label}: exit {outs[label][0]}\n{outs[label][2][-2000:]}")
    expect_same_code(outs["alone"], outs["mpi"], "uchosma-tune")
    compare_trees(os.path.join(work, "alone"), os.path.join(work, "mpi"), json_keys=("timing", "elapsed_seconds"))
elif mode == "sim":
    # the problem with 12 explicit ICs (its own 3 are fewer than two per rank: run by every rank)
    text = open(problem, encoding="utf-8").read()
    ics = ", ".join(f"[{-2.0 + 0.35 * k:.2f}, {1.5 - 0.3 * k:.2f}]" for k in range(12))
    text, count = re.subn(r"(?m)^ics = .*$", f"ics = [{ics}]", text)
    if count != 1:
        sys.exit(f"{problem}: no 'ics = ' line to replace")
    problem = os.path.join(work, "twelve_ics.toml")
    open(problem, "w", encoding="utf-8").write(text)
    outs = {}
    for label in ("alone", "mpi"):
        d = os.path.join(work, label)
        os.makedirs(d)
        cmd = [prog, problem, "--quiet", "--threads", "1", "--rate", "50", "--json", os.path.join(d, "runs.json"),
               "--csv", os.path.join(d, "runs.csv")]
        outs[label] = run(cmd) if label == "alone" else run_mpi(cmd)
        if outs[label][0] != 0:
            failures.append(f"{label}: exit {outs[label][0]}\n{outs[label][2][-2000:]}")
    compare_trees(os.path.join(work, "alone"), os.path.join(work, "mpi"), json_keys=())
elif mode == "bad":
    bad = os.path.join(work, "bad.toml")
    with open(bad, "w", encoding="utf-8") as fh:
        fh.write('name = "bad"\n[plant]\nkind = "chain"\norder = 2\n[controller]\nkind = "uchosma"\n'
                 'alpha = 0.5\nk = [2.0]\n')
    # Each rank through a shell that records its own exit code; mpirun must not stop the other
    # ranks when the first one exits non-zero (orte_abort_on_non_zero_status 0), so that every
    # rank's own code is seen.
    wrapper = 'f="$1"; shift; [ "$OMPI_COMM_WORLD_RANK" = 1 ] && [ -n "$ONLY1" ] && f="$ONLY1"; ' \
              '"$@" "$f"; c=$?; echo $c > "$CODES/rank$OMPI_COMM_WORLD_RANK"; exit $c'
    cases = [("bad problem file", bad, "", r"uchosma-verify: .*bad\.toml"),
             ("a file only rank 1 cannot read", problem, os.path.join(work, "missing.toml"),
              r"another rank ended with exit code 2")]
    for what, path, only1, message in cases:
        codes = os.path.join(work, what.replace(" ", "_"))
        os.makedirs(codes)
        t0 = time.monotonic()
        rc, out, err = run(mpi_cmd(["sh", "-c", wrapper, "sh", path, prog, "--quiet", "--threads", "1",
                                    "--uniformity-max", "2"],
                                   ["--mca", "orte_abort_on_non_zero_status", "0", "-x", "CODES", "-x", "ONLY1"]),
                           60, {"CODES": codes, "ONLY1": only1})
        ranks = {f: open(os.path.join(codes, f)).read().strip() for f in sorted(os.listdir(codes))}
        if sorted(ranks) != [f"rank{r}" for r in range(RANKS)] or set(ranks.values()) != {"2"}:
            failures.append(f"{what}: exit code per rank {ranks}; expected 2 on every rank\n{err[-2000:]}")
        elif not re.search(message, err):
            failures.append(f"{what}: no message matching {message!r} on stderr:\n{err[-2000:]}")
        else:
            print(f"{what}: every rank exit 2 in {time.monotonic() - t0:.1f} s")
    # Without the wrapper: mpirun itself ends with 2, and the message is printed once (rank 0).
    rc, out, err = run(mpi_cmd([prog, bad, "--quiet"]), 60)
    if rc != 2 or len(re.findall(r"uchosma-verify: ", err)) != 1:
        failures.append(f"mpirun {os.path.basename(prog)} bad.toml: exit {rc}, expected 2 with one message:\n{err[-2000:]}")
    else:
        print("mpirun on a bad problem file: exit 2, the message once")
elif mode == "interrupt":
    args = ["--budget", "150", "--seed", "3", "--threads", "1", "--verify", "conditions", "--quiet"]
    ref = os.path.join(work, "reference")
    rc_ref, _, err = run([prog, problem, "--out", ref] + args, 600)
    ref_gains = open(os.path.join(ref, "gains.json"), "rb").read()
    out = os.path.join(work, "interrupted")
    # Every rank gets SIGTERM, as from Slurm's scancel; the wrapper records each rank's exit code.
    codes = os.path.join(work, "codes")
    os.makedirs(codes)
    wrapper = '"$@" & echo $! > "$CODES/pid$OMPI_COMM_WORLD_RANK"; wait $!; c=$?; echo $c > "$CODES/rank$OMPI_COMM_WORLD_RANK"; exit $c'
    env = dict(os.environ, CODES=codes, UCHOSMA_CLUSTER_STATS="1")
    # orte_abort_on_non_zero_status 0: mpirun must not kill a rank's shell when another rank has
    # exited with 130 before it, so that every rank's own code is seen.
    p = subprocess.Popen(mpi_cmd(["sh", "-c", wrapper, "sh", prog, problem, "--out", out] + args,
                                 ["--mca", "orte_abort_on_non_zero_status", "0", "-x", "CODES"]),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not os.path.exists(os.path.join(out, "checkpoint.json")):
        time.sleep(0.05)
    time.sleep(0.3)
    pids = [int(open(os.path.join(codes, f"pid{r}")).read()) for r in range(RANKS)]
    for pid in pids:
        os.kill(pid, signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    err = err.decode(errors="replace")
    ranks = {f: open(os.path.join(codes, f)).read().strip() for f in sorted(os.listdir(codes)) if f.startswith("rank")}
    if set(ranks.values()) != {"130"} or len(ranks) != RANKS:
        failures.append(f"SIGTERM: exit codes per rank {ranks}, expected 130 on every rank\n{err[-2000:]}")
    for name in ("gains.json", "checkpoint.json", "summary.json"):
        if not os.path.exists(os.path.join(out, name)):
            failures.append(f"SIGTERM: {name} not written")
    if not failures:
        print(f"SIGTERM: every rank exit 130; gains.json, checkpoint.json, summary.json written")
        again = os.path.join(work, "interrupted_copy")
        shutil.copytree(out, again)
        for label, d, launch in (("without mpirun", out, lambda c: run(c, 600)),
                                 ("under mpirun", again, lambda c: run(mpi_cmd(c), 600))):
            rc, _, err = launch([prog, problem, "--out", d, "--resume"] + args)
            if rc != rc_ref or open(os.path.join(d, "gains.json"), "rb").read() != ref_gains:
                failures.append(f"--resume {label}: exit {rc} (uninterrupted {rc_ref}), gains.json "
                                f"{'differs' if rc == rc_ref else '?'}\n{err[-2000:]}")
            else:
                print(f"--resume {label}: the gains of the uninterrupted run")
else:
    sys.exit(f"unknown mode {mode}")

for f in failures:
    print("FAIL: " + f)
sys.exit(1 if failures else 0)
