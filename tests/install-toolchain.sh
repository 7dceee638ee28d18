#!/usr/bin/env bash
# Installs the real toolchains the tests drive (Debian 12): avr-gcc with Debian's
# Arduino core, simavr, avrdude, mosquitto, the ssh client (EV3 deployment) and
# server (the fleet tests deploy to a local sshd), chromium (the studio's browser
# tests), QEMU's ARM system emulator and Debian's MicroPython firmware for the BBC
# micro:bit (the micro:bit plug-in's tests run programs on it), and SPIN, the model
# checker colc proves a team's hand-overs with (with gcc for its verifier). Safe to
# run again.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends \
    gcc-avr avr-libc binutils-avr arduino-core-avr simavr libsimavr-dev avrdude \
    mosquitto mosquitto-clients libmosquitto-dev libssl-dev openssl g++ openssh-client openssh-server \
    chromium qemu-system-arm firmware-microbit-micropython spin gcc >/dev/null
# node and npm for the editor's and the studio's npm tests (TextMate tokenizing, the
# VS Code package, the studio's bundle): these machines come with Node.js 20; a
# machine without it gets Debian's
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    $SUDO apt-get install -y -q --no-install-recommends nodejs npm >/dev/null
fi
