"""The strip-averaged kernel table: direct kernel, spec, build."""
