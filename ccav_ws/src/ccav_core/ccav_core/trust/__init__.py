"""Untrusted input: validation of every message, application-level authentication."""
