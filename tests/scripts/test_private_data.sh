#!/bin/sh
# test_private_data.sh: a diagram pointing a data parameter (or a subsystem) at a file that is
# not its data gets exit 2 and a one-line message quoting at most BD_ERR_QUOTE (40) bytes of any
# piece of the file: never a whole line, never the secret at the end of one (doc/security.md).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

pad=0123456789abcdef0123456789abcdef0123456789abcdef
# private files: each line ends in a secret, after more than 40 bytes of text
printf 'root:x:0:0:%s:SECRET_TAIL_1\ndaemon:x:1:1:%s:SECRET_TAIL_2\n' "$pad" "$pad" >"$tmp/passwd"
printf 'time[s],v[m/s]\n0,1\n1,%s:SECRET_TAIL_3\n' "$pad" >"$tmp/cell.csv"
{ printf 'id'; for i in 1 2 3 4 5 6 7 8 9 10 11 12; do printf ',col%s_%s' "$i" "$pad"; done
  printf ',SECRET_TAIL_4\n1'; for i in 1 2 3 4 5 6 7 8 9 10 11 12 13; do printf ',1'; done
  printf '\n'; } >"$tmp/wide.csv"
printf 'time[s],v[0123456789abcdef0123456789abcdef:SECRET_TAIL_5]\n0,1\n1,2\n' >"$tmp/unit.csv"
printf '<config><key%s_SECRET_TAIL_6>v</key%s_SECRET_TAIL_7></config>\n' "$pad" "$pad" >"$tmp/x.xml"
printf '<settings%s_SECRET_TAIL_8/>\n' "$pad" >"$tmp/y.xml"

# $1 name, $2 the block (or subsystem) element; every message: exit 2, one line, no secret,
# no quoted run of the file's text longer than 40 bytes
check() {
  cat >"$tmp/d.xml" <<EOF
<diagram format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  $2
</diagram>
EOF
  "$ALPHASIM" check "$tmp/d.xml" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  msg=$(cat "$tmp/err")
  if [ $rc -ne 2 ]; then fail "$1: exit $rc, expected 2: $msg"; return; fi
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || { fail "$1: not one line: $msg"; return; }
  case "$msg" in *SECRET_TAIL*) fail "$1: the message prints a whole line: $msg"; return ;; esac
  # the longest run of the padding (hex digits) quoted: at most 40 bytes
  long=$(printf '%s\n' "$msg" | grep -o '[0-9a-f]*' | awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }')
  [ "$long" -le 40 ] || { fail "$1: quotes $long bytes of the file: $msg"; return; }
  ok "$1: $msg"
}

check "timeseries on /etc/passwd-like" '<block name="t" type="timeseries"><param name="file" value="passwd"/></block>'
check "lookup on /etc/passwd-like" '<block name="t" type="lookup"><param name="file" value="passwd"/></block>'
check "engine map on /etc/passwd-like" '<block name="e" type="engine"><param name="map" value="passwd"/><param name="J" value="0.2"/></block>'
check "bad cell" '<block name="t" type="timeseries"><param name="file" value="cell.csv"/></block>'
check "missing column in a wide file" '<block name="e" type="engine"><param name="map" value="wide.csv"/><param name="J" value="0.2"/></block>'
check "unknown unit" '<block name="t" type="timeseries"><param name="file" value="unit.csv"/></block>'
check "subsystem on an XML file" '<subsystem name="s" src="x.xml"/>'
check "subsystem on another root element" '<subsystem name="s" src="y.xml"/>'
check "subsystem on /etc/passwd-like" '<subsystem name="s" src="passwd"/>'

if [ $fails -eq 0 ]; then echo "PASS: private data: every message cut"; else echo "FAIL: $fails checks"; fi
[ $fails -eq 0 ]
