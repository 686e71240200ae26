"""Suite-wide test settings (every test directory is below this file).

Hypothesis runs derandomised by default: each property test draws the same examples on every
run of the same code, so CI checks exactly what a developer checked, and a counterexample found
once is a reproducible failure, never a flake of one CI run. `CCAV_HYPOTHESIS_PROFILE=explore
./ccav test` draws fresh random examples to look for new counterexamples; one found that way becomes
an explicit ``@example`` of its test.
"""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("ccav", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("CCAV_HYPOTHESIS_PROFILE", "ccav"))
