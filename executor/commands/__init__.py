"""``foon`` subcommands that live with the executor (run, replay, diff, audit, regress)."""
