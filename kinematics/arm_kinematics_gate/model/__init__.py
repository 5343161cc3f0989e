"""The arm's model: spec types, their reviewed TOML form, extraction from MuJoCo, and diffs."""
