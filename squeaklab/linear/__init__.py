"""Why and when it squeaks: linear (complex-eigenvalue) stability of steady sliding."""
