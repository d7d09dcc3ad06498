#!/usr/bin/env bash
# One end-to-end ROS test (ctest label ros):  run_ros_test.sh CASE BUILD_DIR
#   trajectory   a saved net driven by annevo-robot through swarmsim --ros
#                follows the same trajectory as inside swarmsim
#   evolution    online evolution through ROS logs the rows of the in-simulator run
#   stale        sensor data that stops while the clock goes on stops the wheels
#   wrong_type   a sensor topic of the wrong type stops the wheels
#   dead_master  a roscore that dies stops the wheels
# (stale, wrong_type, dead_master against fake_robot, which records cmd_vel)
# Each starts its own roscore on a free port and stops it; every program runs
# under `timeout`.
set -euo pipefail
case_=$1
build=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
swarmsim=$build/src/sim/swarmsim
robot=$build/src/robot/annevo-robot
fake=$build/tests/ros/fake_robot
work=$(mktemp -d)
export ROS_HOME=$work/ros ROS_LOG_DIR=$work/ros/log ROS_IP=127.0.0.1
unset ROS_HOSTNAME
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port
core=""
cleanup() {
  [ -n "$core" ] && kill -TERM -- "-$core" 2>/dev/null || true
  sleep 0.5
  [ -n "$core" ] && kill -KILL -- "-$core" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL ($case_): $*" >&2; exit 1; }
start_core() {
  setsid roscore -p "$port" >"$work/roscore.log" 2>&1 &
  core=$!
  for _ in $(seq 100); do
    python3 -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getPid('/t')" >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  fail "roscore did not start on port $port: $(tail -3 "$work/roscore.log")"
}
cd "$work"

# The robot file: a wall-following scenario, the robot marked external; the
# saved network of scenarios/nets drives it (no reset: a robot cannot be
# carried back to its start pose).
watch_file() {
  cat >watch.xml <<XML
<?xml version="1.0"?>
<Scenario>
  <World timeStep="0.01" duration="$1" seed="1"/>
  <Map width="0.8" length="0.8" wallHeight="0.08">
    <Box name="island" x="0" y="0.05" sx="0.3" sy="0.2" sz="0.06"/>
  </Map>
  <Robot type="epuck" name="r0" x="-0.2" y="-0.36" yaw="0" external="true">
    <Sensor type="infrared" name="ir"/>
  </Robot>
  <Plugin name="libann.so"/>
  <Controller name="watcher" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="evolve" value="false"/>
    <Param name="network" value="$src/scenarios/nets/wall_follower.dot"/>
    <Param name="inputs" value="ir,bias"/>
    <Param name="inputTiming" value="latched"/>
    <Param name="fitness" value="wall-following"/>
    <Param name="ticksPerDriver" value="100"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="savePng" value="false"/>
  </Controller>
</Scenario>
XML
}

# Largest distance (m) and heading difference (rad) between two traces, up to time $3.
compare_traces() {
  python3 - "$1" "$2" "$3" <<'PY'
import csv, math, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
until = float(sys.argv[3])
if len(a) != len(b): print("rows", len(a), len(b)); sys.exit(1)
dp = dy = 0.0
for x, y in zip(a, b):
    if float(x["time"]) > until + 1e-9: break
    dp = max(dp, math.hypot(float(x["x"]) - float(y["x"]), float(x["y"]) - float(y["y"])))
    dy = max(dy, abs(math.remainder(float(x["yaw"]) - float(y["yaw"]), 2 * math.pi)))
print(dp, dy)
PY
}

case $case_ in
trajectory)
  watch_file 10
  timeout 60 "$swarmsim" watch.xml --quiet --output in_sim --trace sim.csv
  start_core
  timeout 60 "$swarmsim" watch.xml --ros --quiet --output via_ros --trace ros.csv >swarmsim.log 2>&1 &
  sim=$!
  timeout 60 "$robot" watch.xml --sim-time --output robot_out || fail "annevo-robot exited $?"
  wait $sim || fail "swarmsim --ros exited $?: $(cat swarmsim.log)"
  # Tolerances (docs/real-robot.md): lock-step leaves only sensor_msgs/Range's
  # 32-bit float; over 3 s that moves the robot by about 3e-6 m.
  read -r dp dy < <(compare_traces sim.csv ros.csv 3)
  echo "trajectory over 3 s: max distance $dp m, max heading difference $dy rad"
  python3 -c "import sys; sys.exit(0 if $dp <= 1e-5 and $dy <= 1e-4 else 1)" || fail "trajectories differ: $dp m, $dy rad"
  read -r dp10 dy10 < <(compare_traces sim.csv ros.csv 10)
  echo "trajectory over 10 s: max distance $dp10 m, max heading difference $dy10 rad"
  python3 -c "import sys; sys.exit(0 if $dp10 <= 0.05 else 1)" || fail "trajectories part over 10 s: $dp10 m"
  # The watched net's evaluations: as many rows, the first within 1e-6.
  python3 - in_sim/watcher/evaluations.csv robot_out/watcher/evaluations.csv <<'PY' || fail "evaluation rows differ"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == 10, (len(a), len(b))
assert a[0].keys() == b[0].keys()
assert abs(float(a[0]["fitness"]) - float(b[0]["fitness"])) <= 1e-6, (a[0], b[0])
PY
  ;;
evolution)
  cat >evo.xml <<'XML'
<?xml version="1.0"?>
<Scenario>
  <World timeStep="0.01" duration="200" seed="3"/>
  <Map width="0.8" length="0.8" wallHeight="0.08">
    <Box name="b1" x="0.2" y="0.2" sx="0.1" sy="0.1" sz="0.06" yaw="20"/>
    <Cylinder name="c1" x="-0.18" y="0.2" radius="0.04" height="0.08"/>
  </Map>
  <Robot type="epuck" name="r0" x="0" y="0" yaw="30" external="true">
    <Sensor type="infrared" name="ir"/>
  </Robot>
  <Plugin name="libann.so"/>
  <Controller name="avoider" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="algorithm" value="gnarl-classic"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="obstacle-avoidance"/>
    <Param name="ticksPerDriver" value="500"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,bias"/>
    <Param name="savePng" value="false"/>
  </Controller>
</Scenario>
XML
  timeout 120 "$swarmsim" evo.xml --quiet --output in_sim
  start_core
  timeout 180 "$swarmsim" evo.xml --ros --quiet --output via_ros >swarmsim.log 2>&1 &
  sim=$!
  timeout 180 "$robot" evo.xml --sim-time --output robot_out || fail "annevo-robot exited $?"
  wait $sim || fail "swarmsim --ros exited $?: $(cat swarmsim.log)"
  python3 - in_sim/avoider robot_out/avoider <<'PY' || fail "fitness logs differ"
import csv, sys
for log in ("evaluations.csv", "generations.csv"):
    a = list(csv.DictReader(open(sys.argv[1] + "/" + log))); b = list(csv.DictReader(open(sys.argv[2] + "/" + log)))
    assert len(a) == len(b) and len(a) > 0, (log, len(a), len(b))
    assert a[0].keys() == b[0].keys(), log
    for x, y in zip(a, b):
        assert (x["robot"], x.get("evaluation"), x["generation"]) == (y["robot"], y.get("evaluation"), y["generation"])
ev_a = list(csv.DictReader(open(sys.argv[1] + "/evaluations.csv")))
ev_b = list(csv.DictReader(open(sys.argv[2] + "/evaluations.csv")))
assert len(ev_a) == 40, len(ev_a)
# The first generation (10 evaluations, 50 s) scores the same within 1e-6.
diff = max(abs(float(x["fitness"]) - float(y["fitness"])) for x, y in zip(ev_a[:10], ev_b[:10]))
print("evaluations", len(ev_a), "first generation: largest fitness difference", diff)
assert diff <= 1e-6, diff
PY
  ;;
stale | wrong_type)
  watch_file 30
  start_core
  args=()
  [ "$case_" = stale ] && args=(--stale-after 2)
  [ "$case_" = wrong_type ] && args=(--wrong-type)
  timeout 60 "$fake" r0 8 "${args[@]}" >fake.out 2>fake.err &
  fakepid=$!
  set +e
  timeout 60 "$robot" watch.xml --sim-time --wait 3 >robot.out 2>robot.err
  rc=$?
  set -e
  wait $fakepid || fail "fake_robot exited $?: $(cat fake.err)"
  cat robot.err
  [ $rc -eq 4 ] || fail "annevo-robot exited $rc, expected 4 (link fault)"
  if [ "$case_" = stale ]; then
    grep -q "stale data" robot.err || fail "no stale-data message"
  else
    grep -q "/r0/proximity3 has type std_msgs/String; expected sensor_msgs/Range" robot.err || fail "no wrong-type message"
  fi
  grep -q "wheels stopped" robot.err || fail "no wheels-stopped message"
  read -r _ n _ nonzero _ lin ang <fake.out
  echo "fake robot: $n commands, $nonzero moving, last $lin $ang"
  [ "$lin" = 0 ] && [ "$ang" = 0 ] || fail "the last command moved the wheels ($lin, $ang)"
  if [ "$case_" = stale ]; then [ "$nonzero" -gt 0 ] || fail "the robot never drove before the fault"; fi
  ;;
dead_master)
  watch_file 60
  start_core
  timeout 60 "$fake" r0 40 >fake.out 2>fake.err &
  fakepid=$!
  timeout 60 "$robot" watch.xml --sim-time >robot.out 2>robot.err &
  rob=$!
  sleep 3
  kill -TERM -- "-$core"
  killed=$(date +%s.%N)
  set +e
  wait $rob
  rc=$?
  set -e
  took=$(python3 -c "import time; print(round(time.time() - $killed, 2))")
  wait $fakepid || fail "fake_robot exited $?: $(cat fake.err)"
  cat robot.err
  echo "annevo-robot ended $took s after the master died"
  [ $rc -eq 4 ] || fail "annevo-robot exited $rc, expected 4 (link fault)"
  grep -q "ROS master at .* does not answer; wheels stopped" robot.err || fail "no dead-master message"
  python3 -c "import sys; sys.exit(0 if $took < 10 else 1)" || fail "took $took s to notice"
  # The robot drove before, and the last command (over the connection that
  # outlives the master) stopped its wheels.
  read -r _ n _ nonzero _ lin ang <fake.out
  echo "fake robot: $n commands, $nonzero moving, last $lin $ang"
  [ "$nonzero" -gt 0 ] || fail "the robot never drove before the fault"
  [ "$lin" = 0 ] && [ "$ang" = 0 ] || fail "the last command moved the wheels ($lin, $ang)"
  ;;
*)
  fail "unknown case"
  ;;
esac
echo "PASS ($case_)"
