#!/usr/bin/env python3
"""The README's example outputs against this build (ctest readme_examples).

Every fenced block of README.md whose lines start with `$ build/bin/` (or `build-robot/bin/`)
is run: each `$ ` line is a command, the lines after it (up to the next command) are output it
must print. Outputs may be shortened (a line may end in `...`, lines may be left out), and numbers,
addresses and absolute paths may differ from run to run: they are compared as placeholders. So
the test fails when an example's command no longer works or its output no longer has the lines
shown (a renamed field, a changed verdict), not when a time differs. An example of a refusal
shows its exit status as an output line `(exit N)`; every other command must exit 0.

The commands run in a scratch directory WORK (their `out/` is WORK/out), the server address of the examples is a
dlc_server this script starts on loopback (with a fresh key, given to the clients), and
`library_data/` is the source tree's: the one of this script's repository, also as the programs'
default data directory (DLC_DATA_DIR), so a checkout checked with another tree's build runs on
its own data.
  scripts/check_readme_examples.py --bin-dir build/bin --work DIR
"""
import argparse
import os
import re
import shlex
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mask(line):
    line = re.sub(r"/[\w./+-]+", "PATH", line)  # absolute paths
    line = re.sub(r"\b\d+\.\d+\.\d+\.\d+(:\d+)?", "ADDR", line)
    line = re.sub(r"\b[0-9a-f]{8,}\b", "HEX", line)  # request and key ids
    line = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", line)
    return re.sub(r"\s+", " ", line).strip()


def blocks(readme):
    """(commands with their expected lines) per fenced block that runs a build/bin program."""
    out, current, inside = [], None, False
    for line in open(readme, encoding="utf-8").read().split("\n"):
        if line.startswith("```"):
            if inside and current:
                out.append(current)
            inside, current = not inside, None
            continue
        if not inside:
            continue
        if line.startswith("$ "):
            if current is None:
                current = []
            current.append([line[2:], []])
        elif current:
            current[-1][1].append(line)
    return [b for b in out if any(re.match(r"(build|build-robot)/bin/", c) for c, _ in b)]


def program_env():
    """The environment of the examples' programs: the repository's library_data by default."""
    return dict(os.environ, DLC_DATA_DIR=os.path.join(ROOT, "library_data"))


def start_server(bin_dir, work):
    log = open(os.path.join(work, "server.log"), "w")
    # The key where a first start puts it, in a home directory of the scratch tree.
    key = os.path.join(work, ".config", "dlc", "psk.key")
    if os.path.exists(key):
        os.remove(key)  # a fresh key each run, as on a first start
    env = dict(program_env(), HOME=work)
    env.pop("XDG_CONFIG_HOME", None)
    proc = subprocess.Popen([os.path.join(bin_dir, "dlc_server"), "--bind", "127.0.0.1", "--port",
                             "0"], stderr=log, stdout=log, env=env)
    for _ in range(200):
        text = open(log.name).read()
        m = re.search(r"listening on 127\.0\.0\.1:(\d+)", text)
        if m:
            return proc, int(m.group(1)), key, log.name
        if proc.poll() is not None:
            break
        time.sleep(0.1)
    proc.kill()
    sys.exit("check_readme_examples: dlc_server did not start:\n" + open(log.name).read())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("files", nargs="*", default=["README.md"],
                    help="markdown files, relative to the repository (default README.md)")
    args = ap.parse_args()
    bin_dir, work = os.path.abspath(args.bin_dir), os.path.abspath(args.work)
    os.makedirs(os.path.join(work, "out"), exist_ok=True)  # the examples' out/
    server, port, key, server_log = start_server(bin_dir, work)
    failures, checked = 0, 0
    try:
        for block in [b for f in args.files for b in blocks(os.path.join(ROOT, f))]:
            for command, expected in block:
                m = re.fullmatch(r"cat (\S+)", command.strip())
                if m:  # an input file the next commands read, shown with its content
                    with open(os.path.join(work, m.group(1)), "w") as f:
                        f.write("\n".join(expected) + "\n")
                    continue
                m = re.fullmatch(r"mkdir -p (\S+)", command.strip())
                if m:  # directories of the scratch tree
                    os.makedirs(os.path.join(work, m.group(1)), exist_ok=True)
                    continue
                if not re.match(r"(build|build-robot)/bin/", command):
                    continue
                words = shlex.split(command)
                program = os.path.basename(words[0])
                if program == "dlc_server":
                    # Already running (on loopback): its log holds what the example shows.
                    output = open(server_log).read()
                else:
                    argv = [os.path.join(bin_dir, program)]
                    for w in words[1:]:
                        w = re.sub(r"^\d+\.\d+\.\d+\.\d+:\d+$", "127.0.0.1:%d" % port, w)
                        if w.startswith("library_data/"):
                            w = os.path.join(ROOT, w)
                        argv.append(w)
                    if program == "dlc_cspace" and "--out" not in argv:
                        sys.exit("check_readme_examples: `%s` would rewrite the shipped tables; "
                                 "give the example an --out" % command)
                    if program in ("dlc_client", "dlc_replay"):
                        argv += ["--key-file", key]
                    if program in ("dlc_plan", "dlc_client") and "--out" in argv \
                            and "--force" not in argv:
                        argv.append("--force")
                    run = subprocess.run(argv, cwd=work, capture_output=True, text=True,
                                         timeout=300, env=program_env())
                    output = run.stdout + run.stderr
                    # An example of a refusal shows its exit status as a line "(exit N)".
                    want_exit = 0
                    for line in expected:
                        m = re.fullmatch(r"\(exit (\d+)\)", line.strip())
                        if m:
                            want_exit = int(m.group(1))
                    expected = [l for l in expected if not re.fullmatch(r"\(exit \d+\)", l.strip())]
                    if run.returncode != want_exit:
                        failures += 1
                        print("FAIL  `%s` exited %d, not %d:\n%s"
                              % (command, run.returncode, want_exit, output))
                        continue
                # Paths as the docs write them: relative to the repository or the scratch tree.
                output = output.replace(work + "/", "").replace(ROOT + "/", "")
                got = [mask(l) for l in output.split("\n")]
                for line in expected:
                    want = mask(line.split("...")[0].replace("~/", ""))
                    if not want:
                        continue
                    checked += 1
                    if not any(g.startswith(want) for g in got):
                        failures += 1
                        print("FAIL  `%s`: no line like\n        %s\n      in its output:\n%s"
                              % (command, line, output))
                print("ok    `%s` (%d lines shown)" % (command, len(expected)))
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=30)
    print("%d example lines checked, %d failures" % (checked, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
