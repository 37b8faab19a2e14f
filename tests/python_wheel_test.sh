#!/usr/bin/env bash
# The Python package as a wheel: the build's pomcpe_python_wheel target
# writes it (offline, setuptools and wheel from Debian), and from the wheel
# alone, in an environment that holds nothing else, pomcpe imports with its
# stubs and its version, names its dependencies, and plays a step against a
# real server on loopback.
#   tests/python_wheel_test.sh BUILD_DIR
set -euo pipefail
build_dir=$1
bin=$build_dir/bin
. "$(dirname "$0")/server_lib.sh"
rm -rf "$build_dir/python/dist"
cmake --build "$build_dir" --target pomcpe_python_wheel >"$tmp/wheel.log" 2>&1 ||
  fail "pomcpe_python_wheel: $(cat "$tmp/wheel.log")"
wheel=$(ls "$build_dir"/python/dist/pomcpe-3.1.0-py3-none-any.whl) || fail "no wheel: $(cat "$tmp/wheel.log")"
start_server --session_store=memory
out=$(cd "$tmp" && env -i PATH=/usr/bin:/bin /usr/bin/python3 - "$wheel" "$address" <<'PY'
import sys, zipfile
wheel, address = sys.argv[1:]
names = zipfile.ZipFile(wheel).namelist()
for want in ("pomcpe/__init__.py", "pomcpe/client.py", "pomcpe/v1/planner_service_pb2.py",
             "pomcpe/v1/planner_service_pb2_grpc.py"):
    assert want in names, (want, names)
metadata = zipfile.ZipFile(wheel).read("pomcpe-3.1.0.dist-info/METADATA").decode()
assert "Requires-Dist: grpcio" in metadata and "Requires-Dist: protobuf" in metadata, metadata
sys.path.insert(0, wheel)
import pomcpe
assert pomcpe.__version__ == "3.1.0", pomcpe.__version__
assert pomcpe.__file__.startswith(wheel), pomcpe.__file__
client = pomcpe.PomcpeClient(address, timeout_s=30)
session = client.create_session("tiger", seed=2)
plan = client.plan(session.session_id, max_simulations=200)
step = client.advance(session.session_id, "listen", "tiger_left")
client.delete_session(session.session_id)
print("planned", plan.best_action_name, "steps", step.steps)
PY
) || fail "the wheel: $out"
grep -q '^planned .* steps 1$' <<<"$out" || fail "the wheel's client: $out"
stop_server
echo "PASS: $out"
