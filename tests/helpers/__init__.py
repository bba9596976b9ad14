"""Importable test helpers (one module per area; never imported from a conftest)."""
