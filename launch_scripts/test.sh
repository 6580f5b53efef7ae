#!/usr/bin/env bash
# Runs every test of the workspace and ends with one line "N passed, N failed" summed over all runners:
#   pytest  - the ROS-free Python cores (src/*/*/test/test_*.py, tests/unit)      no ROS master
#   ctest   - the C++ cores' gtests (catkin_add_gtest registers them with CTest)  no ROS master
#   rostest - node-level integration tests (src/*/*/test/*.test, tests/integration/*.test), each with its own master
# Runs launch_scripts/setup.sh first (idempotent, seconds when nothing changed).
# Usage: launch_scripts/test.sh [--only pytest|ctest|rostest] [--skip-setup] [-k PYTEST_EXPR]
set -uo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ONLY=""; SKIP_SETUP=0; PYTEST_K=()
while [ $# -gt 0 ]; do
  case "$1" in
    --only) ONLY="$2"; shift 2 ;;
    --skip-setup) SKIP_SETUP=1; shift ;;
    -k) PYTEST_K=(-k "$2"); shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
if [ "$SKIP_SETUP" = 0 ]; then
  "$HF_ROOT/launch_scripts/setup.sh" || { echo "test.sh: setup failed"; echo "0 passed, 1 failed"; exit 1; }
fi
source "$HF_ROOT/launch_scripts/env.bash"
cd "$HF_ROOT"
RESULTS="$HF_ROOT/test_results"
rm -rf "$RESULTS"; mkdir -p "$RESULTS"/{pytest,ctest,rostest}
export ROS_TEST_RESULTS_DIR="$RESULTS/rostest"
export HF_TEST_OUTPUT="$RESULTS"
PASSED=0; FAILED=0; SUMMARY=()
add() { PASSED=$((PASSED + $2)); FAILED=$((FAILED + $3)); SUMMARY+=("$(printf '%-8s %4d passed, %d failed%s' "$1" "$2" "$3" "${4:-}")"); }
want() { [ -z "$ONLY" ] || [ "$ONLY" = "$1" ]; }

# junit_counts FILE... -> "passed failed" over all <testcase> elements (failure/error = failed; skipped ignored)
junit_counts() {
  python3 - "$@" <<'EOF'
import sys, xml.etree.ElementTree as ET
p = f = 0
for path in sys.argv[1:]:
    try:
        root = ET.parse(path).getroot()
    except Exception:
        f += 1          # unreadable result file = a crashed test
        continue
    for case in root.iter('testcase'):
        tags = {c.tag for c in case}
        if tags & {'failure', 'error'}:
            f += 1
        elif 'skipped' not in tags:
            p += 1
print(p, f)
EOF
}

# --- pytest ------------------------------------------------------------------------------------------
if want pytest; then
  echo "===== pytest ====="
  mapfile -t PYDIRS < <(ls -d src/*/*/test tests/unit 2>/dev/null | while read -r d; do
    ls "$d"/test_*.py >/dev/null 2>&1 && echo "$d"; done)
  # One pytest run per test folder: test modules import their siblings (e.g. synthetic.py) and several
  # packages have files of the same name, which one shared pytest session cannot import side by side.
  pp=0; pf=0
  for d in "${PYDIRS[@]}"; do
    name=$(echo "$d" | tr '/' '_')
    xml="$RESULTS/pytest/$name.xml"
    python3 -m pytest -q -p no:cacheprovider -o python_files="test_*.py" --rootdir="$d" --junitxml="$xml" "${PYTEST_K[@]}" "$d" \
      > "$RESULTS/pytest/$name.log" 2>&1
    rc=$?
    if [ $rc -eq 5 ]; then p=0; f=0                       # no test selected
    else
      read -r p f < <(junit_counts "$xml")
      [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1               # collection or internal error
    fi
    printf '  %-45s %4d passed, %d failed\n' "$d" "$p" "$f"
    [ $rc -ne 0 ] && [ $rc -ne 5 ] && grep -E "^(FAILED|ERROR)|Error" "$RESULTS/pytest/$name.log" | head -n 20 | sed 's/^/    | /'
    pp=$((pp + p)); pf=$((pf + f))
  done
  add pytest "$pp" "$pf"
fi

# --- ctest (gtest) -----------------------------------------------------------------------------------
if want ctest; then
  echo "===== ctest (gtest) ====="
  if ! catkin build --no-status --no-notify -j2 -p2 --catkin-make-args tests > "$RESULTS/ctest/build_tests.log" 2>&1; then
    tail -n 30 "$RESULTS/ctest/build_tests.log"
    add ctest 0 1 " (building the gtests failed: $RESULTS/ctest/build_tests.log)"
  else
    cp=0; cf=0
    for dir in build/*/; do
      [ -f "$dir/CTestTestfile.cmake" ] || continue
      pkg=$(basename "$dir")
      ctest --test-dir "$dir" -R '_gtest_' --output-on-failure --no-tests=ignore > "$RESULTS/ctest/$pkg.log" 2>&1
      rc=$?
      grep -E "tests passed|tests failed|No tests were found" "$RESULTS/ctest/$pkg.log" | sed "s/^/  $pkg: /"
      mapfile -t xmls < <(find "$dir/test_results" -name 'gtest-*.xml' 2>/dev/null)
      if [ ${#xmls[@]} -gt 0 ]; then read -r p f < <(junit_counts "${xmls[@]}"); else p=0; f=0; fi
      if [ $rc -ne 0 ]; then
        [ "$f" -eq 0 ] && f=1
        sed -n '/Failed\|FAILED\|Error/p' "$RESULTS/ctest/$pkg.log" | head -n 20
      fi
      cp=$((cp + p)); cf=$((cf + f))
    done
    add ctest "$cp" "$cf"
  fi
fi

# --- rostest -----------------------------------------------------------------------------------------
if want rostest; then
  echo "===== rostest ====="
  rp=0; rf=0
  mapfile -t TESTS < <(ls src/*/*/test/*.test tests/integration/*.test 2>/dev/null)
  for t in "${TESTS[@]}"; do
    name=$(basename "$(dirname "$(dirname "$t")")")_$(basename "$t" .test)
    log="$RESULTS/rostest/$name.log"
    start=$(date +%s)
    timeout -k 10 420 rostest "$t" > "$log" 2>&1
    rc=$?
    tests=$(sed -n 's/^ \* TESTS: \([0-9]*\).*/\1/p' "$log" | tail -n1)
    errs=$(sed -n 's/^ \* ERRORS: \([0-9]*\).*/\1/p' "$log" | tail -n1)
    fails=$(sed -n 's/^ \* FAILURES: \([0-9]*\).*/\1/p' "$log" | tail -n1)
    tests=${tests:-0}; errs=${errs:-0}; fails=${fails:-0}
    bad=$((errs + fails))
    if [ $rc -ne 0 ] && [ $bad -eq 0 ]; then bad=1; fi
    [ "$tests" -lt "$bad" ] && tests=$bad
    good=$((tests - bad))
    printf '  %-55s %3d passed, %d failed (%ds)%s\n' "$t" "$good" "$bad" "$(( $(date +%s) - start ))" \
      "$([ $rc -eq 124 ] && echo ' TIMEOUT')"
    [ $bad -gt 0 ] && tail -n 40 "$log" | sed 's/^/    | /'
    rp=$((rp + good)); rf=$((rf + bad))
  done
  add rostest "$rp" "$rf"
fi

echo "===== summary ====="
for line in "${SUMMARY[@]}"; do echo "  $line"; done
echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
