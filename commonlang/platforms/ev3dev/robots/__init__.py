"""The EV3 platform's robot library: the LEGO EV3 kind and configuration (`*.xml`
next to this file), found through its `colc.robots` entry point (docs/robots.md)."""
