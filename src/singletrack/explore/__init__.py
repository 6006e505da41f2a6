"""The local web app (``singletrack explore``): change a vehicle, watch its stability, balance
and steering torque move.

Presentation only: :mod:`singletrack.explore.model` turns the library's results into the columns
the page draws (no Bokeh there); :mod:`singletrack.explore.app` builds the Bokeh document;
:mod:`singletrack.explore.server` serves it on the loopback interface. Bokeh is imported only
when the app is built or served, so ``import singletrack`` stays light.
"""

from __future__ import annotations

__all__ = ["serve"]


def serve(*args, **kwargs):  # type: ignore[no-untyped-def]
    """Start the explorer (see :func:`singletrack.explore.server.serve`)."""
    from singletrack.explore.server import serve as _serve

    return _serve(*args, **kwargs)
