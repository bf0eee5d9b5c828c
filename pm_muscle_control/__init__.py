"""Robust-control toolkit, control laws and the controller node."""
