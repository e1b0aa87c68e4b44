#!/usr/bin/env python3
"""Runs rows of tests/bad_inputs/MANIFEST.tsv through the real programs and checks, per run:
the exit code, the message fragment (on stderr for bad input, exit 2; on stdout or stderr for
outcomes), no crash (killed by a signal or exit >= 128, or a sanitizer report), no hang (timeout),
and no partial output: on exit 2 none of the --json / --csv / --out targets exists afterwards;
otherwise the --json file exists and is complete JSON.

usage: run_bad_input.py --verify BIN --sim BIN --problems DIR --work DIR [--timeout S]
                        [--verify-full-args ARGS] [ROW...]
ROW is K:TOOL (the K-th data row of the manifest, counted from 1, with one of its tools) or a
FILE (every row of that file); no ROW = every row.

Manifest columns (tab separated, '#' comments): file, tool, args, exit, fragment.
  tool: verify-cond (uchosma-verify --conditions-only), verify-full (uchosma-verify, full
        verification; the problem file itself keeps the budget small, and --verify-full-args, a
        ';'-separated list, adds options: lighter searches under the sanitizers), sim (uchosma-sim), or
        all (the three, same exit code and fragment).
  args: extra arguments, '-' for none; {file} is the row's file (else it is the first argument),
        {problems} the shipped problems folder, {dir} this folder.
"""
import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def rows(manifest):
    out = []
    k = 0
    with open(manifest, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            cols = line.split("\t")
            if len(cols) != 5:
                sys.exit(f"{manifest}:{n}: expected 5 tab-separated columns, got {len(cols)}")
            file, tool, args, code, frag = cols
            k += 1
            tools = ["verify-cond", "verify-full", "sim"] if tool == "all" else [tool]
            for t in tools:
                if t not in ("verify-cond", "verify-full", "sim"):
                    sys.exit(f"{manifest}:{n}: unknown tool {t}")
                out.append(dict(name=f"{file}:{t}", key=f"{k}:{t}", file=file, tool=t, args=args,
                                code=int(code), frag=frag, line=n))
    return out


def run_row(r, a):
    work = os.path.join(a.work, r["key"].replace(":", "."))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    path = os.path.join(HERE, r["file"])
    args = [] if r["args"] == "-" else shlex.split(r["args"])
    args = [x.replace("{file}", path).replace("{problems}", a.problems).replace("{dir}", HERE)
            for x in args]
    if not any(path in x for x in args):
        args = [path] + args
    outputs = {"json": os.path.join(work, "out.json")}
    if r["tool"] == "sim":
        outputs["csv"] = os.path.join(work, "out.csv")
        cmd = [a.sim] + args + ["--json", outputs["json"], "--csv", outputs["csv"]]
    else:
        cmd = [a.verify] + args + ["--json", outputs["json"]]
        if r["tool"] == "verify-cond":
            cmd.append("--conditions-only")
        else:
            outputs["out"] = os.path.join(work, "report")
            cmd += ["--out", outputs["out"], "--threads", "2"] + a.verify_full_args
    problems = []
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=a.timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return [f"hang: no exit within {a.timeout} s"], cmd, "", ""
    out = p.stdout.decode("utf-8", "replace")
    err = p.stderr.decode("utf-8", "replace")
    rc = p.returncode
    if rc < 0 or rc >= 128:
        problems.append(f"crash: exit {rc}")
    if "Sanitizer" in err or "runtime error:" in err:
        problems.append("sanitizer report on stderr")
    if rc != r["code"]:
        problems.append(f"exit code {rc}, expected {r['code']}")
    where = err if r["code"] == 2 else out + err
    if r["frag"] not in where:
        problems.append(f"{'stderr' if r['code'] == 2 else 'output'} lacks: {r['frag']}")
    if rc == 2:
        for kind, f in outputs.items():
            if os.path.exists(f):
                problems.append(f"partial output: --{kind} {f} was written on bad input")
    elif rc in (0, 1, 3):
        try:
            with open(outputs["json"], encoding="utf-8") as fh:
                json.load(fh)
        except (OSError, ValueError) as e:
            problems.append(f"--json output missing or incomplete: {e}")
    leftovers = [f for f in os.listdir(work) if ".tmp" in f or f.startswith(".")]
    if leftovers:
        problems.append(f"temporary files left behind: {leftovers}")
    return problems, cmd, out, err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--verify", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--problems", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--manifest", default=os.path.join(HERE, "MANIFEST.tsv"))
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--verify-full-args", default="",
                    help="';'-separated options added to every verify-full run")
    ap.add_argument("row", nargs="*")
    a = ap.parse_args()
    a.verify_full_args = [x for x in a.verify_full_args.split(";") if x]
    all_rows = rows(a.manifest)
    chosen = [r for r in all_rows if not a.row or r["key"] in a.row or r["file"] in a.row]
    if not chosen:
        sys.exit(f"no manifest row matches {a.row}")
    failed = 0
    for r in chosen:
        problems, cmd, out, err = run_row(r, a)
        if problems:
            failed += 1
            print(f"FAIL {r['name']} (MANIFEST.tsv:{r['line']}): " + "; ".join(problems))
            print("  command: " + " ".join(shlex.quote(c) for c in cmd))
            print("  stderr: " + err.strip()[:2000].replace("\n", "\n          "))
        else:
            print(f"ok   {r['name']}")
    print(f"{len(chosen) - failed}/{len(chosen)} bad-input runs as expected")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
