"""Experiments through the real nodes: a valve step, closed-loop runs, the campaign."""
