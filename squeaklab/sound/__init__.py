"""Sound in and out: reading recorded squeaks, writing listening WAVs of a run."""
