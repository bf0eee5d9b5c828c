"""The pm-muscle command line: its commands, their arguments, and what fit prints and draws."""
