#!/usr/bin/env bash
# Installs the Debian packages ib2c's tools and tests use, when they are missing.
#   dot (graphviz)  activity-graph drawings
#   clang++         second compiler for the generated C++ (tests skip it when absent)
#   cmake, g++      building generated C++ controllers
#   chromium        the browser the monitor page's tests drive through Playwright
#   arm-none-eabi-* cross-building generated controllers for Cortex-M (newlib, its libstdc++)
#   avr-gcc         cross-building them for AVR (avr-libc)
#   simavr          running AVR builds on an emulated ATmega2560
#   qemu-system-arm running Cortex-M builds on an emulated board
set -euo pipefail

need=()
command -v dot >/dev/null 2>&1 || need+=(graphviz)
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v cmake >/dev/null 2>&1 || need+=(cmake)
command -v clang++ >/dev/null 2>&1 || need+=(clang)
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
command -v chromium >/dev/null 2>&1 || need+=(chromium)
command -v arm-none-eabi-g++ >/dev/null 2>&1 || need+=(gcc-arm-none-eabi)
[ -e /usr/lib/arm-none-eabi/newlib/libc.a ] || need+=(libnewlib-arm-none-eabi)
[ -d /usr/include/newlib/c++ ] || need+=(libstdc++-arm-none-eabi-newlib)
command -v avr-gcc >/dev/null 2>&1 || need+=(gcc-avr)
[ -d /usr/lib/avr/include ] || need+=(avr-libc)
command -v simavr >/dev/null 2>&1 || need+=(simavr)
command -v qemu-system-arm >/dev/null 2>&1 || need+=(qemu-system-arm)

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
