"""How many examples a property test draws: the full count in CI, a tenth locally.

CI (``CI=true``, as ``.ci/run`` runs) or ``HYPOTHESIS_PROFILE=ci`` gives every property test its full
count; otherwise a tenth (at least 20), so that a local run of the suite stays quick. The counts are
written once, at the test, as the CI count.
"""

from __future__ import annotations

import os

FULL = os.environ.get("CI", "").lower() in ("1", "true") or os.environ.get("HYPOTHESIS_PROFILE") == "ci"


def examples(ci_count: int) -> int:
    """``ci_count`` in CI, a tenth of it (at least 20) locally."""
    return ci_count if FULL else max(20, ci_count // 10)
