#!/usr/bin/env python3
"""gcc's front-end warnings on the host translation units a tree did not compile.

usage: gcc_syntax_check.py BUILD_DIR [--built-after STAMP] [-j JOBS]

CI's gcc release tree (tools/dev test) compiles fully (-O3, warnings as errors)
only the programs its closed_loop and campaign tests run (the CMake target
stickslip_release_checks; the runtime core library is among them). This runs
every other translation unit in BUILD_DIR/compile_commands.json with its own
command, "-o OBJECT -c" replaced by -fsyntax-only, JOBS at a time, and fails
with the compiler's output if any of them prints anything or fails (the flags
include -Werror). A unit whose object is newer than STAMP (a file touched just
before that build) was compiled fully, and is skipped.

-fsyntax-only runs the parser and template instantiation only, not gcc's
middle end: the warnings that need optimisation (-Warray-bounds,
-Wmaybe-uninitialized, -Wstringop-*, -Wrestrict) come only from the fully
built targets. clang (host-clang) still compiles every unit.

python3 is on every CI machine: clang-tidy (tools/debian-packages.txt)
depends on it.
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import subprocess
import sys
import time

SOURCES = ('.c', '.cc', '.cpp', '.cxx')


def syntax_only(argv):
    """The unit's command with its object output, -c and dependency file flags
    replaced by -fsyntax-only (appended: argv[0] may be a launcher such as ccache)."""
    out, skip, obj = [], False, None
    for i, arg in enumerate(argv):
        if skip:
            skip = False
        elif arg == '-o' and i + 1 < len(argv):
            obj, skip = argv[i + 1], True
        elif arg in ('-MT', '-MF', '-MQ'):
            skip = True
        elif arg not in ('-c', '-MD', '-MMD'):
            out.append(arg)
    return out + ['-fsyntax-only'], obj


def units(build, stamp_mtime):
    path = os.path.join(build, 'compile_commands.json')
    try:
        with open(path) as f:
            entries = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f'gcc_syntax_check: cannot read {path}: {e} (configure with CMAKE_EXPORT_COMPILE_COMMANDS)')
    checked, skipped = [], 0
    for e in entries:
        if not e['file'].endswith(SOURCES):
            continue
        argv = e['arguments'] if 'arguments' in e else shlex.split(e['command'])
        command, obj = syntax_only(argv)
        if obj is None:
            sys.exit(f'gcc_syntax_check: no "-o OBJECT" in the command of {e["file"]}')
        obj = os.path.join(e['directory'], obj)
        if stamp_mtime is not None and os.path.exists(obj) and os.path.getmtime(obj) >= stamp_mtime:
            skipped += 1
            continue
        checked.append((e['file'], e['directory'], command))
    return checked, skipped


def check(unit):
    source, directory, command = unit
    start = time.monotonic()
    run = subprocess.run(command, cwd=directory, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return source, command, run.returncode, run.stdout, time.monotonic() - start


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('build')
    p.add_argument('--built-after', metavar='STAMP', help='skip units whose object is newer than this file')
    p.add_argument('-j', '--jobs', type=int, default=os.cpu_count() or 2)
    a = p.parse_args()
    stamp = os.path.getmtime(a.built_after) if a.built_after else None
    todo, skipped = units(a.build, stamp)
    failed, seconds = 0, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for source, command, code, output, took_s in pool.map(check, todo):
            seconds.append((took_s, os.path.relpath(source)))
            if code != 0 or output:
                failed += 1
                print(f'--- {source} (exit {code}):\n{shlex.join(command)}\n{output}', file=sys.stderr)
    print(f'gcc -fsyntax-only: {len(todo)} units checked, {skipped} skipped (compiled fully), {failed} failed')
    slowest = sorted(seconds, reverse=True)[:5]
    print('slowest: ' + ', '.join(f'{name} {took_s:.1f} s' for took_s, name in slowest))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
