"""Subcommands of ``lucy``: each module exposes ``register(subparsers)``."""

__all__: tuple[str, ...] = ()
