"""The squeaklab command line (installed as ``squeaklab.cli``). It parses, calls the
library and prints; anything a notebook user would also need lives in ``squeaklab``."""
