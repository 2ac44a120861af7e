"""Test settings: a non-interactive matplotlib backend for this process only (notebook kernels keep theirs),
and a hypothesis profile sized for a short suite."""

import matplotlib
from hypothesis import settings

matplotlib.use("Agg")

settings.register_profile("robmod", max_examples=150, deadline=None)
settings.load_profile("robmod")
