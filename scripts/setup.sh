#!/usr/bin/env bash
# One idempotent set-up: venv with pinned wheels, then colcon build. A re-run with nothing changed is a no-op.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
PYTHON="${PYTHON:-python3.11}"
command -v "$PYTHON" >/dev/null || PYTHON=python3
quiet_pip() { grep -v "is ignored: it is neither a file nor a directory" || true; }

req_hash="$(cat requirements.txt constraints.txt 2>/dev/null | sha256sum | cut -c1-16)"
if [ ! -f .venv/.requirements-"$req_hash" ]; then
  echo "setup: creating venv .venv (pinned wheels from requirements.txt)"
  [ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
  .venv/bin/python -m pip install -q --upgrade pip==26.3 2>&1 | quiet_pip
  cons=(); [ -f constraints.txt ] && cons=(-c constraints.txt)
  .venv/bin/python -m pip install -q -r requirements.txt "${cons[@]}" 2>&1 | quiet_pip
  .venv/bin/python -c "import rclpy, rosbags, can, cantools, scipy, matplotlib" \
    || { echo "setup: the venv does not import its packages" >&2; exit 1; }
  rm -f .venv/.requirements-*
  touch .venv/.requirements-"$req_hash"
fi

# config/'s file names too: brake_bench installs config/ to its share directory (symlinks of each file).
src_hash="$({ find src -type f \( -name package.xml -o -name CMakeLists.txt -o -name setup.py -o -name setup.cfg \
  -o -name '*.msg' -o -name '*.srv' -o -name __init__.py \) -print0 | sort -z | xargs -0 sha256sum
  find config -type f | sort; } | sha256sum | cut -c1-16)"
if [ ! -f install/.build-"$src_hash" ]; then
  echo "setup: colcon build (src/)"
  mkdir -p log
  # shellcheck disable=SC1091
  source scripts/env.sh
  colcon build --base-paths src --symlink-install --event-handlers console_direct- \
    --cmake-args -DPython3_EXECUTABLE="$root/.venv/bin/python" -DBUILD_TESTING=OFF \
    > log/colcon-build.txt 2>&1 || { tail -n 60 log/colcon-build.txt >&2; echo "setup: colcon build failed (log/colcon-build.txt)" >&2; exit 1; }
  rm -f install/.build-*
  touch install/.build-"$src_hash"
fi
echo "setup: ready (source scripts/env.sh, or use scripts/brake-bench)"
