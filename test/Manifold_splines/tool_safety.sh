#!/usr/bin/env bash
# The command-line tool's promises about files, arguments and exit codes, one case per ctest entry:
#   tool_safety.sh TOOL WORKDIR CASE
# Every case runs in its own fresh WORKDIR/CASE folder, on inputs generated here (no data files).
set -u
tool="$1"
work="$2/$3"
case_name="$3"
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

fail() { echo "FAILED [$case_name]: $*" >&2; exit 1; }

# run EXPECTED_RC ARGS...: runs the tool, keeps stdout/stderr in out.txt/err.txt, checks the exit code
run() {
  local expected="$1"; shift
  "$tool" "$@" >out.txt 2>err.txt
  local rc=$?
  if [ "$rc" != "$expected" ]; then
    cat err.txt >&2
    fail "'$*' exited $rc, expected $expected"
  fi
}
stderr_has() { grep -q -- "$1" err.txt || { cat err.txt >&2; fail "stderr lacks '$1'"; }; }

# torus N M [extra]: an N x M torus of revolution (R = 2, r = 0.8) as ASCII OFF on stdout;
# extra = "unreferenced" appends a vertex no face uses, "hole" drops the last face
torus() {
  awk -v n="$1" -v m="$2" -v extra="${3:-}" 'BEGIN {
    pi = atan2(0, -1); nv = n * m; nf = 2 * n * m
    if (extra == "unreferenced") nv++
    if (extra == "hole") nf--
    print "OFF"; print nv, nf, 0
    for (j = 0; j < m; j++) for (i = 0; i < n; i++) {
      u = 2 * pi * i / n; w = 2 * pi * j / m
      printf "%.17g %.17g %.17g\n", (2 + 0.8 * cos(w)) * cos(u), (2 + 0.8 * cos(w)) * sin(u), 0.8 * sin(w)
    }
    if (extra == "unreferenced") print "5 5 5"
    k = 0
    for (j = 0; j < m; j++) for (i = 0; i < n; i++) {
      a = j * n + i; b = j * n + (i + 1) % n; c = ((j + 1) % m) * n + (i + 1) % n; d = ((j + 1) % m) * n + i
      if (k++ < nf) print 3, a, b, c
      if (k++ < nf) print 3, a, c, d
    }
  }'
}

# torus_stl N M: the torus of `torus N M` as ASCII STL, with the first corner of the first triangle moved
# by 1e-9 so that it does not weld with its neighbours (a boundary loop of four edges)
torus_stl() {
  torus "$1" "$2" | awk 'NR == 2 { nv = $1 } NR > 2 && NR <= nv + 2 { x[NR - 3] = $1; y[NR - 3] = $2; z[NR - 3] = $3 }
    NR > nv + 2 { t++; print "facet normal 0 0 0"; print "outer loop"
      for (k = 2; k <= 4; k++) { v = $k; printf "vertex %.17g %.17g %.17g\n", x[v] + (t == 1 && k == 2 ? 1e-9 : 0), y[v], z[v] }
      print "endloop"; print "endfacet" }
    BEGIN { print "solid torus" } END { print "endsolid torus" }'
}

# a planar disk (a triangulated square grid) as ASCII OFF
disk() {
  awk -v n="$1" 'BEGIN {
    print "OFF"; print (n + 1) * (n + 1), 2 * n * n, 0
    for (j = 0; j <= n; j++) for (i = 0; i <= n; i++) printf "%g %g 0\n", i / n, j / n
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
      a = j * (n + 1) + i; print 3, a, a + 1, a + n + 2; print 3, a, a + n + 2, a + n + 1
    }
  }'
}

only_entries() { # only_entries DIR NAME...: DIR holds exactly these entries (hidden ones included)
  local dir="$1"; shift
  local have want
  have=$(cd "$dir" && ls -A | sort | tr '\n' ' ')
  want=""
  [ $# = 0 ] || want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
  [ "$have" = "$want" ] || fail "$dir holds [$have], expected [$want]"
}
no_staging() { # no staging folder or temporary file of the tool anywhere below the work folder
  local left
  left=$(find . -name '*manifold_splines-tmp-*' -o -name '.*.tmp-*' | head -5)
  [ -z "$left" ] || fail "temporary outputs left: $left"
}
demo_outputs=".manifold_splines_output knots.ply tessellation.ply"
quick_demo=(planar-demo --resolution 2 --density 2)

case "$case_name" in
existing_foreign_folder) # a folder with the user's files is refused, and left as it was
  mkdir D; echo mine > D/user.txt
  run 1 "${quick_demo[@]}" --output D
  stderr_has "did not write"
  only_entries D user.txt
  [ "$(cat D/user.txt)" = mine ] || fail "user.txt changed"
  no_staging ;;
overwrite_keeps_other_files) # --overwrite writes the outputs into it and keeps the rest
  mkdir D; echo mine > D/user.txt
  run 0 "${quick_demo[@]}" --output D --overwrite
  only_entries D user.txt $demo_outputs
  [ "$(cat D/user.txt)" = mine ] || fail "user.txt changed"
  # a second run into it replaces its own files and still keeps the user's
  run 0 "${quick_demo[@]}" --output D --overwrite --degree 2
  only_entries D user.txt $demo_outputs
  no_staging ;;
previous_output_replaced) # a previous output is recognized by its manifest and replaced
  run 0 "${quick_demo[@]}" --output D --json D/report.json
  only_entries D report.json $demo_outputs
  run 0 "${quick_demo[@]}" --output D
  only_entries D $demo_outputs
  # a file added by the user makes it foreign again
  echo mine > D/notes.txt
  run 1 "${quick_demo[@]}" --output D
  only_entries D notes.txt $demo_outputs
  no_staging ;;
output_holds_input) # the input's own folder (or ".", or an ancestor) is never an output folder
  mkdir D; torus 16 8 > D/torus.off; cp D/torus.off ref.off
  run 1 fit D/torus.off --output D
  stderr_has "holds the input"
  run 1 fit D/torus.off --output D --overwrite
  run 1 fit D/torus.off --output .
  (cd D && "$tool" fit torus.off --output . --overwrite >/dev/null 2>&1) && fail "--output . over the input's folder ran"
  run 1 fit D/torus.off --output D/../D/
  cmp -s D/torus.off ref.off || fail "the input changed"
  only_entries D torus.off
  no_staging ;;
output_dot) # --output . in a folder with other files: refused, nothing touched
  mkdir D; echo mine > D/user.txt
  (cd D && "$tool" "${quick_demo[@]}" --output . >/dev/null 2>&1)
  [ $? = 1 ] || fail "--output . in a non-empty folder did not exit 1"
  only_entries D user.txt
  # an empty current folder is fine: the outputs go into it
  mkdir E
  (cd E && "$tool" "${quick_demo[@]}" --output . >/dev/null 2>&1) || fail "--output . in an empty folder failed"
  only_entries E $demo_outputs
  no_staging ;;
trailing_slash) # DIR/ is DIR, created, then recognized as the previous output
  run 0 "${quick_demo[@]}" --output D/
  only_entries D $demo_outputs
  run 0 "${quick_demo[@]}" --output D//
  run 0 "${quick_demo[@]}" --output ./D/./
  only_entries D $demo_outputs
  only_entries . D out.txt err.txt
  no_staging ;;
symlinked_output) # a symbolic link is followed before the checks
  mkdir D; echo mine > D/user.txt; ln -s D L
  run 1 "${quick_demo[@]}" --output L
  only_entries D user.txt
  no_staging ;;
json_is_input) # --json naming the input (directly or through another path) is refused before any work
  torus 16 8 > torus.off; cp torus.off ref.off
  run 1 fit torus.off --json torus.off
  stderr_has "input"
  run 1 fit torus.off --json ./x/../torus.off
  ln torus.off hard.off
  run 1 fit torus.off --json hard.off
  cmp -s torus.off ref.off || fail "the input changed"
  no_staging ;;
json_unwritable) # an unwritable --json is refused before any work, and no output folder appears
  echo x > F
  run 1 "${quick_demo[@]}" --output D --json F/report.json
  [ ! -e D ] || fail "the output folder was written although --json cannot be"
  run 1 "${quick_demo[@]}" --output D --json /proc/manifold_splines_report.json
  [ ! -e D ] || fail "the output folder was written although --json cannot be"
  no_staging ;;
json_is_folder) # --json naming a folder: refused, no stray file next to it
  mkdir J
  run 1 "${quick_demo[@]}" --json J
  stderr_has "is a folder"
  only_entries J
  only_entries . J out.txt err.txt
  no_staging ;;
stale_staging_removed) # staging left by killed runs (their process is gone) is removed by the next run
  true & dead=$!; wait $dead
  mkdir -p ".D.manifold_splines-tmp-$dead-0badf00d" ".D.tmp-12345"
  touch ".D.manifold_splines-tmp-$dead-0badf00d/surface.ply"
  mkdir .D.tmp-keep   # not the tool's: kept
  run 0 "${quick_demo[@]}" --output D
  [ ! -e ".D.manifold_splines-tmp-$dead-0badf00d" ] || fail "stale staging folder kept"
  [ ! -e ".D.tmp-12345" ] || fail "stale staging folder of an earlier version kept"
  [ -d .D.tmp-keep ] || fail "a folder that is not the tool's was removed"
  rmdir .D.tmp-keep
  no_staging ;;
interrupted) # SIGINT and SIGTERM: exit 128 + signal, nothing left behind
  torus 400 150 > torus.off
  set -m # job control: background jobs get SIGINT delivered, not ignored
  for sig in INT TERM; do
    "$tool" fit torus.off --output D --json r.json >/dev/null 2>&1 &
    pid=$!
    sleep 1
    kill -s $sig $pid
    wait $pid
    rc=$?
    [ $rc -ge 128 ] || fail "SIGTERM/INT: exit $rc"
    [ ! -e D ] && [ ! -e r.json ] || fail "outputs written by an interrupted run"
    no_staging
  done ;;
interrupted_while_writing) # a signal while files are staged: staging removed, nothing committed
  set -m
  caught=0
  for attempt in 1 2 3 4 5 6 7 8; do
    rm -rf D
    "$tool" planar-demo --resolution 40 --density 16 --output D >/dev/null 2>&1 &
    pid=$!
    seen=0
    while kill -0 $pid 2>/dev/null; do
      if ls -A . | grep -q "manifold_splines-tmp-$pid-"; then kill -TERM $pid; seen=1; break; fi
      sleep 0.005
    done
    wait $pid
    rc=$?
    no_staging
    if [ $rc = 0 ]; then # the commit won the race: the outputs are complete
      only_entries D $demo_outputs
    elif [ $seen = 1 ] && [ $rc = 143 ]; then
      [ ! -e D ] || fail "outputs committed by an interrupted run"
      caught=1
      break
    else
      fail "exit $rc"
    fi
  done
  [ $caught = 1 ] || fail "the writing phase was never interrupted in 8 runs: the test could not check anything" ;;
concurrent_writers) # two runs into one folder: it ends up holding one run's files, never a mix
  run 0 "${quick_demo[@]}" --seed 1 --output R1
  run 0 "${quick_demo[@]}" --seed 2 --output R2
  cmp -s R1/tessellation.ply R2/tessellation.ply && fail "the seeds give the same output: the test cannot tell"
  for k in 1 2 3; do
    "$tool" "${quick_demo[@]}" --seed 1 --output D >/dev/null 2>&1 &
    a=$!
    "$tool" "${quick_demo[@]}" --seed 2 --output D >/dev/null 2>&1 &
    b=$!
    wait $a; wait $b
    if cmp -s D/tessellation.ply R1/tessellation.ply; then ref=R1; else ref=R2; fi
    for f in tessellation.ply knots.ply; do cmp -s D/$f $ref/$f || fail "round $k: D/$f is not from the run of $ref"; done
  done
  no_staging ;;
numeric_options) # sign, range, finiteness and trailing text of numeric options
  torus 16 8 > torus.off
  for bad in "--max-control-points -1" "--domain-faces -1" "--tikhonov -1" "--tikhonov nan" "--tolerance inf" \
             "--tolerance 1x" "--fairness -0.5" "--degree 3.5" "--seed -2" "--density 0"; do
    # shellcheck disable=SC2086
    run 1 fit torus.off $bad --output D
    [ ! -e D ] || fail "$bad: outputs written"
  done
  run 1 planar-demo --resolution 401
  run 1 one-form torus.off --coefficients nan 1
  no_staging ;;
field_trailing_text) # a field line with trailing text is an error naming the line
  torus 16 8 > torus.off
  awk 'BEGIN { for (i = 0; i < 128; i++) print (i == 7 ? "1,x" : i / 128) }' > field.txt
  run 1 fit torus.off --field field.txt --output D
  stderr_has "line 8"
  [ ! -e D ] || fail "outputs written" ;;
folder_as_input) # a folder is named as such, not as an empty file
  mkdir M
  run 1 fit M
  stderr_has "is a folder" ;;
unreferenced_vertex) # dropped with a warning on stderr: the fit is the one without it
  torus 24 12 > clean.off
  torus 24 12 unreferenced > extra.off
  run 0 fit clean.off --domain-faces 300 --json clean.json
  run 0 fit extra.off --domain-faces 300 --json extra.json
  stderr_has "no face uses"
  a=$(grep '"rms_error"' clean.json); b=$(grep '"rms_error"' extra.json)
  [ "$a" = "$b" ] || fail "the unreferenced vertex changed the fit: $a vs $b"
  grep -q "no face uses" extra.json || fail "the JSON report lacks the warning" ;;
valid_open_torus) # a torus with a hole is valid input: a result (0), or "cannot handle yet" (2), never 3
  torus 40 20 hole > hole.off
  torus_stl 40 20 > unwelded.stl
  for f in hole.off unwelded.stl; do
    rm -rf D
    "$tool" fit "$f" --output D >out.txt 2>err.txt
    rc=$?
    case $rc in
      0) [ -f D/surface.ply ] || fail "$f: exit 0 without outputs" ;;
      2) grep -q "cannot handle this input yet\|NOT met" err.txt out.txt || fail "$f: exit 2 without a reason"
         if grep -q "cannot handle" err.txt; then [ ! -e D ] || fail "$f: outputs written by a run that could not"; fi ;;
      *) cat err.txt >&2; fail "$f: exit $rc" ;;
    esac
  done
  ;;
one_form_disk) # one-form on a disk writes its output folder: the planar chart
  disk 6 > disk.off
  run 0 one-form disk.off --output D
  only_entries D .manifold_splines_output one_form.ply zeros.ply ;;
*) fail "unknown case" ;;
esac
echo "PASSED [$case_name]"
