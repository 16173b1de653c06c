"""Shared plumbing: errors that name the parameter, atomic file writing, the memory budget.

Imports nothing of squeaklab outside this folder."""
