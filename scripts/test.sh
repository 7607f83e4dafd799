#!/usr/bin/env bash
# Builds the workspace and runs every test under colcon; exits non-zero if any test fails.
# Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
export CTEST_PARALLEL_LEVEL=2
/usr/bin/python3 -m colcon test --base-paths . --return-code-on-test-failure \
  --event-handlers console_direct+
result=$(/usr/bin/python3 -m colcon test-result --verbose --test-result-base build || true)
echo "$result"
summary=$(grep '^Summary:' <<<"$result" || true)
# "Summary: 66 tests, 0 errors, 0 failures, 0 skipped" -> the plain closing line CI reads.
if [[ "$summary" =~ ([0-9]+)\ tests,\ ([0-9]+)\ errors,\ ([0-9]+)\ failures,\ ([0-9]+)\ skipped ]]; then
  total=${BASH_REMATCH[1]}; errors=${BASH_REMATCH[2]}; failures=${BASH_REMATCH[3]}; skipped=${BASH_REMATCH[4]}
  if [ "$total" -eq 0 ]; then echo "test.sh: no tests ran" >&2; exit 1; fi
  echo "tests: $((total - errors - failures - skipped)) passed, $((errors + failures)) failed, $skipped skipped"
  [ $((errors + failures)) -eq 0 ]
else
  echo "test.sh: could not read the test summary" >&2
  exit 1
fi
