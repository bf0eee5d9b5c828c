"""The error of the identification cores (no ROS)."""


class FitError(ValueError):
    """Data that cannot give a model, or a fit that failed, with the reason."""
