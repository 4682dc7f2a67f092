"""One module per ``clt`` subcommand; each has ``register(subparsers)``."""
