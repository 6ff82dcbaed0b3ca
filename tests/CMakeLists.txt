# tests/: see DESIGN.md.
