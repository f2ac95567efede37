"""Regenerate the golden values of the quick run (tests/golden/quick_run.json).

Run from the project root after a deliberate change of the physics or the defaults:

    python tests/golden/regenerate.py

and say in the commit message why the numbers moved.
"""

import json
import sys
import tempfile
from pathlib import Path

from mrcal.cli import main

HERE = Path(__file__).parent


def golden_values(run_folder):
    """The pinned numbers of a quick run folder: X1, X2, critical speeds."""
    calibration = json.loads((run_folder / "calibrate" / "calibration.json").read_text())
    critical = json.loads((run_folder / "campbell" / "critical_speeds.json").read_text())
    return {
        "X1_A_per_T": calibration["X1"],
        "X2_A_per_T_m": calibration["X2"],
        "forward_critical_rad_per_s": critical["forward_rad_per_s"],
        "backward_critical_rad_per_s": critical["backward_rad_per_s"],
        "locked_forward_critical_rad_per_s": critical["locked_forward_rad_per_s"],
    }


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        status = main(["run", "--quick", "-q", "--out", str(out)])
        if status:
            sys.exit(status)
        values = golden_values(out)
    (HERE / "quick_run.json").write_text(json.dumps(values, indent=2) + "\n")
    print(json.dumps(values, indent=2))
