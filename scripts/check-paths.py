#!/usr/bin/python3
"""Fails when a file of the repository names a path outside the repository.

A user's clone holds nothing beside it, so the build, the tests, the benchmarks and the
scripts may read only what is inside. Checked in every tracked file (every file under the
root when there is no git checkout, as in a source archive):

- the reference-material folder that sits beside a development checkout, by name;
- paths built from a folder variable that climb above the root: `${PROJECT_SOURCE_DIR}/..`,
  `${CMAKE_SOURCE_DIR}/..` and `$(git rev-parse --show-toplevel)/..` always do;
  `${CMAKE_CURRENT_SOURCE_DIR}/../..`, `${CMAKE_CURRENT_LIST_DIR}/..`, `$(dirname "$0")/..`
  and an `#include "../x"` do when the file's own folder is too shallow for them.

Usage: check-paths.py [ROOT]   (prints each finding as FILE:LINE: what, exits 1 if any)
       check-paths.py --self-test
"""
import os
import re
import subprocess
import sys
import tempfile

# Spelled in two pieces so that this file does not name the folder it looks for.
SIBLING = ".." + "/shared"

ROOT_VARIABLES = r"\$\{(?:PROJECT_SOURCE_DIR|CMAKE_SOURCE_DIR|VECUSIM_SOURCE_DIR)\}|\$\(git rev-parse --show-toplevel\)"
FILE_VARIABLES = (r"\$\{(?:CMAKE_CURRENT_SOURCE_DIR|CMAKE_CURRENT_LIST_DIR)\}"
                  r"|\$\(dirname \"?\$(?:0|\{BASH_SOURCE\[0\]\})\"?\)"
                  r"|#\s*include\s+\"")
CLIMB = r"((?:\.\./|\.\.(?=[\"'\s)}]|$))+)"
ROOT_CLIMB = re.compile(r"(?:" + ROOT_VARIABLES + r")\"?/" + CLIMB)
FILE_CLIMB = re.compile(r"(?:" + FILE_VARIABLES + r")\"?/?" + CLIMB)


def repository_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
        return [p for p in out.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for folder, dirs, names in os.walk(root):
            dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build") and d != "results"]
            files += [os.path.relpath(os.path.join(folder, n), root) for n in names]
        return files


def findings(root):
    for rel in sorted(repository_files(root)):
        path = os.path.join(root, rel)
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError:
            continue
        if b"\0" in data[:8192]:
            continue  # binary
        depth = rel.count("/")  # folders between the root and the file
        for number, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            if SIBLING in line:
                yield f"{rel}:{number}: names {SIBLING}, a folder outside the repository"
            for m in ROOT_CLIMB.finditer(line):
                yield f"{rel}:{number}: '{m.group(0)}' climbs above the repository root"
            for m in FILE_CLIMB.finditer(line):
                if m.group(1).count("..") > depth:
                    yield f"{rel}:{number}: '{m.group(0)}' climbs above the repository root from {os.path.dirname(rel) or '.'}"


def self_test():
    """The checker must find each kind of path it is meant to find, and nothing in a clean tree."""
    # The texts spell ".." as {up} so that this file does not hold the paths it looks for.
    cases = {
        "CMakeLists.txt": ("set(D ${{PROJECT_SOURCE_DIR}}/{up}/data)\n", 1),
        "tests/CMakeLists.txt": ("set(D ${{CMAKE_CURRENT_SOURCE_DIR}}/{up}/{up}/x)\nset(E ${{CMAKE_CURRENT_SOURCE_DIR}}/{up}/y)\n", 1),
        "scripts/a.sh": ('cd "$(dirname "$0")/{up}/{up}"\ncd "$(dirname "$0")/{up}"\n', 1),
        "src/a.cpp": ('#include "{up}/{up}/up.hpp"\n#include "{up}/ok.hpp"\n', 1),
        "docs/b.txt": ("see {sibling}/dbc\n", 1),
        "clean.txt": ("nothing {up}/ here ${{PROJECT_SOURCE_DIR}}/tests\n", 0),
    }
    cases = {rel: (text.format(up="..", sibling=SIBLING), n) for rel, (text, n) in cases.items()}
    with tempfile.TemporaryDirectory() as root:
        for rel, (text, _) in cases.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)
        found = list(findings(root))
    bad = []
    for rel, (_, expected) in cases.items():
        got = sum(1 for line in found if line.startswith(rel + ":"))
        if got != expected:
            bad.append(f"{rel}: expected {expected} finding(s), got {got}")
    for line in bad:
        print("check-paths self-test:", line, file=sys.stderr)
    return 1 if bad else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    found = list(findings(root))
    for line in found:
        print(line)
    if found:
        print(f"check-paths: {len(found)} path(s) outside the repository", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
