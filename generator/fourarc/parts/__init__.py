"""Parts: each printable part as a small CSG description (pure data) built from a Design."""
