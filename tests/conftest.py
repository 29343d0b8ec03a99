"""Test set-up: headless plotting, the repo on sys.path, and the toy experiment families of
tests/toy_family.py registered (before drake_smc.scenario is first imported)."""

import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ["DRAKE_SMC_EXTRA_FAMILIES"] = "tests.toy_family:ToyOscillator,tests.toy_family:ToyConstant"
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))
# Worker processes (spawn, Dask) find tests.toy_family through PYTHONPATH too.
os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH", "")]))
