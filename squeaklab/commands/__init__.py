"""One module per command (simulate, analyze, listen, compare, stability, structure, sweep): each
reads the command's inputs, runs the library and hands the results to ``report`` (or ``sound``)
for the documents; ``cli`` parses the arguments, calls one function here and prints."""
