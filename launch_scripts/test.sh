#!/usr/bin/env bash
# Runs every test of the workspace and ends with one line "N passed, N failed" summed over all runners:
#   pytest  - the ROS-free Python cores (src/*/*/test/test_*.py, tests/unit)      no ROS master
#   ctest   - the C++ cores' gtests (catkin_add_gtest registers them with CTest)  no ROS master
#   lint    - catkin_lint over src/ (one check per package: no error, no warning)
#   py38    - the robot-side Python on Python 3.8 (ROS Noetic): vermin --target=3.8, then their unit tests under a
#             3.8 interpreter in the venv .venv38 (catkin_ws_config/requirements-py38*.txt); skipped, not failed,
#             where no 3.8 interpreter exists (HF_PY38, python3.8 on PATH, or pyenv's versions/3.8.*)
#   rostest - node-level integration tests (src/*/*/test/*.test), each with its own master
#   faults  - the CI subset of the system-level fault-injection suite (tests/faults/run.sh --subset ci: lidar
#             silent, perception killed and restarted, planner killed, corrupt bank; docs/reliability.md), one
#             master per case on a free localhost port; one test per case
# Runs launch_scripts/setup.sh first (idempotent, seconds when nothing changed).
# Usage: launch_scripts/test.sh [--only pytest|lint|py38|ctest|rostest|faults] [--skip-setup] [-k PYTEST_EXPR]
set -uo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ONLY=""; SKIP_SETUP=0; PYTEST_K=()
while [ $# -gt 0 ]; do
  case "$1" in
    --only) ONLY="$2"; shift 2 ;;
    --skip-setup) SKIP_SETUP=1; shift ;;
    -k) PYTEST_K=(-k "$2"); shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
if [ "$SKIP_SETUP" = 0 ]; then
  "$HF_ROOT/launch_scripts/setup.sh" || { echo "test.sh: setup failed"; echo "0 passed, 1 failed"; exit 1; }
fi
source "$HF_ROOT/launch_scripts/env.bash"
# every master and node of the tests on the loopback interface only (a ROS 1 master has no authentication)
export ROS_HOSTNAME=localhost
unset ROS_IP
cd "$HF_ROOT"
RESULTS="$HF_ROOT/test_results"
rm -rf "$RESULTS"; mkdir -p "$RESULTS"/{pytest,lint,py38,ctest,rostest,faults}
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

# --- lint (catkin_lint) -----------------------------------------------------------------------------
if want lint; then
  echo "===== lint (catkin_lint) ====="
  if ! command -v catkin_lint >/dev/null; then
    add lint 0 1 " (catkin_lint not installed: catkin_ws_config/requirements-full.txt, run setup.sh)"
  else
    log="$RESULTS/lint/catkin_lint.log"
    # -W1: errors and warnings (notices, e.g. unsorted lists, are not counted); without rosdep's database the
    # system keys are not resolved (tests/unit/test_package_manifests.py checks imports against the manifests).
    catkin_lint -W1 --offline --color never src > "$log" 2>&1
    rc=$?
    npkg=$(sed -n 's/^catkin_lint: checked \([0-9]*\) packages.*/\1/p' "$log")
    nbad=$(grep -E '^[a-z0-9_]+: .*(error|warning): ' "$log" | cut -d: -f1 | sort -u | wc -l)
    [ -z "$npkg" ] && { npkg=0; nbad=1; }
    [ $rc -ne 0 ] && [ "$nbad" -eq 0 ] && nbad=1
    grep -E '(error|warning): |checked' "$log" | sed 's/^/  /'
    add lint $((npkg - nbad > 0 ? npkg - nbad : 0)) "$nbad"
  fi
fi

# --- py38 (vermin + unit tests under Python 3.8) -----------------------------------------------------
if want py38; then
  echo "===== py38 (robot-side Python on Python 3.8) ====="
  mapfile -t PY38_PKGS < <(ls -d src/*/hf_common src/*/hf_perception src/*/hf_tracking src/*/hf_following)
  p8=0; f8=0; note=""
  # 1. no 3.9+ syntax or library call (static; the evaluation harness, hf_evaluation, runs on Debian 12 only)
  if command -v vermin >/dev/null; then
    vermin --no-tips --violations -t=3.8- --eval-annotations --feature union-types --no-make-paths-absolute \
      "${PY38_PKGS[@]}" > "$RESULTS/py38/vermin.log" 2>&1
    rc=$?
    if [ $rc -eq 0 ]; then
      p8=$((p8 + 1)); echo "  vermin --target=3.8: $(sed -n 's/^Analyzing \([0-9]*\) files.*/\1 files/p' "$RESULTS/py38/vermin.log"), no 3.9+ feature"
    else
      f8=$((f8 + 1)); echo "  vermin --target=3.8 FAILED:"; sed 's/^/    | /' "$RESULTS/py38/vermin.log" | head -n 40
    fi
  else
    f8=$((f8 + 1)); echo "  vermin not installed (catkin_ws_config/requirements-full.txt, run setup.sh)"
  fi
  # 2. the unit tests under a 3.8 interpreter
  PY38="${HF_PY38:-}"
  if [ -z "$PY38" ]; then   # pyenv's own 3.8 first (its shims on PATH only work for its selected versions)
    proot=$( (pyenv root 2>/dev/null) || echo "$HOME/.pyenv")
    PY38=$(ls -d "$proot"/versions/3.8.*/bin/python3.8 2>/dev/null | sort -V | tail -n1)
  fi
  [ -n "$PY38" ] || PY38=$(type -ap python3.8 | grep -v /shims/ | head -n1)
  if [ -z "$PY38" ] || ! "$PY38" -c 'import sys; assert sys.version_info[:2] == (3, 8)' 2>/dev/null; then
    echo "  no Python 3.8 interpreter found (HF_PY38, python3.8 on PATH, pyenv's versions/3.8.*): the 3.8 unit tests are SKIPPED"
    note=" (3.8 unit tests skipped: no interpreter)"
  else
    V38="$HF_ROOT/.venv38"
    CFG="$HF_ROOT/catkin_ws_config"
    h=$( ("$PY38" -V; cat "$CFG/constraints.txt" "$CFG"/requirements-py38*.txt) 2>&1 | sha256sum | cut -d' ' -f1)
    ok=1
    if [ "$(cat "$V38/.hf_requirements.sha256" 2>/dev/null)" != "$h" ]; then
      echo "  creating $V38 ($("$PY38" -V 2>&1), catkin_ws_config/requirements-py38*.txt)"
      rm -rf "$V38"
      # env -u PYTHONPATH: env.bash puts the 3.11 venv on it, and pip would take its packages as installed
      if env -u PYTHONPATH "$PY38" -m venv "$V38" > "$RESULTS/py38/venv.log" 2>&1 && \
         env -u PYTHONPATH PYTHONNOUSERSITE=1 "$V38/bin/pip" install -q --disable-pip-version-check -c "$CFG/constraints.txt" \
           -r "$CFG/requirements-py38.txt" -r "$CFG/requirements-py38-test.txt" >> "$RESULTS/py38/venv.log" 2>&1; then
        echo "$h" > "$V38/.hf_requirements.sha256"
      else
        ok=0; f8=$((f8 + 1)); echo "  creating the 3.8 venv FAILED:"; tail -n 15 "$RESULTS/py38/venv.log" | sed 's/^/    | /'
      fi
    fi
    if [ "$ok" = 1 ]; then
      # Only the packages' own sources: ROS's Python (rospy, messages) lives with compiled 3.11 modules in
      # /usr/lib/python3/dist-packages, so tests that need it skip under 3.8 and say so.
      srcpath=$(for d in "${PY38_PKGS[@]}"; do printf '%s:' "$HF_ROOT/$d/src"; done)
      for pkg in "${PY38_PKGS[@]}"; do
        d="$pkg/test"
        ls "$d"/test_*.py > /dev/null 2>&1 || continue
        name=$(echo "$d" | tr '/' '_')
        xml="$RESULTS/py38/$name.xml"
        env -u PYTHONPATH PYTHONPATH="${srcpath%:}" PYTHONNOUSERSITE=1 "$V38/bin/python" -m pytest -q -rs \
          -p no:cacheprovider -o python_files="test_*.py" --rootdir="$d" --junitxml="$xml" \
          "${PYTEST_K[@]}" "$d" > "$RESULTS/py38/$name.log" 2>&1
        rc=$?
        if [ $rc -eq 5 ]; then p=0; f=0
        else
          read -r p f < <(junit_counts "$xml")
          [ $rc -ne 0 ] && [ "$f" -eq 0 ] && f=1
        fi
        printf '  %-45s %4d passed, %d failed under %s (%s skipped)\n' "$d" "$p" "$f" "$("$V38/bin/python" -V 2>&1)" \
          "$(sed -n 's/.* \([0-9]*\) skipped.*/\1/p' "$RESULTS/py38/$name.log" | tail -n1 | grep . || echo 0)"
        grep '^SKIPPED' "$RESULTS/py38/$name.log" | sed 's/^/    /'
        [ $rc -ne 0 ] && [ $rc -ne 5 ] && grep -E "^(FAILED|ERROR)|Error" "$RESULTS/py38/$name.log" | head -n 20 | sed 's/^/    | /'
        p8=$((p8 + p)); f8=$((f8 + f))
      done
    fi
  fi
  add py38 "$p8" "$f8" "$note"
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
  mapfile -t TESTS < <(ls src/*/*/test/*.test 2>/dev/null)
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

# --- faults (tests/faults, CI subset) --------------------------------------------------------------
if want faults; then
  echo "===== faults (tests/faults/run.sh --subset ci) ====="
  start=$(date +%s)
  timeout -k 10 600 python3 tests/faults/faults.py --subset ci --json "$RESULTS/faults/faults.json" \
    > "$RESULTS/faults/faults.log" 2>&1
  rc=$?
  sed 's/^/  /' "$RESULTS/faults/faults.log" | grep -E '^\s+\||passed' | cut -c1-240
  line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$RESULTS/faults/faults.log" | tail -n1)
  if [ -n "$line" ]; then fp=${line%% passed*}; ff=${line#*passed, }; ff=${ff%% failed*}
  else fp=0; ff=1; fi
  [ $rc -ne 0 ] && [ "$ff" -eq 0 ] && ff=1
  add faults "$fp" "$ff" " ($(( $(date +%s) - start )) s$([ $rc -eq 124 ] && echo ', TIMEOUT'))"
fi

echo "===== summary ====="
for line in "${SUMMARY[@]}"; do echo "  $line"; done
echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
