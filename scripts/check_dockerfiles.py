#!/usr/bin/env python3
"""Checks docker/*.Dockerfile without a Docker engine (none runs on the development machines or
in CI): each file parses (line continuations, one instruction a line); CMD and ENTRYPOINT in exec
form are valid JSON arrays of strings (a trailing comment made one a shell-form string); every
RUN step passes `sh -n` (and shellcheck, where installed); every script a RUN step runs exists, is
executable and passes `bash -n`, shellcheck and, for install_deps.sh, its --check mode; every
COPY source exists and is not excluded by .dockerignore, which must exclude build trees and out/;
every image is multi-stage, its final stage builds nothing (no compiler, no cmake, no sources)
and copies only programs its build stage builds; and the final stage installs the Debian package
of every shared library those programs need (from the built binaries).

Usage: scripts/check_dockerfiles.py --bin-dir build/bin
Prints one line per check and "N passed, N failed"; exit 1 when any failed."""
import argparse
import fnmatch
import glob
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Always in debian:12-slim (essential, or needed by apt and dpkg).
BASE_PACKAGES = {"libc6", "libgcc-s1", "libstdc++6", "zlib1g"}

passed = failed = 0


def check(ok, what):
    global passed, failed
    print(("ok    " if ok else "FAIL  ") + what)
    if ok:
        passed += 1
    else:
        failed += 1
    return ok


def instructions(path):
    """(line number, KEYWORD, arguments) of each instruction, continuations joined."""
    out, buf, start = [], "", 0
    with open(path) as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not buf and (not line.strip() or line.lstrip().startswith("#")):
                continue
            if not buf:
                start = n
            if line.endswith("\\"):
                buf += line[:-1] + " "
                continue
            buf += line
            keyword, _, args = buf.strip().partition(" ")
            out.append((start, keyword.upper(), args.strip()))
            buf = ""
    if buf:
        raise ValueError(f"{path}: the file ends inside a continued line")
    return out


def stages(instrs):
    """[{name, lines}] split at each FROM."""
    result = []
    for n, key, args in instrs:
        if key == "FROM":
            words = args.split()
            name = words[2] if len(words) >= 3 and words[1].upper() == "AS" else None
            result.append({"name": name, "from": words[0], "instrs": []})
        elif result:
            result[-1]["instrs"].append((n, key, args))
    return result


def dockerignore_patterns():
    path = os.path.join(ROOT, ".dockerignore")
    if not os.path.exists(path):
        return None
    pats = []
    for line in open(path):
        line = line.strip()
        if line and not line.startswith("#"):
            pats.append(line.rstrip("/"))
    return pats


def ignored(rel, patterns):
    rel = rel.rstrip("/")
    for p in patterns:
        bare = p[3:] if p.startswith("**/") else p
        if fnmatch.fnmatch(rel, p) or fnmatch.fnmatch(os.path.basename(rel), bare):
            return True
        if rel.startswith(p + "/"):
            return True
    return False


def package_of(library, binary):
    """The Debian package holding the shared library that binary loads as `library`."""
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True).stdout
    m = re.search(r"^\s*" + re.escape(library) + r" => (\S+)", ldd, re.M)
    if not m:
        return None
    real = os.path.realpath(m.group(1))
    for candidate in (real, m.group(1)):
        r = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
        if r.returncode == 0:
            return r.stdout.split(":")[0].strip()
    # /lib is a link to /usr/lib on Debian 12: dpkg knows one spelling of the path.
    alt = real.replace("/usr/lib/", "/lib/", 1) if real.startswith("/usr/lib/") else real
    r = subprocess.run(["dpkg", "-S", alt], capture_output=True, text=True)
    return r.stdout.split(":")[0].strip() if r.returncode == 0 else None


def needed_libraries(binary):
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True).stdout
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out)


def check_script(script):
    rel = os.path.relpath(script, ROOT)
    if not check(os.path.isfile(script), f"{rel} exists"):
        return
    check(os.access(script, os.X_OK), f"{rel} is executable")
    check(subprocess.run(["bash", "-n", script]).returncode == 0, f"{rel}: bash -n")
    if shutil.which("shellcheck"):
        check(subprocess.run(["shellcheck", script]).returncode == 0, f"{rel}: shellcheck")
    if os.path.basename(script) == "install_deps.sh":
        r = subprocess.run([script, "--check"], capture_output=True, text=True)
        check(r.returncode == 0,
              f"{rel} --check: every package it lists is installed here {r.stdout.strip()}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True, help="the build's bin directory")
    bin_dir = ap.parse_args().bin_dir

    patterns = dockerignore_patterns()
    if check(patterns is not None, ".dockerignore exists"):
        for rel in ("build", "build/bin", "build-asan", "out", "out/replay"):
            check(ignored(rel, patterns), f".dockerignore excludes {rel}/")
        for rel in ("CMakeLists.txt", "library_data", "scripts/install_deps.sh", "common",
                    "robot_client", "server", "proto", "protocol", "tools", "simulator", "dlc"):
            check(not ignored(rel, patterns), f".dockerignore keeps {rel}")
    patterns = patterns or []

    scripts_seen = set()
    files = sorted(glob.glob(os.path.join(ROOT, "docker", "*.Dockerfile")))
    check(len(files) >= 3, f"{len(files)} Dockerfiles found")
    for path in files:
        name = os.path.relpath(path, ROOT)
        try:
            instrs = instructions(path)
        except ValueError as e:
            check(False, str(e))
            continue
        check(instrs and instrs[0][1] == "FROM", f"{name}: starts with FROM")
        for n, key, args in instrs:
            if key in ("CMD", "ENTRYPOINT") and args.startswith("["):
                try:
                    value = json.loads(args)
                    ok = isinstance(value, list) and all(isinstance(v, str) for v in value)
                except json.JSONDecodeError:
                    ok = False
                check(ok, f"{name}:{n}: {key} is a JSON array of strings (exec form)")
            if key == "RUN":
                r = subprocess.run(["sh", "-n", "-c", args], capture_output=True, text=True)
                check(r.returncode == 0, f"{name}:{n}: RUN passes sh -n {r.stderr.strip()}")
                if shutil.which("shellcheck"):
                    r = subprocess.run(["shellcheck", "-s", "sh", "-"], input=args,
                                       capture_output=True, text=True)
                    check(r.returncode == 0, f"{name}:{n}: RUN passes shellcheck {r.stdout}")
                for word in shlex.split(args):
                    if word.startswith("./scripts/") or word.startswith("scripts/"):
                        scripts_seen.add(os.path.join(ROOT, word.lstrip("./")))
            if key == "COPY" and "--from=" not in args:
                sources = [w for w in shlex.split(args) if not w.startswith("--")][:-1]
                for src in sources:
                    rel = os.path.normpath(src)
                    check(os.path.exists(os.path.join(ROOT, rel)), f"{name}:{n}: COPY {src} exists")
                    if rel != ".":
                        check(not ignored(rel, patterns),
                              f"{name}:{n}: COPY {src} is not excluded by .dockerignore")

        st = stages(instrs)
        if not check(len(st) >= 2, f"{name}: multi-stage ({len(st)} stages)"):
            continue
        build_stages = {s["name"]: s for s in st[:-1] if s["name"]}
        final = st[-1]
        final_runs = " ".join(a for _, k, a in final["instrs"] if k == "RUN")
        check(not re.search(r"\b(cmake|install_deps\.sh|build-essential|g\+\+|gcc)\b", final_runs),
              f"{name}: the final stage builds nothing")
        check(not any(k == "COPY" and "--from=" not in a for _, k, a in final["instrs"]),
              f"{name}: the final stage copies nothing from the sources")
        installed = set()
        for m in re.finditer(r"apt-get install ((?:\S+\s*)+?)(?:&&|$)", final_runs):
            installed |= {w for w in m.group(1).split() if not w.startswith("-")}
        programs = []
        for n, key, args in final["instrs"]:
            m = re.match(r"--from=(\S+)\s+(.*)", args) if key == "COPY" else None
            if not m:
                continue
            stage = build_stages.get(m.group(1))
            if not check(stage is not None, f"{name}:{n}: COPY --from={m.group(1)} names a stage"):
                continue
            stage_runs = " ".join(a for _, k, a in stage["instrs"] if k == "RUN")
            targets = set()
            for t in re.finditer(r"--target((?:\s+[A-Za-z0-9_]+)+)", stage_runs):
                targets |= set(t.group(1).split())
            for src in shlex.split(m.group(2))[:-1]:
                if "/build/bin/" not in src:
                    continue
                prog = os.path.basename(src)
                check(prog in targets, f"{name}:{n}: {prog} is a --target of stage {m.group(1)}")
                programs.append(prog)
        if name.endswith("client.Dockerfile"):
            check(sorted(programs) == ["dlc_client", "dlc_replay"],
                  f"{name}: the client image holds only dlc_client and dlc_replay ({programs})")
        for prog in programs:
            binary = os.path.join(bin_dir, prog)
            if not check(os.path.isfile(binary), f"{name}: {prog} was built in {bin_dir}"):
                continue
            # The image's build configures the client without the simulator (robot-only, or
            # DLC_CLIENT_SIM=OFF): so must the check.
            run_lines = " ".join(
                a for s in build_stages.values() for _, k, a in s["instrs"] if k == "RUN")
            if prog == "dlc_client" and ("DLC_CLIENT_SIM=OFF" in run_lines
                                         or "DLC_ROBOT_ONLY=ON" in run_lines):
                libs = [l for l in needed_libraries(binary)
                        if not re.match(r"lib(mujoco|png16|EGL)\.", l)]
            else:
                libs = needed_libraries(binary)
            # A sanitizer build (scripts/sanitize.sh) links its runtime, which no image build has.
            libs = [l for l in libs if not re.match(r"lib(asan|ubsan|lsan|tsan)\.", l)]
            for lib in libs:
                pkg = package_of(lib, binary)
                if not check(pkg is not None, f"{name}: {prog} needs {lib}, a Debian package's"):
                    continue
                base = re.sub(r":.*", "", pkg)
                check(base in BASE_PACKAGES or base in installed,
                      f"{name}: {prog} needs {lib} ({base}), installed in the final stage")

    for script in sorted(scripts_seen):
        check_script(script)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
