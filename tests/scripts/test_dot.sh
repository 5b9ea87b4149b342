#!/bin/sh
# test_dot.sh: `alphasim dot`: clusters, ports, colours, --flat, formats, loops, errors, atomicity.
# Run by `make check` (ALPHASIM and top_srcdir come from the environment). Exit 0 pass, 1 fail.

: "${ALPHASIM:?set ALPHASIM to the alphasim binary}"
: "${top_srcdir:?set top_srcdir}"
D="$top_srcdir/tests/scripts/dot"
T=$(mktemp -d "${TMPDIR:-/tmp}/test_dot.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
failed=0

fail() {
  echo "FAIL: $*"
  failed=1
}

# run NAME EXPECTED-STATUS ARGS...: run alphasim dot, stdout/stderr in $T/NAME.out/.err
run() {
  name=$1 want=$2
  shift 2
  "$ALPHASIM" dot "$@" >"$T/$name.out" 2>"$T/$name.err"
  st=$?
  if [ "$st" -ne "$want" ]; then
    fail "$name: exit status $st, expected $want: $(head -c 600 "$T/$name.err")"
    return 1
  fi
  return 0
}

has() { # has FILE TEXT WHAT
  grep -qF -- "$2" "$1" || fail "$3: '$2' not in $(basename "$1")"
}

# the DOT statement of node NAME (one line: agwrite writes each label on one line)
node_line() {
  grep -E "^[[:space:]]*\"?$2\"?[[:space:]]+\[label=" "$1"
}

LOOP='#d50000'   # algebraic-loop colour (bd_dot.c)

# ---- a diagram with a subsystem file and an inline subsystem, as DOT text -------------------
if run small 0 "$D/small.xml" -o "$T/small.dot"; then
  f="$T/small.dot"
  has "$f" "subgraph cluster_filter" "cluster of the subsystem file"
  has "$f" "subgraph cluster_scale" "cluster of the inline subsystem"
  has "$f" "lag.xml" "cluster label names the definition file"
  has "$f" "inline in" "inline subsystem label"
  has "$f" '"filter/err"' "node of a block in a subsystem"
  has "$f" '"scale/twice"' "node of a block in an inline subsystem"
  has "$f" "setpoint" "node of a top-level block"
  has "$f" ">u1<" "input port name"
  has "$f" ">reset<" "input port name of the integrator"
  has "$f" 'PORT="o0"' "output port cell"
  has "$f" '"filter/state":o0:e -> "filter/err":i1:w' "edge between named ports"
  has "$f" "label=3" "width of the vector wire"
  has "$f" "rankdir=LR" "left-to-right layout"
  node_line "$f" setpoint | grep -qF '#c8e6c9' || fail "source colour on 'setpoint'"
  node_line "$f" 'filter/err' | grep -qF '#bbdefb' || fail "math colour on 'filter/err'"
  node_line "$f" 'filter/state' | grep -qF '#fff59d' || fail "continuous colour on 'filter/state'"
  grep -qF "$LOOP" "$f" && fail "loop colour in a diagram without loops"
  [ -s "$T/small.out" ] && fail "output on stdout: $(head -c 200 "$T/small.out")"
  # the clusters nest: filter's blocks are inside its subgraph
  awk '/subgraph cluster_filter/{c=1} c && /"filter\/state"[ \t]*\[/{found=1} c && /^\t}/{c=0}
       END{exit !found}' "$f" || fail "'filter/state' is not inside cluster_filter"
fi

# ---- deterministic: the same text twice ------------------------------------------------------
if run small2 0 "$D/small.xml" -o "$T/small2.dot"; then
  cmp -s "$T/small.dot" "$T/small2.dot" || fail "two renders of small.xml to .dot differ"
fi

# ---- --flat: no clusters, full paths in the labels ------------------------------------------
if run flat 0 "$D/small.xml" --flat -o "$T/flat.gv"; then
  grep -q "cluster" "$T/flat.gv" && fail "--flat output has a cluster"
  has "$T/flat.gv" "<B>filter/err</B>" "--flat label with the full path"
fi

# ---- rendered formats: magic bytes ----------------------------------------------------------
magic() { # magic FILE N: first N bytes as hex
  od -An -tx1 -N"$2" "$1" | tr -d ' \n'
}
if run svg 0 "$D/small.xml" -o "$T/small.svg"; then
  head -c 5 "$T/small.svg" | grep -q '^<?xml' || fail "small.svg does not start with <?xml"
  grep -q "<svg" "$T/small.svg" || fail "small.svg has no <svg> element"
  has "$T/small.svg" "filter/err" "svg names the blocks"
  if run svg2 0 "$D/small.xml" -o "$T/small2.svg"; then
    cmp -s "$T/small.svg" "$T/small2.svg" || fail "two renders of small.xml to .svg differ"
  fi
fi
if run png 0 "$D/small.xml" -o "$T/small.png"; then
  [ "$(magic "$T/small.png" 8)" = 89504e470d0a1a0a ] || fail "small.png is not a PNG"
fi
if run pdf 0 "$D/small.xml" --flat -o "$T/small.PDF"; then
  [ "$(magic "$T/small.PDF" 5)" = 255044462d ] || fail "small.PDF is not a PDF"
fi
ls "$T" | grep -q '\.tmp\.' && fail "temporary files left behind: $(ls "$T" | grep '\.tmp\.')"

# ---- an algebraic loop: drawn, then the error, exit 2 ---------------------------------------
if run ring 2 "$D/ring.xml" -o "$T/ring.dot"; then
  e="$T/ring.err"
  has "$e" "ring.xml:4: algebraic loop through 2 blocks" "loop error message"
  has "$e" "a (" "loop message names block a"
  has "$e" "b (" "loop message names block b"
  [ "$(head -1 "$e")" = "wrote $T/ring.dot" ] || fail "the picture is not announced first: $(cat "$e")"
  [ "$(grep -vc '^wrote ' "$e")" -eq 1 ] || fail "loop error is not one line: $(cat "$e")"
  if [ -s "$T/ring.dot" ]; then
    node_line "$T/ring.dot" a | grep -qF "$LOOP" || fail "loop colour on block 'a'"
    node_line "$T/ring.dot" b | grep -qF "$LOOP" || fail "loop colour on block 'b'"
    node_line "$T/ring.dot" probe | grep -qF "$LOOP" && fail "loop colour on 'probe' (not in the loop)"
    has "$T/ring.dot" "algebraic loop: 2 blocks" "loop legend in the title"
  else
    fail "ring.dot not written for a diagram with an algebraic loop"
  fi
fi
run ringsvg 2 "$D/ring.xml" -o "$T/ring.svg" && { [ -s "$T/ring.svg" ] || fail "ring.svg not written"; }

# ---- unconnected inputs: drawn with red ports, exit 2 ---------------------------------------
if run open 2 "$D/open.xml" -o "$T/open.dot"; then
  has "$T/open.err" "open.xml:5: block 'add' (sum): input 'u2' is not connected" "open-input message"
  [ -s "$T/open.dot" ] || fail "open.dot not written"
  node_line "$T/open.dot" add | grep -qF 'BGCOLOR="#ffcdd2"' || fail "open port u2 of 'add' not marked"
  node_line "$T/open.dot" 'box/k' | grep -qF 'BGCOLOR="#ffcdd2"' ||
    fail "input of 'box/k' (behind an unconnected subsystem inport) not marked"
  node_line "$T/open.dot" one | grep -qF '#ffcdd2' && fail "'one' has no inputs but is marked"
fi

# ---- diagrams that do not load: the error, exit 2, nothing written (an old file survives) ---
mkdir "$T/bad"
echo "old picture" >"$T/bad/keep.svg"
if run malformed 2 "$D/malformed.xml" -o "$T/bad/keep.svg"; then
  has "$T/malformed.err" "malformed.xml:5: malformed XML" "malformed XML message"
fi
[ "$(cat "$T/bad/keep.svg")" = "old picture" ] || fail "malformed XML replaced the old picture"
cat >"$T/bad/unknown.xml" <<'EOF'
<diagram name="unknown" format="1">
  <block name="one" type="constant"><param name="value" value="1"/></block>
  <block name="two" type="no_such_type"/>
  <wire from="one" to="two"/>
</diagram>
EOF
if run unknown 2 "$T/bad/unknown.xml" -o "$T/bad/unknown.png"; then
  has "$T/unknown.err" "unknown.xml:3: unknown block type 'no_such_type'" "unknown type message"
fi
run nodir 2 "$D/small.xml" -o "$T/no/such/dir/x.svg" && has "$T/nodir.err" "x.svg" "unwritable output"
left=$(ls -A "$T/bad" | grep -v -e '^keep.svg$' -e '^unknown.xml$')
[ -z "$left" ] || fail "files left behind after errors: $left"

# ---- usage -----------------------------------------------------------------------------------
if run help 0 --help; then
  has "$T/help.out" "usage: alphasim dot MODEL.xml -o OUT" "help text"
  has "$T/help.out" "--flat" "help text mentions --flat"
fi
run noout 2 "$D/small.xml" && has "$T/noout.err" "missing -o" "missing -o message"
run badext 2 "$D/small.xml" -o "$T/x.jpg" && has "$T/badext.err" ".svg, .png" "unknown extension message"
run noext 2 "$D/small.xml" -o "$T/picture" && has "$T/noext.err" "must end in" "no extension message"
run nomodel 2 -o "$T/x.svg" && has "$T/nomodel.err" "missing MODEL.xml" "missing model message"
run badopt 2 --frobnicate "$D/small.xml" -o "$T/x.svg" && has "$T/badopt.err" "unknown option" "bad option"
run twomodels 2 "$D/small.xml" "$D/ring.xml" -o "$T/x.svg" && has "$T/twomodels.err" "unexpected" "two models"
ls "$T"/x.* >/dev/null 2>&1 && fail "usage errors wrote a file"
"$ALPHASIM" --help | grep -q "^  dot  *draw a diagram with Graphviz" || fail "dot missing from 'alphasim --help'"

# ---- a generated 100-block diagram (chains of gain/sum/integrator, 6 subsystems) -------------
g="$T/big.xml"
cp "$D/lag.xml" "$T/lag.xml"
{
  echo '<diagram name="big" format="1">'
  echo '  <block name="t" type="clock"/>'
  prev=t
  for s in 1 2 3 4 5 6; do
    echo "  <subsystem name=\"lag$s\" src=\"lag.xml\"/>"
    echo "  <wire from=\"$prev\" to=\"lag$s.u\"/>"
    prev="lag$s.y"
  done
  i=1
  while [ $i -le 27 ]; do
    echo "  <block name=\"g$i\" type=\"gain\"><param name=\"k\" value=\"$i\"/></block>"
    echo "  <block name=\"s$i\" type=\"sum\"/>"
    echo "  <block name=\"x$i\" type=\"integrator\"/>"
    echo "  <wire from=\"$prev\" to=\"g$i\"/>"
    echo "  <wire from=\"g$i\" to=\"s$i.u1\"/>"
    echo "  <wire from=\"lag$(( (i % 6) + 1 )).y\" to=\"s$i.u2\"/>"
    echo "  <wire from=\"s$i\" to=\"x$i.u\"/>"
    prev="x$i"
    i=$((i + 1))
  done
  echo '</diagram>'
} >"$g"
if run big 0 "$g" -o "$T/big.svg"; then
  n=$(grep -c 'class="node"' "$T/big.svg")
  [ "$n" -eq 100 ] || fail "big.svg has $n nodes, expected 100"
  c=$(grep -c 'class="cluster"' "$T/big.svg")
  [ "$c" -eq 6 ] || fail "big.svg has $c clusters, expected 6"
fi

[ "$failed" -eq 0 ] && echo "PASS: test_dot"
exit "$failed"
