#!/usr/bin/env bash
# scripts/build fails when the build fails, also when an old binary is still in place (it used to
# exit 0 if build/release/apps/mambosim/mambosim existed), and shows the compiler's error.
#   tests/build_script.sh SOURCE_DIR WORK_DIR
# Runs a copy of scripts/build (and scripts/cmake-build) in WORK_DIR with stub dependency scripts
# and a stub cmake on PATH whose --build fails, so nothing is configured or compiled.
set -u
SRC=$1 WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK/scripts" "$WORK/bin" "$WORK/build/release/apps/mambosim"
cp "$SRC/scripts/build" "$SRC/scripts/cmake-build" "$WORK/scripts/"
for s in setup-deps build-sundials build-nlopt; do printf '#!/bin/sh\nexit 0\n' >"$WORK/scripts/$s"; done
printf '#!/bin/sh\necho old\n' >"$WORK/build/release/apps/mambosim/mambosim"
chmod +x "$WORK"/scripts/* "$WORK/build/release/apps/mambosim/mambosim"
cat >"$WORK/bin/cmake" <<'STUB'
#!/bin/sh
[ "$1" = "--build" ] || exit 0
echo "[ 50%] Building CXX object tests/CMakeFiles/test_x.dir/test_x.cpp.o"
echo "test_x.cpp:1:1: error: a test that does not compile"
[ "${STUB_BUILD_FAILS:-1}" = 1 ] && exit 2
exit 0
STUB
chmod +x "$WORK/bin/cmake"
failures=0
out=$(cd "$WORK" && PATH="$WORK/bin:$PATH" ./scripts/build 2>&1)
rc=$?
[ "$rc" -ne 0 ] || { echo "FAIL: scripts/build exited 0 although the build failed:"$'\n'"$out" >&2; failures=$((failures + 1)); }
grep -q "error: a test that does not compile" <<<"$out" || { echo "FAIL: the compiler's error is not shown:"$'\n'"$out" >&2; failures=$((failures + 1)); }
grep -q "Building CXX" <<<"$out" && { echo "FAIL: progress lines are shown:"$'\n'"$out" >&2; failures=$((failures + 1)); }
out=$(cd "$WORK" && STUB_BUILD_FAILS=0 PATH="$WORK/bin:$PATH" ./scripts/build 2>&1)
rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL: scripts/build exited $rc after a build that succeeded:"$'\n'"$out" >&2; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && rm -rf "$WORK" && echo "build_script: all passed"
exit $((failures > 0))
