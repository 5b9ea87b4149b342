#!/bin/sh
# test_output_safety.sh: what alphasim writes (doc/security.md, "Output safety"): a diagram's
# <logging file> stays inside its directory tree and every file written is announced; no output
# is ever an input (by inode); symlinks are written through, devices, FIFOs and '-' in place;
# SIGINT and SIGTERM leave no temporaries; a file or standard output that cannot be written is
# exit 2, and --plots without gnuplot fails before anything is run.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
mkdir "$tmp/t" && TMPDIR=$tmp/t && export TMPDIR # gnuplot's and diagnose's directories
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
# leftovers: temporaries beside outputs, .part series, directories in TMPDIR
leftovers() { find "$tmp" \( -name '*.tmp.*' -o -name '*.part-*' \) -print; ls -A "$TMPDIR"; }
# run CMD... with stdout in $tmp/out, stderr in $tmp/err; the status in $st
r() { "$@" >"$tmp/out" 2>"$tmp/err"; st=$?; }
veh=$top_srcdir/tests/proc/toy_vehicle.xml
camry=$top_srcdir/diagrams/vehicles/camry_2018.xml
data=$top_srcdir/data
pts=$data/engines/measured/2018_Toyota_2.5L_A25A-FKS.csv

# a small diagram; LOG (line 3) is its <logging file>
mkdir -p "$tmp/d/out" "$tmp/outside"
diagram() { # diagram FILE LOG
  cat >"$1" <<XML
<diagram name="m" format="1">
  <solver step="0.5" stop="2"/>
  <logging file="$2"/>
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="i" type="integrator"/>
  <wire from="c" to="i"/>
  <log signal="i" as="x"/>
</diagram>
XML
}
m=$tmp/d/m.xml
diagram "$m" m.csv

# ---- 1. a diagram writes only inside its own directory tree; -o is free --------------------
for log in "$tmp/outside/abs.csv" ../outside/up.csv out/../../outside/up2.csv; do
  diagram "$tmp/d/bad.xml" "$log"
  for cmd in run check; do
    r "$ALPHASIM" $cmd "$tmp/d/bad.xml"
    if [ $st -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
       grep -q "^$tmp/d/bad.xml:3: <logging file=.*a diagram may only write below its own directory" "$tmp/err"; then
      ok "$cmd refuses <logging file=\"$log\">"
    else
      fail "$cmd <logging file=\"$log\">: exit $st: $(cat "$tmp/err")"
    fi
  done
done
[ -z "$(ls -A "$tmp/outside")" ] && ok "nothing written outside" || fail "written outside: $(ls "$tmp/outside")"
# through a symlink out of the tree: refused when the log is written
ln -s "$tmp/outside" "$tmp/d/esc"
diagram "$tmp/d/esc.xml" esc/x.csv
r "$ALPHASIM" run "$tmp/d/esc.xml"
[ $st -eq 2 ] && grep -q "^$tmp/d/esc.xml:3: <logging file>: .*outside the diagram's directory" "$tmp/err" &&
  [ ! -e "$tmp/outside/x.csv" ] && ok "a symlinked directory out of the tree is refused" ||
  fail "symlinked directory: exit $st: $(cat "$tmp/err")"
echo keep >"$tmp/outside/victim.csv"
ln -s ../outside/victim.csv "$tmp/d/victim.csv"
diagram "$tmp/d/victim.xml" victim.csv
r "$ALPHASIM" run "$tmp/d/victim.xml"
[ $st -eq 2 ] && [ "$(cat "$tmp/outside/victim.csv")" = keep ] && ok "a symlinked file out of the tree is refused" ||
  fail "symlinked file: exit $st, victim '$(head -c 40 "$tmp/outside/victim.csv")': $(cat "$tmp/err")"
# inside: a subdirectory, a symlink that stays inside; every file written is announced on stderr
ln -s out "$tmp/d/inner"
diagram "$tmp/d/sub.xml" out/x.csv
diagram "$tmp/d/in.xml" inner/y.csv
r "$ALPHASIM" run "$tmp/d/sub.xml"
[ $st -eq 0 ] && [ -s "$tmp/d/out/x.csv" ] && grep -qx "wrote $tmp/d/out/x.csv" "$tmp/err" &&
  ! grep -q '^wrote' "$tmp/out" && ok "a subdirectory; 'wrote FILE' on stderr" || fail "subdirectory: exit $st: $(cat "$tmp/err")"
r "$ALPHASIM" run -q "$tmp/d/in.xml"
[ $st -eq 0 ] && [ -s "$tmp/d/out/y.csv" ] && [ ! -s "$tmp/err" ] && ok "a symlink inside the tree; -q prints nothing" ||
  fail "symlink inside: exit $st: $(cat "$tmp/err")"
r "$ALPHASIM" run "$m" -o "$tmp/outside/free.csv"
[ $st -eq 0 ] && [ -s "$tmp/outside/free.csv" ] && ok "-o names any file" || fail "-o: exit $st: $(cat "$tmp/err")"
r "$ALPHASIM" dot "$m" -o "$tmp/m.svg"
[ $st -eq 0 ] && grep -qx "wrote $tmp/m.svg" "$tmp/err" && ok "dot announces its picture" || fail "dot: $(cat "$tmp/err")"

# ---- 2. no output is an input (compared by device and inode) ----------------------------------
refused() { # refused WHAT FILE CMD...: exit 2, the refusal, FILE unchanged
  what=$1 file=$2
  shift 2
  cp "$file" "$tmp/before"
  r "$@"
  if [ $st -eq 2 ] && grep -q "an input of this command" "$tmp/err" && cmp -s "$file" "$tmp/before"; then
    ok "$what: $(head -c 120 "$tmp/err")"
  else
    fail "$what: exit $st, $(head -c 300 "$tmp/err")"
  fi
}
ln "$m" "$tmp/d/hard.xml"
ln -s m.xml "$tmp/d/soft.xml"
refused "run -o the diagram" "$m" "$ALPHASIM" run "$m" -o "$m"
refused "run -o a hard link of it" "$m" "$ALPHASIM" run "$m" -o "$tmp/d/hard.xml"
refused "run -o a symlink to it" "$m" "$ALPHASIM" run "$m" -o "$tmp/d/soft.xml"
refused "run -o another name of it" "$m" "$ALPHASIM" run "$m" -o "$tmp/d/out/../m.xml"
diagram "$tmp/d/self.xml" self.xml
refused "<logging file> naming the diagram" "$tmp/d/self.xml" "$ALPHASIM" run "$tmp/d/self.xml"
# a subsystem file and a data file the diagram reads
printf 'time[s],y[-]\n0,0\n10,1\n' >"$tmp/d/series.csv"
cat >"$tmp/d/sub_def.xml" <<'XML'
<diagram name="s" format="1">
  <inport name="u"/><outport name="y"/>
  <block name="g" type="gain"><param name="k" value="2"/></block>
  <wire from="u" to="g"/><wire from="g" to="y"/>
</diagram>
XML
cat >"$tmp/d/top.xml" <<'XML'
<diagram name="top" format="1">
  <solver step="0.5" stop="2"/>
  <block name="ts" type="timeseries"><param name="file" value="series.csv"/></block>
  <subsystem name="s" src="sub_def.xml"/>
  <wire from="ts" to="s.u"/>
  <log signal="s.y" as="y"/>
</diagram>
XML
r "$ALPHASIM" run -q "$tmp/d/top.xml" -o "$tmp/top.csv"
[ $st -eq 0 ] && ok "the diagram with a subsystem and a data file runs" || fail "top.xml: $(cat "$tmp/err")"
refused "run -o its subsystem file" "$tmp/d/sub_def.xml" "$ALPHASIM" run "$tmp/d/top.xml" -o "$tmp/d/sub_def.xml"
refused "run -o its data file" "$tmp/d/series.csv" "$ALPHASIM" run "$tmp/d/top.xml" -o "$tmp/d/series.csv"
cp "$m" "$tmp/d/m.dot"
refused "dot -o the diagram" "$tmp/d/m.dot" "$ALPHASIM" dot "$tmp/d/m.dot" -o "$tmp/d/m.dot"
cp "$pts" "$tmp/P.csv"
refused "map build -o the points" "$tmp/P.csv" "$ALPHASIM" map build "$tmp/P.csv" -o "$tmp/P.csv" \
  --displacement 2.487 --cylinders 4
cp "$tmp/top.csv" "$tmp/M.svg"
refused "map plot -o the map" "$tmp/M.svg" "$ALPHASIM" map plot "$tmp/M.svg" -o "$tmp/M.svg"
printf 'time[s],target[mph],speed[mph]\n0,0,0\n1,1,1\n2,2,2\n' >"$tmp/run.csv"
cp "$tmp/run.csv" "$tmp/R.svg"
refused "plot -o the result" "$tmp/R.svg" "$ALPHASIM" plot "$tmp/R.svg" -o "$tmp/R.svg"
mkdir "$tmp/s"
cp "$veh" "$tmp/s/hwfet.csv"
refused "test --series over the vehicle" "$tmp/s/hwfet.csv" "$ALPHASIM" test "$tmp/s/hwfet.csv" \
  --data "$data" --cycle hwfet --series "$tmp/s"

# ---- 3. symlinks written through, devices, FIFOs and '-' in place ------------------------------
mkdir "$tmp/w"
ln -s real.csv "$tmp/w/link.csv"
r "$ALPHASIM" run -q "$m" -o "$tmp/w/link.csv"
[ $st -eq 0 ] && [ -L "$tmp/w/link.csv" ] && head -1 "$tmp/w/real.csv" | grep -q '^time\[s\],x' &&
  ok "a dangling symlink: its target is made, the link stays" || fail "dangling link: $(ls -l "$tmp/w")"
r "$ALPHASIM" run -q "$m" -o "$tmp/w/link.csv" --stop 1
[ $st -eq 0 ] && [ -L "$tmp/w/link.csv" ] && [ "$(wc -l <"$tmp/w/real.csv")" -eq 4 ] &&
  ok "a symlink: written through, the link stays" || fail "symlink: $(ls -l "$tmp/w")"
for c in "dot $m" "map build $pts --displacement 2.487 --cylinders 4 -q"; do
  rm -f "$tmp/w/pic.dot" "$tmp/w/target"
  ln -s target "$tmp/w/pic.dot"
  r "$ALPHASIM" $c -o "$tmp/w/pic.dot"
  [ $st -eq 0 ] && [ -L "$tmp/w/pic.dot" ] && [ -s "$tmp/w/target" ] && ok "${c%% *}: through a symlink" ||
    fail "${c%% *} through a symlink: exit $st: $(cat "$tmp/err")"
done
chmod 640 "$tmp/w/real.csv"
"$ALPHASIM" run -q "$m" -o "$tmp/w/real.csv"
[ "$(stat -c %a "$tmp/w/real.csv")" = 640 ] && ok "a replaced file keeps its permissions" ||
  fail "permissions: $(stat -c %a "$tmp/w/real.csv")"
mkfifo "$tmp/w/fifo"
timeout 20 cat "$tmp/w/fifo" >"$tmp/w/fifo.out" & # bounded: a FIFO replaced by a file has no writer
reader=$!
r "$ALPHASIM" run -q "$m" -o "$tmp/w/fifo"
wait $reader
[ $st -eq 0 ] && [ -p "$tmp/w/fifo" ] && [ "$(wc -l <"$tmp/w/fifo.out")" -eq 6 ] &&
  ok "a FIFO is written in place" || fail "FIFO: exit $st, $(ls -l "$tmp/w/fifo")"
r "$ALPHASIM" run "$m" -o -
[ $st -eq 0 ] && head -1 "$tmp/out" | grep -qx 'time\[s\],x\[-\]' && [ "$(wc -l <"$tmp/out")" -eq 6 ] &&
  grep -q 'logged 5 rows' "$tmp/err" && ok "'-' is standard output; the summary goes to stderr" ||
  fail "-o -: exit $st, stdout $(head -c 200 "$tmp/out"), stderr $(cat "$tmp/err")"
if mknod "$tmp/w/null" c 1 3 2>/dev/null; then # a device node of our own (needs root)
  mknod "$tmp/w/null.svg" c 1 3
  r "$ALPHASIM" run -q "$m" -o "$tmp/w/null"
  r2=$st
  r "$ALPHASIM" dot "$m" -o "$tmp/w/null.svg"
  [ $r2 -eq 0 ] && [ $st -eq 0 ] && [ -c "$tmp/w/null" ] && [ -c "$tmp/w/null.svg" ] &&
    ok "a device is written in place, not replaced" || fail "device: $(ls -l "$tmp/w/null" "$tmp/w/null.svg")"
else
  echo "skip: mknod not permitted (device test)"
fi

# ---- 4. an interrupted run leaves nothing behind ---------------------------------------------
# wait (up to 10 s) for a file matching the glob $1 while process $2 runs
wait_for() {
  i=0
  while [ $i -lt 1000 ]; do
    for f in $1; do [ -e "$f" ] && return 0; done
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.01
    i=$((i + 1))
  done
  return 1
}
cat >"$tmp/long.xml" <<'XML'
<diagram name="long" format="1">
  <solver step="0.01" stop="9e5"/>  <!-- 9e7 steps: within the step budget, seconds long -->
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="i" type="integrator"/>
  <wire from="c" to="i"/>
  <log signal="i" as="x"/>
</diagram>
XML
# a background job of a script ignores SIGINT; env --default-signal (coreutils >= 8.31) undoes it
dflt=
env --default-signal=INT true 2>/dev/null && dflt="env --default-signal=INT"
mkdir "$tmp/i"
for sig in TERM INT; do
  if [ $sig = INT ] && [ -z "$dflt" ]; then echo "skip: SIGINT (no env --default-signal)"; continue; fi
  $dflt "$ALPHASIM" run -q "$tmp/long.xml" -o "$tmp/i/long.csv" --decimation 1000000 2>"$tmp/err" &
  pid=$!
  if wait_for "$tmp/i/long.csv.tmp.*" $pid; then
    kill -$sig $pid
    wait $pid
    st=$?
    [ $st -gt 128 ] && [ -z "$(ls -A "$tmp/i")" ] && ok "SIG$sig during a run: status $st, no temporary left" ||
      fail "SIG$sig during a run: status $st, left: $(ls -A "$tmp/i")"
  else
    wait $pid
    fail "SIG$sig: the run ended before it could be interrupted: $(cat "$tmp/err")"
  fi
done
# test --series: the runs' .part files
mkdir "$tmp/ser"
"$ALPHASIM" test "$camry" --data "$data" --cycle all --series "$tmp/ser" >/dev/null 2>"$tmp/err" &
pid=$!
if wait_for "$tmp/ser/*.part-*" $pid; then
  kill -TERM $pid
  wait $pid
  st=$?
  [ $st -gt 128 ] && [ -z "$(ls -A "$tmp/ser")" ] && ok "SIGTERM during test --series: no .part left" ||
    fail "SIGTERM during test --series: status $st, left: $(ls -A "$tmp/ser")"
else
  wait $pid
  fail "test --series ended before it could be interrupted: $(cat "$tmp/err")"
fi
# a picture: gnuplot's directory and gnuplot itself
cat >"$tmp/slow-gnuplot" <<SH
#!/bin/sh
echo \$\$ >"$tmp/gp.pid"
exec sleep 20
SH
chmod +x "$tmp/slow-gnuplot"
ALPHASIM_GNUPLOT="$tmp/slow-gnuplot" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/i/p.png" 2>"$tmp/err" &
pid=$!
if wait_for "$tmp/gp.pid" $pid; then
  sleep 0.1
  kill -TERM $pid
  wait $pid
  st=$?
  gone=1
  kill -0 "$(cat "$tmp/gp.pid")" 2>/dev/null && { gone=0; kill "$(cat "$tmp/gp.pid")"; }
  [ $st -gt 128 ] && [ -z "$(ls -A "$TMPDIR")" ] && [ -z "$(ls -A "$tmp/i")" ] && [ $gone -eq 1 ] &&
    ok "SIGTERM while gnuplot draws: its directory removed, gnuplot stopped" ||
    fail "SIGTERM while gnuplot draws: status $st, gnuplot gone $gone, left: $(ls -A "$TMPDIR" "$tmp/i")"
else
  wait $pid
  fail "plot ended before gnuplot started: $(cat "$tmp/err")"
fi

# ---- 5. a file or standard output that cannot be written: exit 2 ------------------------------
full() { # full WHAT CMD...: stdout is /dev/full
  what=$1
  shift
  "$@" >/dev/full 2>"$tmp/err"
  st=$?
  [ $st -eq 2 ] && grep -q 'cannot write the standard output: No space left on device' "$tmp/err" &&
    ok "$what >/dev/full: exit 2" || fail "$what >/dev/full: exit $st: $(cat "$tmp/err")"
}
full blocks "$ALPHASIM" blocks
full "blocks --markdown" "$ALPHASIM" blocks --markdown
full check "$ALPHASIM" check "$m"
full run "$ALPHASIM" run "$m" -o "$tmp/full-run.csv"
"$ALPHASIM" run -q "$m" -o "$tmp/full-run.csv" >/dev/full 2>"$tmp/err" && ok "run -q >/dev/full: nothing lost, exit 0" ||
  fail "run -q >/dev/full: $(cat "$tmp/err")"
"$ALPHASIM" blocks >&- 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && grep -q 'cannot write the standard output' "$tmp/err" && ok "blocks with stdout closed: exit 2" ||
  fail "blocks >&-: exit $st: $(cat "$tmp/err")"
"$ALPHASIM" run "$m" -o "$tmp/closed.csv" >&- 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && [ "$(wc -l <"$tmp/closed.csv")" -eq 6 ] && ok "run with stdout closed: exit 2, the log intact" ||
  fail "run >&-: exit $st: $(cat "$tmp/err")"
# a full disk: the output a symlink to /dev/full (written through, in place)
ln -s /dev/full "$tmp/w/full.csv"
ln -s /dev/full "$tmp/w/full.svg"
for c in "run -q $m" "dot $m" "map build $pts --displacement 2.487 --cylinders 4 -q"; do
  case $c in dot*) o=$tmp/w/full.svg ;; *) o=$tmp/w/full.csv ;; esac
  r "$ALPHASIM" $c -o "$o"
  [ $st -eq 2 ] && grep -q "cannot write: No space left on device" "$tmp/err" && [ -L "$o" ] &&
    ok "${c%% *} on a full disk: exit 2" || fail "${c%% *} on a full disk: exit $st: $(cat "$tmp/err")"
done
# a regular file beyond the file size limit (EFBIG): Graphviz's writer used to exit(1). The
# limit would also cut a sanitizer build's leak check short (its symbolizer), so that is off.
nolsan="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
(trap '' XFSZ; ulimit -f 4; exec env "$nolsan" "$ALPHASIM" dot "$camry" -o "$tmp/w/big.svg") >/dev/null 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && grep -q 'big.svg: cannot write: File too large' "$tmp/err" && [ ! -e "$tmp/w/big.svg" ] &&
  ! ls "$tmp/w" | grep -q '\.tmp\.' && ok "dot beyond the file size limit: exit 2, nothing left" ||
  fail "dot beyond the file size limit: exit $st: $(cat "$tmp/err"; ls "$tmp/w")"
(trap '' XFSZ; ulimit -f 4; exec env "$nolsan" "$ALPHASIM" run -q "$camry" -o "$tmp/w/big.csv" --stop 100) >/dev/null 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && grep -q 'big.csv: cannot write: File too large' "$tmp/err" && [ ! -e "$tmp/w/big.csv" ] &&
  ! ls "$tmp/w" | grep -q '\.tmp\.' && ok "run beyond the file size limit: exit 2, nothing left" ||
  fail "run beyond the file size limit: exit $st: $(cat "$tmp/err"; ls "$tmp/w")"
# --plots without gnuplot: refused before anything is run, printed or written
mkdir "$tmp/pl"
for how in "ALPHASIM_GNUPLOT=$tmp/no-gnuplot" "ALPHASIM_GNUPLOT=gnuplot PATH=$tmp/nothing"; do
  r env $how "$ALPHASIM" test "$veh" --data "$data" --cycle hwfet --plots "$tmp/pl"
  [ $st -eq 2 ] && grep -q 'cannot run gnuplot' "$tmp/err" && [ ! -s "$tmp/out" ] && [ -z "$(ls -A "$tmp/pl")" ] &&
    ok "test --plots, $how: exit 2 before running" ||
    fail "test --plots, $how: exit $st, stdout $(wc -c <"$tmp/out") bytes, files: $(ls "$tmp/pl"): $(cat "$tmp/err")"
done
r env ALPHASIM_GNUPLOT="$tmp/no-gnuplot" "$ALPHASIM" diagnose "$veh" "$tmp/no-such-test.csv" --data "$data" --plots "$tmp/pl"
[ $st -eq 2 ] && grep -q 'cannot run gnuplot' "$tmp/err" && ok "diagnose --plots without gnuplot: exit 2 first" ||
  fail "diagnose --plots without gnuplot: exit $st: $(cat "$tmp/err")"

left=$(leftovers)
[ -z "$left" ] && ok "no temporary files anywhere" || fail "left behind: $left"
[ $fails -eq 0 ] || { echo "$fails failed"; exit 1; }
echo "all passed"
