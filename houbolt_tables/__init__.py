"""houbolt-tables runtime."""
