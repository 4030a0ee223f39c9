#!/usr/bin/env bash
# tools/urdfgen: error messages on bad URDF, hostile input (deep nesting, long attributes, odd axes,
# an OUT.c that cannot be written), and generated C on good URDF (compiles with the firmware
# warnings, right tree, task_dim, EE poses, agreement with the paper's kinematics, specialised
# kinematics equal to the generic ones).
# Usage: tests/urdfgen/test_urdfgen.sh [URDFGEN]   (default: ${BUILD:-build}/rel/tools/urdfgen/urdfgen)
set -u
cd "$(dirname "$0")/../.." || exit 1
URDFGEN=${1:-${BUILD:-build}/rel/tools/urdfgen/urdfgen}
[ -x "$URDFGEN" ] || { echo "test_urdfgen: $URDFGEN not built (run: make $URDFGEN)"; exit 1; }
FW_CFLAGS=(-std=c11 -Wall -Wextra -Werror -Wdouble-promotion -Wconversion -Wshadow -Ifirmware/core -Ifirmware/robots)
T=tests/urdfgen
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# check_failure WHO OUT 'WORD'... -- COMMAND...: COMMAND exits 1 with no stdout and one stderr line
# starting with "urdfgen: WHO: " that contains every WORD; OUT is as it was (absent, the same file,
# a directory) and OUT.tmp is not left behind.
check_failure() {
  local who=$1 out=$2; shift 2
  local words=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do words+=("$1"); shift; done
  shift
  local before=absent
  if [ -d "$out" ]; then before=dir; elif [ -e "$out" ]; then before=file; cp "$out" "$tmp/out.before"; fi
  "$@" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$? msg; msg=$(cat "$tmp/stderr")
  if [ $rc -ne 1 ]; then bad "$who: exit $rc, expected 1: $msg"; return; fi
  if [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || [ -s "$tmp/stdout" ]; then bad "$who: expected one stderr line, got: $msg $(cat "$tmp/stdout")"; return; fi
  if [[ $msg != "urdfgen: $who: "* ]]; then bad "$who: message does not start with 'urdfgen: $who: ': $msg"; return; fi
  for w in "${words[@]}"; do
    grep -qiF -- "$w" "$tmp/stderr" || { bad "$who: message lacks '$w': $msg"; return; }
  done
  case $before in
    absent) [ -e "$out" ] && { bad "$who: output file $out left behind"; return; } ;;
    file) cmp -s "$out" "$tmp/out.before" || { bad "$who: $out changed"; return; } ;;
    dir) [ -d "$out" ] || { bad "$who: directory $out replaced"; return; } ;;
  esac
  [ -e "$out.tmp" ] && { bad "$who: temporary $out.tmp left behind"; return; }
  ok
}

# expect_error FILE 'WORD'... [-- URDFGEN-OPTIONS...]: urdfgen on FILE fails as check_failure says,
# the message naming FILE.
expect_error() {
  local file=$1; shift
  local words=() opts=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do words+=("$1"); shift; done
  [ $# -gt 0 ] && { shift; opts=("$@"); }
  rm -f "$tmp/out.c"
  check_failure "$file" "$tmp/out.c" "${words[@]}" -- "$URDFGEN" "${opts[@]}" "$file" "$tmp/out.c"
}

# --- one fixture per kind of bad input -----------------------------------------------------
B=$T/bad
expect_error $B/bad_xml.urdf "XML line 4" "malformed XML" "fix the XML syntax"
expect_error $B/bad_robot_name.urdf "robot '3-arm'" "C identifier"
expect_error $B/bad_parent_link.urdf "joint 'j1'" "parent link 'nowhere'" "does not exist"
expect_error $B/bad_child_link.urdf "joint 'j1'" "child link 'ghost'" "does not exist"
expect_error $B/bad_two_parents.urdf "joint 'j2'" "child link 'c'" "already has parent joint 'j1'"
expect_error $B/bad_two_roots.urdf "link 'stray'" "second root link" "'base'"
expect_error $B/bad_loop.urdf "joint '" "'ja'" "'jb'" "loop" "root link 'base'"
expect_error $B/bad_loop_no_root.urdf "robot 'r'" "no root link" "loop"
expect_error $B/bad_no_limit.urdf "joint 'j1'" "revolute joint has no <limit>"
expect_error $B/bad_velocity_zero.urdf "joint 'j1'" "velocity" "must be > 0" "m/s"
expect_error $B/bad_velocity_negative.urdf "joint 'j1'" 'velocity="-2"' "must be > 0" "rad/s"
expect_error $B/bad_lower_upper.urdf "joint 'j1'" "lower 1 is not below upper -1"
expect_error $B/bad_continuous.urdf "joint 'wheel'" "continuous" "not supported" 'type="revolute"'
expect_error $B/bad_floating.urdf "joint 'free'" "floating" "not supported" "fixed base"
expect_error $B/bad_planar.urdf "joint 'slide2d'" "planar" "not supported" "prismatic"
expect_error $B/bad_unknown_type.urdf "joint 'j1'" "unknown type 'hinge'" "revolute, prismatic or fixed"
expect_error $B/bad_zero_axis.urdf "joint 'j1'" "<axis> is the zero vector"
expect_error $B/bad_axis_overflow.urdf "joint 'j1'" "<axis> is longer than a double holds (1.7e+308 1.7e+308 0)" "unit vector"
expect_error $B/bad_nan_origin.urdf "joint 'j1'" "<origin xyz=" "'nan'" "not a finite number"
expect_error $B/bad_inf_axis.urdf "joint 'j1'" "<axis xyz=" "'inf'" "not a finite number"
expect_error $B/bad_nan_limit.urdf "joint 'j1'" "<limit velocity=" "'NaN'" "not a finite number"
expect_error $B/bad_not_a_number.urdf "joint 'j1'" "<origin xyz=" "'zero' is not a number"
expect_error $B/bad_vector_count.urdf "joint 'j1'" "urdfdom:" "3 expected"
expect_error $B/bad_duplicate_joint.urdf "joint 'j1'" "used twice"
expect_error $B/bad_no_movable_joint.urdf "robot 'r'" "has no movable joint" "add a revolute or prismatic joint"
echo '<robot name="r"><link name="only"/></robot>' >"$tmp/one_link.urdf"
expect_error "$tmp/one_link.urdf" "robot 'r'" "has no movable joint"
expect_error $B/no_such_file.urdf "cannot read file" "No such file"
expect_error $B "cannot read file" "Is a directory"
expect_error /dev/zero "larger than 16 MiB"
expect_error $T/good/good_mixed.urdf "--ee link 'nope'" "no such link" -- --ee tool,nope
expect_error $T/good/good_mixed.urdf "--ee link 'tool'" "listed twice" -- --ee tool,tool
expect_error firmware/robots/three_arm_15.urdf "robot 'three_arm_15'" "expects the name 'other'" -- --expect-name other

# Too many movable joints / EEs: generated from the maxima in firmware/core/ks_model.h.
max_joints=$(sed -n 's/^#define KS_MAX_JOINTS \([0-9]*\).*/\1/p' firmware/core/ks_model.h)
max_ees=$(sed -n 's/^#define KS_MAX_EES \([0-9]*\).*/\1/p' firmware/core/ks_model.h)
lim='<limit lower="-1" upper="1" velocity="1" effort="1"/>'
{ echo '<robot name="chain"><link name="l0"/>'
  for i in $(seq 1 $((max_joints + 1))); do
    echo "<link name=\"l$i\"/><joint name=\"j$i\" type=\"revolute\"><parent link=\"l$((i - 1))\"/><child link=\"l$i\"/><axis xyz=\"0 0 1\"/>$lim</joint>"
  done; echo '</robot>'; } >"$tmp/too_many_joints.urdf"
expect_error "$tmp/too_many_joints.urdf" "joint 'j$((max_joints + 1))'" "exceeds KS_MAX_JOINTS = $max_joints"
{ echo '<robot name="star"><link name="hub"/>'
  for i in $(seq 1 $((max_ees + 1))); do
    echo "<link name=\"e$i\"/><joint name=\"j$i\" type=\"revolute\"><parent link=\"hub\"/><child link=\"e$i\"/><axis xyz=\"0 0 1\"/>$lim</joint>"
  done; echo '</robot>'; } >"$tmp/too_many_ees.urdf"
expect_error "$tmp/too_many_ees.urdf" "link 'e$((max_ees + 1))'" "exceeds KS_MAX_EES = $max_ees" "--ee"
# exactly at the maxima is fine
head -n $((max_joints + 1)) "$tmp/too_many_joints.urdf" >"$tmp/max.urdf"; echo '</robot>' >>"$tmp/max.urdf"
if "$URDFGEN" "$tmp/max.urdf" "$tmp/max.c" >/dev/null; then ok; else bad "$max_joints joints rejected"; fi

# --- hostile input ---------------------------------------------------------------------------
one_joint='<link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>'$lim'</joint>'
# nest N OPEN CLOSE: a one-joint robot whose link holds N nested elements (OPEN N times, then CLOSE N times).
nest() {
  printf '<robot name="r"><link name="a">'
  printf "$2%.0s" $(seq "$1"); printf "$3%.0s" $(seq "$1")
  printf '</link>%s</robot>\n' "$one_joint"
}
max_depth=$(sed -n 's/^constexpr size_t kMaxXmlDepth = \([0-9]*\);.*/\1/p' tools/urdfgen/urdfgen.h)
# 12,000 levels overflowed the stack (tinyxml and check_numbers recurse per level): refused first
nest 12000 '<visual>' '</visual>' >"$tmp/deep.urdf"
expect_error "$tmp/deep.urdf" "XML line 1" "element <visual> is nested $((max_depth + 1)) deep" "more than the $max_depth"
# a '/>' inside a quoted attribute value does not close the element
nest 12000 '<v x="/>">' '</v>' >"$tmp/deep_quoted.urdf"
expect_error "$tmp/deep_quoted.urdf" "element <v> is nested $((max_depth + 1)) deep"
# exactly the maximum (robot and link are two levels) is read; elements in a comment are not counted
nest $((max_depth - 2)) '<v>' '</v>' >"$tmp/depth_max.urdf"
if "$URDFGEN" "$tmp/depth_max.urdf" "$tmp/depth_max.c" >/dev/null 2>"$tmp/stderr"; then ok; else bad "depth $max_depth refused: $(cat "$tmp/stderr")"; fi
nest $((max_depth - 1)) '<v>' '</v>' >"$tmp/depth_over.urdf"
expect_error "$tmp/depth_over.urdf" "nested $((max_depth + 1)) deep"
{ printf '<robot name="r"><link name="a"><!--'; printf '<v>%.0s' $(seq 1000); printf -- '--></link>%s</robot>\n' "$one_joint"; } >"$tmp/depth_comment.urdf"
if "$URDFGEN" "$tmp/depth_comment.urdf" "$tmp/depth_comment.c" >/dev/null 2>"$tmp/stderr"; then ok; else bad "elements in a comment counted: $(cat "$tmp/stderr")"; fi

# Time is linear in a numeric attribute's length (it was quadratic: a 1.28 MB URDF took 68 s). Measured as
# the ratio of a 32 times longer attribute to a short one (the best of 3 runs each; the machines are
# shared): linear gives about 32, quadratic about 1000. An unknown element's xyz is checked by urdfgen
# only (exit 0); an origin's is read by urdfdom too, which refuses it (exit 1, its message cut short).
# long_attribute KIND N: a one-joint robot whose KIND (extra, origin) has an xyz of N numbers.
long_attribute() {
  local numbers; numbers=$(printf '0 %.0s' $(seq "$2"))
  if [ "$1" = extra ]; then
    printf '<robot name="r"><link name="a"><extra xyz="%s"/></link>%s</robot>\n' "$numbers" "$one_joint"
  else
    printf '<robot name="r"><link name="a"/>%s</robot>\n' "${one_joint/<\/joint>/<origin xyz=\"$numbers\"/></joint>}"
  fi
}
# best_ms URDF: the shortest of 3 urdfgen runs on URDF, in ms (60 s at most each)
best_ms() {
  local best= t0 t1 ms
  for _ in 1 2 3; do
    t0=$(date +%s%N); timeout 60 "$URDFGEN" "$1" "$tmp/timed.c" >/dev/null 2>"$tmp/timed.err"; t1=$(date +%s%N)
    ms=$(((t1 - t0) / 1000000)); [ -z "$best" ] || [ "$ms" -lt "$best" ] && best=$ms
  done
  echo "$((best > 0 ? best : 1))"
}
for kind in extra origin; do
  long_attribute $kind 10000 >"$tmp/short_$kind.urdf"; long_attribute $kind 320000 >"$tmp/long_$kind.urdf"
  short_ms=$(best_ms "$tmp/short_$kind.urdf"); long_ms=$(best_ms "$tmp/long_$kind.urdf")
  if [ "$long_ms" -lt $((128 * short_ms)) ]; then ok
  else bad "$kind xyz of $(wc -c <"$tmp/long_$kind.urdf") bytes: $long_ms ms, 32 times shorter: $short_ms ms (ratio >= 128)"; fi
done
expect_error "$tmp/long_origin.urdf" "joint 'j'" "urdfdom: Parser found 320000 elements but 3 expected" "... ("
[ "$(wc -c <"$tmp/stderr")" -lt 1000 ] && ok || bad "the message on a long vector is $(wc -c <"$tmp/stderr") bytes"
sed 's/zero/zero'"$(printf 'z%.0s' $(seq 100))"'/' $B/bad_not_a_number.urdf >"$tmp/long_word.urdf"
expect_error "$tmp/long_word.urdf" '<origin xyz="0.5 zerozzz' '... (110 characters)">' "' is not a number"

# An axis is normalised without overflow or underflow (1e200 0 0 was generated as { 0, 0, 0 }).
for axis in "1e200 0 0:1.0f, 0.0f, 0.0f" "0 -1e-200 0:0.0f, -1.0f, 0.0f"; do
  sed "s/0 0 0/${axis%%:*}/" $B/bad_zero_axis.urdf >"$tmp/axis.urdf"
  if "$URDFGEN" "$tmp/axis.urdf" "$tmp/axis.c" >/dev/null 2>"$tmp/stderr" && grep -qF ".axis = { ${axis#*:} }," "$tmp/axis.c"; then ok
  else bad "axis ${axis%%:*}: $(cat "$tmp/stderr") $(grep -F .axis "$tmp/axis.c")"; fi
done

# An OUT.c that cannot be written: the message names it and the temporary, with a fix that fits the
# error; the temporary is removed and an earlier OUT.c kept (a failed write left OUT.c.tmp, and the
# hint said to check that the directory exists).
D=firmware/robots/dual_arm_13.urdf
check_failure "$tmp/no/dir/out.c" "$tmp/no/dir/out.c" "cannot create its temporary '$tmp/no/dir/out.c.tmp'" \
  "No such file or directory" "create the directory first" -- "$URDFGEN" $D "$tmp/no/dir/out.c"
mkdir "$tmp/dir.c"
check_failure "$tmp/dir.c" "$tmp/dir.c" "cannot rename its temporary '$tmp/dir.c.tmp' (removed) to it" \
  "Is a directory" "names a directory" -- "$URDFGEN" $D "$tmp/dir.c"
echo "/* an earlier OUT.c */" >"$tmp/kept.c"
# a file size limit of 1 KiB makes the write fail (the table is larger); ignoring SIGXFSZ, write() says EFBIG
check_failure "$tmp/kept.c" "$tmp/kept.c" "cannot write its temporary '$tmp/kept.c.tmp' (removed)" "File too large" \
  "ulimit -f" -- bash -c 'ulimit -f 1; trap "" XFSZ; exec "$@"' - "$URDFGEN" $D "$tmp/kept.c"
check_failure "$tmp/no/dir/reg.c" "$tmp/no/dir/reg.c" "cannot create its temporary" "No such file or directory" \
  -- "$URDFGEN" --registry "$tmp/no/dir/reg.c" three_arm_15

# --- good input ------------------------------------------------------------------------------
# expect_good URDF 'STDOUT' [OPTIONS...]: exit 0, the summary line, and C that compiles cleanly.
expect_good() {
  local urdf=$1 line=$2; shift 2
  local name; name=$(basename "$urdf" .urdf)
  local got; got=$("$URDFGEN" "$@" "$urdf" "$tmp/$name.c" 2>&1)
  local rc=$?
  if [ $rc -ne 0 ]; then bad "$urdf: exit $rc: $got"; return; fi
  [ "$got" = "$line" ] || { bad "$urdf: printed '$got', expected '$line'"; return; }
  gcc "${FW_CFLAGS[@]}" -c "$tmp/$name.c" -o "$tmp/$name.o" 2>"$tmp/cc.log" || { bad "$urdf: generated C does not compile: $(cat "$tmp/cc.log")"; return; }
  ok
}
expect_good firmware/robots/three_arm_15.urdf "three_arm_15: 15 joints, 3 EEs, planar (task_dim 3)"
expect_good firmware/robots/dual_arm_13.urdf "dual_arm_13: 13 joints, 2 EEs, spatial (task_dim 6)"
expect_good $T/good/good_mixed.urdf "good_mixed: 2 joints, 2 EEs, spatial (task_dim 6)"
expect_good $T/good/good_planar.urdf "good_planar: 2 joints, 1 EEs, planar (task_dim 3)"

robots=(dual_arm_13 good_mixed good_planar three_arm_15)
if "$URDFGEN" --registry "$tmp/ks_robots.c" "${robots[@]}" && gcc "${FW_CFLAGS[@]}" -c "$tmp/ks_robots.c" -o "$tmp/ks_robots.o"; then ok; else bad "registry"; fi
expect_registry_error() {
  "$URDFGEN" --registry "$tmp/reg.c" "$@" 2>"$tmp/stderr"; local rc=$?
  if [ $rc -eq 1 ] && grep -qF "$1" "$tmp/stderr" && [ ! -e "$tmp/reg.c" ]; then ok; else bad "registry $*: exit $rc $(cat "$tmp/stderr")"; fi
}
expect_registry_error "bad-name" three_arm_15
expect_registry_error "three_arm_15" three_arm_15 three_arm_15

# the tables' kinematics call ks_sincos
if ! gcc "${FW_CFLAGS[@]}" -c firmware/core/ks_math.c -o "$tmp/ks_math.o" 2>"$tmp/cc.log" ||
   ! g++ -std=c++17 -Wall -Wextra -Werror -isystem /usr/include/eigen3 -Ifirmware/core -Ifirmware/robots \
     $T/model_check.cpp "$tmp"/{dual_arm_13,good_mixed,good_planar,three_arm_15,ks_robots,ks_math}.o -o "$tmp/model_check" 2>"$tmp/cc.log"; then
  bad "model_check does not build: $(cat "$tmp/cc.log")"
  echo "$pass passed, $fail failed"; exit 1
fi

# expect_model NAME 'LINE'... [-- Q...]: every LINE appears in model_check's output.
expect_model() {
  local name=$1; shift
  local lines=() q=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do lines+=("$1"); shift; done
  [ $# -gt 0 ] && { shift; q=("$@"); }
  "$tmp/model_check" "$name" "${q[@]}" >"$tmp/model.txt" || { bad "model_check $name failed: $(cat "$tmp/model.txt")"; return; }
  for l in "${lines[@]}"; do
    grep -qxF -- "$l" "$tmp/model.txt" || { bad "$name ${q[*]}: no line '$l' in: $(cat "$tmp/model.txt")"; return; }
  done
  ok
}
expect_model three_arm_15 "task_dim 3" "n_ees 3" "parents -1 0 1 2 3 4 5 2 7 8 9 2 11 12 13" \
  "joint_names j1 j2 j3 j4 j5 j6 j7 j8 j9 j10 j11 j12 j13 j14 j15" \
  "ee ee1 parent 6 p 6.460000 0.000000 0.000000 rotvec 0.000000 0.000000 0.000000" \
  "ee ee2 parent 10 p 6.460000 0.000000 0.000000 rotvec 0.000000 0.000000 0.000000" \
  "ee ee3 parent 14 p 6.460000 0.000000 0.000000 rotvec 0.000000 0.000000 0.000000"
expect_model dual_arm_13 "task_dim 6" "n_ees 2" "parents -1 0 1 2 3 4 5 0 7 8 9 10 11" \
  "joint_names j1 j2 j3 j4 j5 j6 j7 j8 j9 j10 j11 j12 j13" \
  "ee ee1 parent 6 p 0.514000 0.000000 0.000000 rotvec 1.570796 0.000000 0.000000" \
  "ee ee2 parent 12 p 0.514000 0.000000 0.000000 rotvec -1.570796 0.000000 0.000000"
expect_model good_mixed "task_dim 6" "parents -1 0" "axis j_slide 1.000000 0.000000 0.000000" \
  "ee tool parent 1 p 0.000000 0.400000 0.700000 rotvec 0.000000 0.000000 1.570796" \
  "ee camera parent 0 p -0.050000 0.100000 0.500000 rotvec 0.000000 0.000000 1.570796"
expect_model good_mixed "ee tool parent 1 p 0.000000 0.600000 0.700000 rotvec 0.000000 0.000000 1.570796" -- 0.2 0
expect_model good_planar "task_dim 3" "parents -1 0" "axis j1 0.000000 0.000000 -1.000000" \
  "axis j2 0.707107 0.707107 0.000000" "ee tip parent 1 p 1.438791 2.239713 0.000000 rotvec 0.000000 0.000000 0.000000"
if "$tmp/model_check" --paper >"$tmp/paper.txt" && grep -qx "paper ok" "$tmp/paper.txt"; then ok; else bad "paper kinematics: $(cat "$tmp/paper.txt")"; fi

# The specialised kinematics (ks_model.kin) of every robot above, prismatic and tilted axes too, against the generic path.
if gcc "${FW_CFLAGS[@]}" -Itests/unit tests/unit/test_kin_gen.c firmware/core/ks_kin.c \
     "$tmp"/{dual_arm_13,good_mixed,good_planar,three_arm_15,ks_robots,ks_math}.o -o "$tmp/test_kin_gen" -lcmocka -lm 2>"$tmp/cc.log" &&
   "$tmp/test_kin_gen" >"$tmp/kin.txt" 2>&1; then ok
else bad "specialised kinematics: $(cat "$tmp/cc.log" "$tmp/kin.txt")"; fi

# --ee picks end-effectors explicitly, in the order given (a non-leaf link is allowed).
if "$URDFGEN" --ee l7,ee2 firmware/robots/three_arm_15.urdf "$tmp/three_arm_15.c" >/dev/null &&
   grep -qF '.ee_names = { "l7", "ee2", },' "$tmp/three_arm_15.c" && grep -qF '.n_ees = 2,' "$tmp/three_arm_15.c"; then ok
else bad "--ee l7,ee2"; fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
