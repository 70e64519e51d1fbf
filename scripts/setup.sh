#!/usr/bin/env bash
# One-command set-up on a fresh machine, idempotent: creates .venv with the machine's
# python3, installs the pinned requirements.txt, builds the workspace with colcon into
# install/. Each step is skipped when its inputs have not changed since it last succeeded.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
python=${PYTHON:-python3}

step() { printf '[setup] %s\n' "$*"; }

if ! "$python" -c 'import sys; sys.exit(sys.version_info[:2] < (3, 10))' 2>/dev/null; then
  echo "[setup] need Python >= 3.10 as '$python' (set PYTHON=...)" >&2
  exit 1
fi
if [ ! -x .venv/bin/python ]; then
  step "creating .venv with $("$python" --version)"
  if ! "$python" -m venv .venv; then
    if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
      step "installing python3-venv with apt"
      apt-get update -qq && apt-get install -y -qq python3-venv
      "$python" -m venv .venv
    else
      echo "[setup] '$python -m venv' failed; install python3-venv" >&2
      exit 1
    fi
  fi
fi

# The console's browser tests drive Debian's chromium (Playwright's own download is not
# used); installed here when missing.
if ! command -v chromium >/dev/null; then
  if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
    step "installing chromium with apt (for the console's browser tests)"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium \
      fonts-dejavu-core >/dev/null
  else
    echo "[setup] warning: no chromium; install Debian's chromium for the console tests" >&2
  fi
fi

req_hash=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ "$(cat .venv/.requirements.sha256 2>/dev/null)" != "$req_hash" ]; then
  step "installing requirements.txt into .venv"
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
  echo "$req_hash" > .venv/.requirements.sha256
else
  step "requirements unchanged"
fi

src_hash=$( (find src config -type f ! -path '*/__pycache__/*' ! -name '*.pyc' -print0 \
  | sort -z | xargs -0 sha256sum; sha256sum colcon.meta) | sha256sum | cut -d' ' -f1)
if [ "$(cat install/.sources.sha256 2>/dev/null)" != "$src_hash" ]; then
  step "building the workspace (colcon)"
  mkdir -p log
  (
    # shellcheck disable=SC1091
    source .venv/bin/activate
    colcon --log-base log build --base-paths src --build-base build --install-base install \
      --metas colcon.meta --event-handlers console_cohesion- status- summary+ \
      > log/colcon-build.txt 2>&1 || { cat log/colcon-build.txt >&2; exit 1; }
  )
  echo "$src_hash" > install/.sources.sha256
else
  step "workspace unchanged"
fi
step "ready: source scripts/env.sh"
