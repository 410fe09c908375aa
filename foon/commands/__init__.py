"""One module per ``foon`` subcommand (see ``foon.cli``)."""
