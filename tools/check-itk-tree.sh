#!/bin/sh
# Checks the module as ITK's own builds take it, with no ITK build (CI cannot fetch ITK, so this
# runs by hand), in three ways:
# - in the ITK tree: ITK configured with Module_UnionOfSpheres, its tests and the examples on;
# - ITKModuleExternal: ITK configured alone, then the module against that ITK;
# - as a remote module: ITK fetching it by UnionOfSpheres.remote.cmake (this clone and its HEAD in
#   place of the published repository) and configuring it, with tests on.
# The first two times every translation unit of the module (src/, test/ with ITK's header tests, the uos
# command line, the README snippets and the wrapping instantiations) is compiled syntax-only with
# the flags the configure gives it, ITK's warning flags included. A configure error, a compile
# error or any warning fails.
#
# Usage: tools/check-itk-tree.sh ITK_SOURCE_DIR [BUILD_DIR]
#   ITK_SOURCE_DIR  an ITK 5.4 source tree, e.g. from git archive v5.4.4 of ITK's repository
#   BUILD_DIR       where ITK is configured with the module (default /tmp/uos-itk-tree; reused
#                   when it exists); BUILD_DIR-itk and BUILD_DIR-external hold the second way,
#                   BUILD_DIR-remote the third
# The module is linked into ITK_SOURCE_DIR/Modules/Remote/UnionOfSpheres for the first way, and
# cloned there with the remote file beside it for the third; both are removed at the end.
set -eu

module=$(cd "$(dirname "$0")/.." && pwd)
itk=$(cd "${1:?usage: tools/check-itk-tree.sh ITK_SOURCE_DIR [BUILD_DIR]}" && pwd)
build=${2:-/tmp/uos-itk-tree}
if [ ! -f "$itk/CMake/ITKModuleMacros.cmake" ]; then
  echo "check-itk-tree: $itk is not an ITK source tree" >&2
  exit 2
fi

link=$itk/Modules/Remote/UnionOfSpheres
remote=$itk/Modules/Remote/UnionOfSpheres.remote.cmake
if [ -e "$remote" ]; then
  echo "check-itk-tree: $remote exists; remove it" >&2
  exit 2
fi
if [ -L "$link" ] || [ ! -e "$link" ]; then
  ln -sfn "$module" "$link"
  trap 'rm -f "$remote"; if [ -L "$link" ]; then rm -f "$link"; else rm -rf "$link"; fi' EXIT
elif [ "$(cd "$link" && pwd -P)" != "$(cd "$module" && pwd -P)" ]; then
  echo "check-itk-tree: $link exists and is another copy of the module; remove it" >&2
  exit 2
fi

# Compiles the module's translation units of the build $1 syntax-only; $2 is the module's binary
# directory there, $3 its source directory as that build names it.
compile_units() {
  python3 - "$module" "$itk" "$1" "$2" "$3" <<'EOF'
import concurrent.futures, glob, json, os, re, shlex, subprocess, sys

# The module, ITK's source, the build, the module's binary directory there, and its source
# directory as the build names it.
module, itk, build, generated, seenSource = sys.argv[1:6]
module, build, generated = (os.path.realpath(p) for p in (module, build, generated))
# ITK's header tests (each public header included alone) are generated at build time: here.
maximum = re.search(r"^MAXIMUM_NUMBER_OF_HEADERS:STRING=(\d+)$",
                    open(os.path.join(build, "CMakeCache.txt")).read(), re.M).group(1)
for test in range(1, 100):
    if not os.path.exists(os.path.join(generated, "test", f"UnionOfSpheresHeaderTest{test}.cxx")):
        subprocess.run([sys.executable, os.path.join(itk, "Utilities", "Maintenance", "BuildHeaderTest.py"),
                               "UnionOfSpheres", seenSource, generated,
                               maximum, str(test)], capture_output=True, text=True)
        if not os.path.exists(os.path.join(generated, "test", f"UnionOfSpheresHeaderTest{test}.cxx")):
            break
# The wrong .wrap files of the tests must fail to compile; they are not checked here.
mustFail = {os.path.splitext(os.path.basename(w))[0] + "Instantiations.cxx"
            for w in glob.glob(os.path.join(module, "test", "Input", "wrapping", "*.wrap"))}
units = []
for entry in json.load(open(os.path.join(build, "compile_commands.json"))):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if (path.startswith(module + os.sep) or path.startswith(generated + os.sep)) and \
            os.path.basename(path) not in mustFail:
        units.append((path, entry))
if not units:
    sys.exit("check-itk-tree: no translation unit of the module in compile_commands.json")

def check(unit):
    path, entry = unit
    words = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    if "-o" in words:
        at = words.index("-o")
        del words[at:at + 2]
    result = subprocess.run(words + ["-fsyntax-only"], cwd=entry["directory"], capture_output=True, text=True)
    return path, result.returncode, result.stderr

failed = 0
with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
    for path, code, errors in pool.map(check, sorted(units)):
        shown = os.path.relpath(path, module if path.startswith(module) else build)
        print(("ok   " if code == 0 and not errors else "FAIL ") + shown, flush=True)
        if code != 0 or errors:
            failed += 1
            print(errors, flush=True)
flags = shlex.split(units[0][1].get("command", ""))
print("warning flags: " + (" ".join(sorted({f for f in flags if f.startswith("-W")})) or "none"))
print(f"{len(units) - failed} of {len(units)} translation units compile without a warning")
sys.exit(1 if failed else 0)
EOF
}

echo "== ITK tree: configure ITK ($(git -C "$itk" describe --tags 2>/dev/null || basename "$itk")) in $build"
cmake -S "$itk" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DModule_UnionOfSpheres=ON -DBUILD_TESTING=ON -DBUILD_EXAMPLES=ON -DITK_WRAP_PYTHON=OFF >"$build.configure.log" 2>&1 ||
  {
    tail -40 "$build.configure.log"
    echo "check-itk-tree: configuring ITK failed (log: $build.configure.log)" >&2
    exit 1
  }
echo "== ITK tree: the module's translation units, syntax-only with ITK's flags"
compile_units "$build" "$build/Modules/Remote/UnionOfSpheres" "$link"

# The same ITK without the module, then the module on its own against it (ITKModuleExternal).
rm -f "$link"
echo "== ITKModuleExternal: configure ITK alone in $build-itk, then the module in $build-external"
cmake -S "$itk" -B "$build-itk" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF \
  -DITK_WRAP_PYTHON=OFF >"$build-itk.configure.log" 2>&1 ||
  {
    tail -40 "$build-itk.configure.log"
    echo "check-itk-tree: configuring ITK alone failed (log: $build-itk.configure.log)" >&2
    exit 1
  }
# ITKModuleExternal passes on ITK's required flags only; the tree's warning flags are given too.
warnings=$(python3 -c 'import json, shlex, sys
entry = next(e for e in json.load(open(sys.argv[1])) if "UnionOfSpheres" in e["file"])
print(" ".join(w for w in shlex.split(entry["command"]) if w.startswith("-W")))' "$build/compile_commands.json")
cmake -S "$module" -B "$build-external" -DITK_DIR="$build-itk" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$warnings" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$build-external.configure.log" 2>&1 ||
  {
    tail -40 "$build-external.configure.log"
    echo "check-itk-tree: configuring the module against ITK failed (log: $build-external.configure.log)" >&2
    exit 1
  }
echo "== ITKModuleExternal: the module's translation units, syntax-only with ITK's flags"
compile_units "$build-external" "$build-external" "$module"

echo "== remote module: ITK fetches it by UnionOfSpheres.remote.cmake (this clone, at HEAD), in $build-remote"
sed -e "s|GIT_REPOSITORY .*|GIT_REPOSITORY $module|" -e "s|GIT_TAG .*|GIT_TAG $(git -C "$module" rev-parse HEAD)|" \
  "$module/UnionOfSpheres.remote.cmake" >"$remote"
rm -rf "$build-remote"
cmake -S "$itk" -B "$build-remote" -DCMAKE_BUILD_TYPE=Release -DITK_BUILD_DEFAULT_MODULES=OFF \
  -DModule_UnionOfSpheres=ON -DBUILD_TESTING=ON -DITK_WRAP_PYTHON=OFF >"$build-remote.configure.log" 2>&1 ||
  {
    tail -40 "$build-remote.configure.log"
    echo "check-itk-tree: configuring ITK with the fetched module failed (log: $build-remote.configure.log)" >&2
    exit 1
  }
if [ ! -f "$build-remote/Modules/Remote/UnionOfSpheres/test/CMakeFiles/UnionOfSpheresGTestDriver.dir/flags.make" ]; then
  echo "check-itk-tree: ITK fetched the module but configured no test driver for it" >&2
  exit 1
fi
echo "fetched $(git -C "$link" log --oneline -1) and configured it with its tests"
