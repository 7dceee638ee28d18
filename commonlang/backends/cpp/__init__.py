"""The C++ back end (Arduino sketches)."""
