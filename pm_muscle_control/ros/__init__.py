"""The ``controller`` node and its real-time helper."""
