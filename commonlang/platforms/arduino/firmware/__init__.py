"""Building Arduino firmware: sketch folder -> .elf/.hex with the real Arduino core
and avr-gcc (avr_compile.py), the core cache, size report and board profiles."""
