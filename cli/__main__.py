from squeaklab.cli.main import run

run()
