#!/usr/bin/env bash
# Installs the real toolchains the tests drive (Debian 12): avr-gcc with Debian's
# Arduino core, simavr, avrdude, mosquitto, the ssh client (EV3 deployment) and
# server (the fleet tests deploy to a local sshd), chromium (the studio's browser
# tests), QEMU's ARM system emulator and Debian's MicroPython firmware for the BBC
# micro:bit (the micro:bit plug-in's tests run programs on it). Safe to run again.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends \
    gcc-avr avr-libc binutils-avr arduino-core-avr simavr libsimavr-dev avrdude \
    mosquitto mosquitto-clients libmosquitto-dev g++ openssh-client openssh-server \
    chromium qemu-system-arm firmware-microbit-micropython >/dev/null
