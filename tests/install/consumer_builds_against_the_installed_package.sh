#!/usr/bin/env bash
# Issue 22: `cmake --install` of this build into a fresh prefix, then the outside project
# examples/library-consumer configured with only CMAKE_PREFIX_PATH pointing there (find_package),
# built, and run on the Caradonna-Tung hover case: it must trim to the collective the rotorcouple
# program gives (7.2710 deg at CT 0.0045900) and turn a bad case into the loader's message and
# exit status 2.
#   consumer_builds_against_the_installed_package.sh BUILD_DIR SOURCE_DIR CXX_COMPILER [PYTHON]
set -euo pipefail
build=$1 source=$2 cxx=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/rotorcouple-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/examples/library-consumer" -B "$work/consumer" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
out=$("$work/consumer/trim_case" "$source/examples/caradonna-tung/hover-8deg.json")
echo "$out"
grep -q "^main: collective 7.2710 deg, cyclic cos 0.0000 deg, cyclic sin 0.0000 deg, CT 0.0045900$" <<< "$out"
grep -q "^trim converged$" <<< "$out"
echo '{"name": 1}' > "$work/bad.json"
set +e
err=$("$work/consumer/trim_case" "$work/bad.json" 2>&1)
status=$?
set -e
echo "$err"
[[ $status -eq 2 ]]
grep -q "/name: got 1; expected a non-empty string" <<< "$err"
# The installed Python module, when the build has one (PYTHON = its interpreter): imported from
# the prefix alone, outside the source and build trees, it trims the same case to the same
# collective.
if [[ -n "${4:-}" ]]; then
  site=$(echo "$work"/prefix/lib/python3*/site-packages)
  (cd "$work" && PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 "$4" -c "
import rotorcouple as rc
assert rc.__file__.startswith('$site'), rc.__file__
r = rc.trim(rc.load_case('$source/examples/caradonna-tung/hover-8deg.json'))
print('python: collective %.4f deg' % r['rotors'][0]['controls_deg']['collective'])
assert abs(r['rotors'][0]['controls_deg']['collective'] - 7.2710) < 5e-5
")
fi
# The installed program runs too.
"$work/prefix/bin/rotorcouple" check "$source/examples/caradonna-tung/hover-8deg.json" > /dev/null
echo "installed package: OK"
