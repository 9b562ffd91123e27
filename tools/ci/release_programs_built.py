#!/usr/bin/env python3
"""Fail when a test of the given labels runs a program the tree has not built.

usage: release_programs_built.py BUILD_DIR LABEL_REGEX

CI's gcc release tree builds only stickslip_release_checks (host_tests/CMakeLists.txt)
before it runs these tests. CTest marks a test whose executable is missing
"Not Run" (a failure too); this says which, and also catches a program passed
as an argument (the browser tests' station), from BUILD_DIR/bin. Programs that
a script finds from --build (tools/campaign/campaign.sh) are checked by the
script, which stops with "... is missing".
"""
import json
import os
import subprocess
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2])
    build, labels = os.path.abspath(sys.argv[1]), sys.argv[2]
    listing = subprocess.run(['ctest', '--test-dir', build, '-L', labels, '--show-only=json-v1'],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True)
    tests = json.loads(listing.stdout)['tests']
    if not tests:
        sys.exit(f'release_programs_built: no test in {build} has a label matching {labels}')
    bin_dir = os.path.join(build, 'bin') + os.sep
    missing = []
    for t in tests:
        command = t.get('command')
        if not command:
            missing.append(f'{t["name"]}: CTest cannot find its executable')
            continue
        for arg in command:
            if arg.startswith(bin_dir) and not os.access(arg, os.X_OK):
                missing.append(f'{t["name"]}: {arg} is not built')
    for m in missing:
        print(m, file=sys.stderr)
    if missing:
        print('add the program to stickslip_release_checks (add_dependencies next to the test)', file=sys.stderr)
        return 1
    print(f'{len(tests)} tests labelled {labels}: every program they name is built')
    return 0


if __name__ == '__main__':
    sys.exit(main())
