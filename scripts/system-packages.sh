#!/usr/bin/env bash
# Installs the Debian packages ib2c's tools and tests use, when they are missing.
#   dot (graphviz)  activity-graph drawings
#   clang++         second compiler for the generated C++ (tests skip it when absent)
#   cmake, g++      building generated C++ controllers
#   chromium        the browser the monitor page's tests drive through Playwright
set -euo pipefail

need=()
command -v dot >/dev/null 2>&1 || need+=(graphviz)
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v cmake >/dev/null 2>&1 || need+=(cmake)
command -v clang++ >/dev/null 2>&1 || need+=(clang)
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
command -v chromium >/dev/null 2>&1 || need+=(chromium)

if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=sudo
  else
    echo "ib2c: please install: ${need[*]} (apt-get install ${need[*]})" >&2
    exit 0
  fi
else
  SUDO=
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "ib2c: not a Debian system; please install: ${need[*]}" >&2
  exit 0
fi
echo "ib2c: installing system packages: ${need[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
