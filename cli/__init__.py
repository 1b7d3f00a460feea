"""Command-line interfaces (installed as ``playful.cli``): ``playc`` and ``playful``."""
