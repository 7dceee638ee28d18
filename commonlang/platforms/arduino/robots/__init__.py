"""The Arduino platform's robot library: the Shield-Bot kinds and configurations
(`*.xml` next to this file), found through its `colc.robots` entry point like any
other library (pyproject.toml; docs/robots.md)."""
