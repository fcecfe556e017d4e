"""Parameters: the schema (single source of truth) and config reading."""
