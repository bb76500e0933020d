"""Input files: YAML with positions, pydantic models, the one conversion to a Design."""
