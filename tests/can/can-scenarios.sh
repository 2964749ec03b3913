#!/bin/sh
# SPDX-License-Identifier: MIT
# The CAN scenarios on a real kernel's virtual CAN. Runs inside the qemu guest that
# run-can-kernel-tests.sh boots (busybox sh), or directly on a host whose kernel has vcan.
# POSIX sh only. Environment:
#   BIN         folder with test_socketcan, pks-can-drive-sim, pks-can-frame, pks-can-teleop
#   IFACE       an up vcan (MTU 72), IFACE_DOWN a vcan that is down
#   OUT         folder for the logs and candump captures (the host checks the captures)
#   CANDUMP, CANSEND   the can-utils programs
#   REC         a Fetch teleoperation recording (../shared/data/fetch-teleop/*.bag)
#   SCENARIOS   which to run (default: all), e.g. "socketcan inject"
# Prints "can-test: PASS name" / "can-test: FAIL name" per scenario and exits with the number
# of failures.
set -u
: "${SCENARIOS:=socketcan inject closed_loop recording kill error_passive bus_off}"
PASSED=0
FAILED=0
F="$BIN/pks-can-frame"

say() { echo "can-test: $*"; }
result() {
  if [ "$2" -eq 0 ]; then say "PASS $1"; PASSED=$((PASSED + 1)); else say "FAIL $1"; FAILED=$((FAILED + 1)); fi
}
# expect NAME CONDITION VALUE: fails the scenario (sets ok=1) when the shell test is false;
# VALUE is what the message shows.
expect() {
  if eval "$2"; then :; else say "  $1: expected $2 (got: $3)"; ok=1; fi
}
# field FILE LINE-PATTERN KEY: the value of key=VALUE on the last line matching the pattern.
field() {
  grep "$2" "$1" | tail -n 1 | tr ' ' '\n' | sed -n "s/^$3=//p" | head -n 1
}
# Waits up to $3 (0.1 s units) for a pattern in a file.
wait_for() {
  n=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    n=$((n + 1))
    [ "$n" -gt "$3" ] && return 1
    sleep 0.1
  done
  return 0
}
start_candump() {
  # Error frames too (#FFFFFFFF); a 4 MiB receive buffer, since a raw socket drops frames
  # silently once its buffer is full.
  "$CANDUMP" -L -r 4194304 "$IFACE,0:0,#FFFFFFFF" > "$1" 2> "$1.err" &
  DUMP_PID=$!
  sleep 0.3
}
stop() {
  kill -TERM "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

scenario_socketcan() {
  PKS_CAN_IFACE="$IFACE" PKS_CAN_IFACE_DOWN="$IFACE_DOWN" "$BIN/test_socketcan" > "$OUT/test_socketcan.log" 2>&1
  rc=$?
  sed 's/^/  | /' "$OUT/test_socketcan.log"
  result socketcan $rc
}

# Frames injected with cansend into running drives: wrong lengths, unknown identifiers, failed
# checks, replayed and old sequence numbers. Each rejected frame asks for 2 rad/s; the two valid
# ones for +-0.1 rad/s: the drive must never have moved faster than 0.1 rad/s.
scenario_inject() {
  ok=0
  start_candump "$OUT/inject.candump"
  "$BIN/pks-can-drive-sim" --iface "$IFACE" --watchdog-ms 30000 > "$OUT/inject.sim" 2>&1 &
  sim=$!
  wait_for "$OUT/inject.sim" "drives (" 100 || { say "  drive simulator did not start"; ok=1; }
  send() { "$CANSEND" "$IFACE" "$1" || { say "  cansend $1 failed"; ok=1; }; }
  send "$("$F" control enable 0 1)"
  send "$("$F" velocity 0x11 0.1 100)"                  # accepted
  send "$("$F" velocity 0x11 2.0 101 --len 7)"          # wrong length
  send "211#0102"                                       # wrong length
  send "$("$F" velocity 0x11 2.0 101 --flip-bit 13)"    # failed check: the drive stops
  send "$("$F" velocity 0x11 0.1 100)"                  # replay of an accepted frame
  send "$("$F" velocity 0x11 2.0 100)"                  # its sequence number again
  send "$("$F" velocity 0x11 2.0 60)"                   # an old sequence number
  send "$("$F" velocity 0x7F 2.0 101)"                  # a node nobody has
  send "200#0000000000000000"                           # node 0: not an identifier of ours
  send "$("$F" control enable 0 1)"                     # replayed CONTROL
  send "010#0100"                                       # CONTROL of a wrong length
  send "$("$F" control quick_stop 0 2 --flip-bit 40)"   # CONTROL failing its check
  send "$("$F" velocity 0x11 -0.1 102)"                 # accepted (one lost: 101)
  sleep 0.3
  stop $sim
  stop $DUMP_PID
  sed 's/^/  | /' "$OUT/inject.sim"
  S="$OUT/inject.sim"
  n="drive-sim: node 0x11"
  expect accepted '[ "$(field "$S" "$n" accepted)" = 2 ]' "$(field "$S" "$n" accepted)"
  expect lost '[ "$(field "$S" "$n" lost)" = 1 ]' "$(field "$S" "$n" lost)"
  expect bad_length '[ "$(field "$S" "$n" bad_length)" = 2 ]' "$(field "$S" "$n" bad_length)"
  expect bad_check '[ "$(field "$S" "$n" bad_check)" = 1 ]' "$(field "$S" "$n" bad_check)"
  expect repeated '[ "$(field "$S" "$n" repeated)" = 2 ]' "$(field "$S" "$n" repeated)"
  expect old '[ "$(field "$S" "$n" old)" = 1 ]' "$(field "$S" "$n" old)"
  t="drive-sim: totals"
  expect unknown_id '[ "$(field "$S" "$t" unknown_id)" = 2 ]' "$(field "$S" "$t" unknown_id)"
  expect control_accepted '[ "$(field "$S" "$t" control_accepted)" = 1 ]' "$(field "$S" "$t" control_accepted)"
  expect control_repeated '[ "$(field "$S" "$t" control_repeated)" = 1 ]' "$(field "$S" "$t" control_repeated)"
  expect control_bad_length '[ "$(field "$S" "$t" control_bad_length)" = 1 ]' "$(field "$S" "$t" control_bad_length)"
  expect control_bad_check '[ "$(field "$S" "$t" control_bad_check)" = 1 ]' "$(field "$S" "$t" control_bad_check)"
  expect check_stop 'grep -q "0x11 ENABLED -> CHECK_STOP (VELOCITY failed its check)" "$S"' "no CHECK_STOP"
  # Never acted on: no drive ever moved faster than the valid 0.1 rad/s.
  for v in $(grep "drive-sim: node" "$S" | tr ' ' '\n' | sed -n 's/^max_abs_v=//p'); do
    expect max_abs_v 'awk "BEGIN{exit !($v <= 0.1000001)}"' "$v"
  done
  # The capture, decoded on the host: 5 frames fail the document's checks (2 + 1 VELOCITY of a
  # wrong length, 1 failed VELOCITY check, 1 CONTROL of a wrong length, 1 failed CONTROL check).
  echo "--invalid 5" > "$OUT/inject.check"
  result inject $ok
}

# Starts the drives (watchdog $1 ms) at the loop's start pose, then the loop with options "$3",
# both logging to $OUT/$2.*. Sets SIM and TELEOP to their pids.
start_closed_loop() {
  q0=$("$BIN/pks-can-teleop" --print-q0 $3 2>/dev/null | tail -n 1)
  "$BIN/pks-can-drive-sim" --iface "$IFACE" --lockstep --watchdog-ms "$1" --q0 "$q0" > "$OUT/$2.sim" 2>&1 &
  SIM=$!
  wait_for "$OUT/$2.sim" "drives (" 100 || { say "  drive simulator did not start"; ok=1; }
  # shellcheck disable=SC2086
  "$BIN/pks-can-teleop" --iface "$IFACE" $3 > "$OUT/$2.teleop" 2>&1 &
  TELEOP=$!
}
# The loop's summary value KEY.
tv() { field "$OUT/$1.teleop" "teleop: $2" "$3"; }
# Every drive's summary value KEY equals VALUE.
all_drives() {
  for x in $(grep "drive-sim: node" "$OUT/$1.sim" | tr ' ' '\n' | sed -n "s/^$2=//p"); do
    [ "$x" = "$3" ] || return 1
  done
  [ "$(grep -c "drive-sim: node" "$OUT/$1.sim")" = 7 ]
}
# The capture check: every VELOCITY frame of the loop's cycles accounted for by sequence number.
write_check() {
  echo "--cycles $(tv "$1" cycles= cycles) --first-seq $(tv "$1" cycles= first_seq) --tx-full $(tv "$1" link tx_full) $2" > "$OUT/$1.check"
}

# 35 s of simulated time at 100 Hz (3500 cycles, drives in lockstep: the same trajectory on any
# machine): the study's Task 1 (turn the gripper down, reach 0.20 m above a cube on the floor
# 0.45 m in front of the base, lift; done after about 25 s) by the simulated operator, its
# stream stopped at 30 s (the arm must come to rest), and STATE frames injected into the loop's
# feedback at 5 s that must be rejected. The controller is min-norm: what is tested is the CAN
# path, so the task must not hinge on PrediKCS's search (whose completion time at 100 Hz with 8
# units per step moves with the seed: 25 s, 45 s, not within 45 s for seeds 1, 3, 2). PrediKCS
# runs over CAN in the recording, kill and fault scenarios.
scenario_closed_loop() {
  ok=0
  name=closed_loop
  start_candump "$OUT/$name.candump"
  start_closed_loop 1000 $name "--clock sim --seconds 35 --operator-seconds 30 --preset min_norm --budget-units 8 --budget-ms 0 --print-every 500"
  wait_for "$OUT/$name.teleop" "t=  4.99" 600 || { say "  the loop did not reach t=5 s"; ok=1; }
  "$CANSEND" "$IFACE" "$("$F" state 0x13 1.5 0 1 5 --flip-bit 3)"   # failed check
  "$CANSEND" "$IFACE" "$("$F" state 0x13 1.5 0 1 5 --len 6)"        # wrong length
  "$CANSEND" "$IFACE" "$("$F" state 0x55 1.5 0 1 5)"                # a node that is not ours
  wait $TELEOP
  trc=$?
  sleep 0.3
  stop $SIM
  stop $DUMP_PID
  sed 's/^/  | /' "$OUT/$name.teleop"
  grep -v "^drive-sim: t=" "$OUT/$name.sim" | sed 's/^/  | /'
  expect exit '[ $trc = 0 ]' "$trc"
  expect cycles '[ "$(tv $name cycles= cycles)" -ge 1000 ]' "$(tv $name cycles= cycles)"
  expect step_errors '[ "$(tv $name cycles= step_errors)" = 0 ]' "$(tv $name cycles= step_errors)"
  expect fault '[ "$(tv $name waypoints= fault)" = none ]' "$(tv $name waypoints= fault)"
  expect guard_faults '[ "$(tv $name waypoints= guard_faults)" = 0 ]' "$(tv $name waypoints= guard_faults)"
  # Tracking the study's task: every waypoint reached, the pose following the twists.
  expect waypoints '[ "$(tv $name waypoints= waypoints)" = 3/3 ]' "$(tv $name waypoints= waypoints)"
  tr=$(tv $name waypoints= track_rms)
  expect track_rms 'awk "BEGIN{exit !($tr < 0.01)}"' "$tr"
  # The operator stopped: the arm came to rest, the last command is zero.
  expect rest 'awk "BEGIN{exit !($(tv $name waypoints= rest_at) > 0)}"' "$(tv $name waypoints= rest_at)"
  expect last_qdot_zero 'grep "last qdot" "$OUT/$name.teleop" | grep -q "last qdot = \[0.0000 0.0000 0.0000 0.0000 0.0000 0.0000 0.0000\]"' "$(grep "last qdot" "$OUT/$name.teleop")"
  # The injected feedback frames: rejected and counted, each once.
  expect rx_bad_check '[ "$(tv $name link rx_bad_check)" = 1 ]' "$(tv $name link rx_bad_check)"
  expect rx_bad_length '[ "$(tv $name link rx_bad_length)" = 1 ]' "$(tv $name link rx_bad_length)"
  expect rx_unknown_id '[ "$(tv $name link rx_unknown_id)" = 1 ]' "$(tv $name link rx_unknown_id)"
  # Every cycle's frame reached every drive: accepted = cycles, nothing lost or rejected.
  c=$(tv $name cycles= cycles)
  expect drives_accepted 'all_drives $name accepted $c' "$(grep "drive-sim: node" "$OUT/$name.sim" | tr ' ' '\n' | grep accepted= | tr '\n' ' ')"
  for key in lost repeated old bad_check bad_length watchdog_trips; do
    expect "drives_$key" "all_drives $name $key 0" "$(grep "drive-sim: node" "$OUT/$name.sim" | tr ' ' '\n' | grep "^$key=" | tr '\n' ' ')"
  done
  write_check $name "--invalid 2"
  result closed_loop $ok
}

# The operator replayed from a recording (its twists on their own time base, its first joint
# state as the start pose): it runs without a fault, and when the recording ends the arm comes
# to rest.
scenario_recording() {
  ok=0
  name=recording
  start_candump "$OUT/$name.candump"
  start_closed_loop 1000 $name "--clock sim --operator $REC --seconds 6 --budget-units 8 --budget-ms 0"
  wait $TELEOP
  trc=$?
  sleep 0.3
  stop $SIM
  stop $DUMP_PID
  sed 's/^/  | /' "$OUT/$name.teleop"
  expect exit '[ $trc = 0 ]' "$trc"
  expect step_errors '[ "$(tv $name cycles= step_errors)" = 0 ]' "$(tv $name cycles= step_errors)"
  expect fault '[ "$(tv $name waypoints= fault)" = none ]' "$(tv $name waypoints= fault)"
  stopped=$(tv $name waypoints= operator_stopped_at)
  tr=$(tv $name waypoints= track_rms)
  expect track_rms 'awk "BEGIN{exit !($tr < 0.01)}"' "$tr"
  expect stream_ended 'awk "BEGIN{exit !($stopped > 3 && $stopped < 4)}"' "$stopped"
  expect rest 'awk "BEGIN{exit !($(tv $name waypoints= rest_at) >= $stopped)}"' "$(tv $name waypoints= rest_at)"
  c=$(tv $name cycles= cycles)
  expect drives_accepted 'all_drives $name accepted $c' "$(grep "drive-sim: node" "$OUT/$name.sim" | tr ' ' '\n' | grep accepted= | tr '\n' ' ')"
  write_check $name ""
  result recording $ok
}

# The loop, pacing itself on real time, killed mid-motion (SIGKILL: no goodbye frame): every
# drive stops by its own watchdog (300 ms) and comes to rest.
scenario_kill() {
  ok=0
  name=kill
  start_candump "$OUT/$name.candump"
  start_closed_loop 300 $name "--clock real --seconds 30 --feedback-timeout-ms 1000 --budget-ms 1"
  wait_for "$OUT/$name.teleop" "teleop: t=  [3-9]\." 600 || { say "  the loop did not reach t=3 s"; ok=1; }
  kill -KILL $TELEOP
  wait $TELEOP 2>/dev/null
  sleep 1.5
  stop $SIM
  stop $DUMP_PID
  sed 's/^/  | /' "$OUT/$name.sim"
  expect trips 'all_drives $name watchdog_trips 1' "$(grep -c "ENABLED -> WATCHDOG" "$OUT/$name.sim")"
  expect at_rest '[ "$(grep -c "at rest" "$OUT/$name.sim")" = 7 ]' "$(grep -c "at rest" "$OUT/$name.sim")"
  expect state 'all_drives $name state WATCHDOG' "not all WATCHDOG"
  expect v_zero 'all_drives $name v 0.000000' "not all at rest"
  # Within the watchdog: it trips on the first drive tick after 300 ms without a command (the
  # bound allows for the scheduler of an emulated machine), and the ramp to rest follows.
  lat=$(field "$OUT/$name.sim" "drive-sim: totals" trip_latency_ms)
  expect trip_latency 'awk "BEGIN{exit !($lat >= 300 && $lat <= 600)}"' "$lat"
  stop_lat=$(field "$OUT/$name.sim" "drive-sim: totals" stop_latency_ms)
  expect stop_latency 'awk "BEGIN{exit !($stop_lat <= 900)}"' "$stop_lat"
  echo "" > "$OUT/$name.check"
  result kill $ok
}

# An error frame reported by the CAN controller (here written onto the vcan with the error flag,
# as a driver reports it) while the arm moves: the loop faults and commands rest; the drives
# end in QUICK_STOP, still.
fault_scenario() {
  ok=0
  name=$1
  start_candump "$OUT/$name.candump"
  # The fault is sent once the loop has reached t = 3 s of simulated time; under a slow (TCG,
  # loaded) guest it lands up to ~1.5 s later, so the loop runs to 10 s: time for the rest after a
  # late fault too (a 6 s loop missed it once in a loaded CI run: fault at 4.43 s, no rest by 6 s).
  start_closed_loop 1000 $name "--clock sim --seconds 10 --operator-seconds 10 --budget-units 8 --budget-ms 0"
  wait_for "$OUT/$name.teleop" "t=  2.99" 600 || { say "  the loop did not reach t=3 s"; ok=1; }
  "$CANSEND" "$IFACE" "$2"
  wait $TELEOP
  trc=$?
  sleep 0.3
  stop $SIM
  stop $DUMP_PID
  sed 's/^/  | /' "$OUT/$name.teleop"
  expect exit '[ $trc = 3 ]' "$trc"
  expect fault '[ "$(tv $name waypoints= fault)" = "$3" ]' "$(tv $name waypoints= fault)"
  # At rest after the fault (t = 3 s), with the operator still asking for motion.
  expect rest 'awk "BEGIN{exit !($(tv $name waypoints= rest_at) > 3)}"' "$(tv $name waypoints= rest_at)"
  expect operator_active 'grep -q "operator_stopped_at=-1.000" "$OUT/$name.teleop"' "$(tv $name waypoints= operator_stopped_at)"
  expect rest_cycles '[ "$(tv $name link rest_cycles)" -gt 0 ]' "$(tv $name link rest_cycles)"
  expect drives_quick_stop 'all_drives $name state QUICK_STOP' "$(grep "drive-sim: node" "$OUT/$name.sim" | tr ' ' '\n' | grep state= | tr '\n' ' ')"
  expect drives_still 'all_drives $name v 0.000000' "not all still"
  write_check $name "--error-frames 1"
  result "$name" $ok
}
# Error-passive (CAN_ERR_CRTL, TX_PASSIVE) and bus-off (CAN_ERR_BUSOFF), both with
# CAN_ERR_BUSERROR set, as controllers report them (and as python-can recognises error frames).
scenario_error_passive() { fault_scenario error_passive 20000084#0020000000000000 error-passive; }
scenario_bus_off() { fault_scenario bus_off 200000C0#0000000000000000 bus-off; }

# make can-demo: PrediKCS over CAN doing Task 1 (32 s of simulated time, 8 search units per
# step, seed 1: done after about 25 s), the frames shown afterwards.
scenario_demo() {
  ok=0
  start_candump "$OUT/demo.candump"
  start_closed_loop 1000 demo "--clock sim --seconds 32 --operator-seconds 30 --budget-units 8 --budget-ms 0 --seed 1 --print-every 100"
  tail -f "$OUT/demo.teleop" &
  follow=$!
  wait $TELEOP
  sleep 0.3
  kill $follow
  stop $SIM
  stop $DUMP_PID
  grep -v "^drive-sim: t=" "$OUT/demo.sim"
  write_check demo ""
  result demo $ok
}

for s in $SCENARIOS; do
  say "scenario $s"
  "scenario_$s"
done
say "$PASSED passed, $FAILED failed"
exit $FAILED
