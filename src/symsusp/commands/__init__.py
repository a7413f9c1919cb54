"""CLI subcommands, one module per topic; each defines ``register(commands, optimize, chart)``."""
