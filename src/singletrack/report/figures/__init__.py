"""Figures, one module per capability; they read result objects and compute no physics."""
