"""What a run is made of: the config schema, materials, gait cycles and their splines, and
the derived constants and parameter vector the compiled core takes."""
