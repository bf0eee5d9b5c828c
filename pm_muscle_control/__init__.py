"""Robust control: the toolkit and laws, the controller file and the controller node."""
