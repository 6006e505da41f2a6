"""Balance and control of front- and rear-steered bicycles (Coller (2025))."""
