"""Output writers: one module per command, plus the shared rendering."""
