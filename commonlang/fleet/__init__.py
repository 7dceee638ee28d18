"""A real fleet: several robots, each with its own script, port or host, and the
broker they share, described in one TOML file (fleet_file.py) and built, flashed,
deployed and watched together by `colc fleet` (cli/fleet.py; docs/fleet-real.md)."""
