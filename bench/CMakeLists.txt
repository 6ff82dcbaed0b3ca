# bench/: see DESIGN.md.
