"""colc's shipped robot library: the robot kind and robot configuration files
(`*.xml`) next to this file. colc finds it, like any other robot library, through
its `colc.robots` entry point (pyproject.toml; docs/robots.md)."""
