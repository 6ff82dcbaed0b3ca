# ingest/: filled by its issue (see DESIGN.md).
