from granular_cg.cli.main import cli

cli()
