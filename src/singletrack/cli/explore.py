"""CLI verb of the local web app: ``singletrack explore [VEHICLE] [--port N] [--host H]``."""

from __future__ import annotations

from typing import Annotated

import typer

__all__ = ["register"]


def register(app: typer.Typer) -> None:
    @app.command()
    def explore(
        vehicle: Annotated[
            str,
            typer.Argument(help="built-in name (see `vehicles`) or a .toml / *Benchmark.txt file "
                           "to start with"),
        ] = "benchmark",
        port: Annotated[int, typer.Option(help="TCP port to listen on (0: any free port)")] = 5006,
        host: Annotated[
            str,
            typer.Option(help="interface to bind; the default serves this machine only "
                         "(give 0.0.0.0 to serve the network, at your own risk)"),
        ] = "127.0.0.1",
    ) -> None:
        """Interactive explorer in the browser: stability, balance and steady turning of a
        vehicle whose parameters you drag (a local Bokeh server; Ctrl-C stops it)."""
        from singletrack.explore.server import serve

        serve(vehicle, host=host, port=port)
