"""The command line interface `pdnn-circuit`: one module per command group over cli.common."""
