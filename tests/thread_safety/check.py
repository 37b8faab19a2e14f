"""Clang's thread-safety analysis over every file of the project that locks.

The project builds with GCC, which does not check lock annotations. This
runs clang++ -fsyntax-only -Wthread-safety -Werror=thread-safety on each
translation unit of the build (compile_commands.json) whose source, or a
project header it includes, uses the annotated lock (port/mutex.h), with the
build's own flags. It also checks that the analysis is on: a file that
reads a guarded field without its lock must fail it. Exits 1 on any finding.

    /usr/bin/python3 tests/thread_safety/check.py BUILD_DIR SOURCE_DIR
"""

import concurrent.futures
import json
import os
import re
import shlex
import subprocess
import sys

LOCK_WORDS = re.compile(r"\b(MutexLock|CondVar|ABSL_GUARDED_BY|ABSL_EXCLUSIVE_LOCKS_REQUIRED|Mutex)\b")
INCLUDE = re.compile(r'^#include "([^"]+)"', re.M)
# GCC's options that Clang does not take.
GCC_ONLY = ("-fvect-cost-model", "-fno-semantic-interposition")


def uses_locks(path, source_dir, seen):
    if path in seen:
        return False
    seen.add(path)
    try:
        text = open(path, encoding="utf-8", errors="replace").read()
    except OSError:
        return False
    if LOCK_WORDS.search(text):
        return True
    for header in INCLUDE.findall(text):
        full = os.path.join(source_dir, header)
        if os.path.exists(full) and uses_locks(full, source_dir, seen):
            return True
    return False


def clang_command(entry, source):
    args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    out = ["clang++", "-fsyntax-only"]
    skip = False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if a in ("-c", "-MD", "-MMD") or a == entry["file"] or a.startswith(GCC_ONLY):
            continue
        out.append(a)
    # After the build's flags: nothing there turns the analysis off.
    out += ["-Wthread-safety", "-Werror=thread-safety", source]
    return out


def run(command, cwd):
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True)


def main():
    build_dir, source_dir = (os.path.abspath(p) for p in sys.argv[1:3])
    entries = json.load(open(os.path.join(build_dir, "compile_commands.json")))
    jobs = []
    for entry in entries:
        source = os.path.abspath(os.path.join(entry["directory"], entry["file"]))
        if not source.startswith(source_dir + os.sep) or "/build" in source[len(source_dir):]:
            continue
        if uses_locks(source, source_dir, set()):
            jobs.append((source, clang_command(entry, source), entry["directory"]))
    if not jobs:
        print("no translation unit uses the annotated lock: is compile_commands.json stale?")
        return 1
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = pool.map(lambda job: (job[0], run(job[1], job[2])), jobs)
        for source, result in results:
            if result.returncode != 0:
                failed += 1
                print(f"FAIL {os.path.relpath(source, source_dir)}\n{result.stderr}")
    print(f"{len(jobs) - failed} of {len(jobs)} translation units pass the thread-safety analysis")
    # The analysis is on: the same flags refuse an unguarded read.
    probe = os.path.join(source_dir, "tests/thread_safety/unguarded_read.cc")
    base = ["clang++", "-fsyntax-only", "-std=c++20", "-Wthread-safety",
            "-Werror=thread-safety", "-I", source_dir, "-I", os.path.join(source_dir, "include")]
    if run(base + [probe], source_dir).returncode == 0:
        print("the unguarded read passed the analysis: the check is off")
        failed += 1
    if run(base + ["-DPOMCPE_READ_UNDER_LOCK", probe], source_dir).returncode != 0:
        print("the guarded read failed to build: the probe is broken")
        failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
