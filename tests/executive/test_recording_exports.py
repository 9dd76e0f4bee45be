"""executive.recording's names, imported on first use, are the ones it exports."""

from __future__ import annotations

import importlib
import subprocess
import sys

from executive import recording


def test_every_exported_name_has_a_source_module_and_resolves() -> None:
    assert set(recording._SOURCE) == set(recording.__all__)
    for name, module in recording._SOURCE.items():
        source = importlib.import_module(f"executive.recording.{module}")
        assert getattr(recording, name) is getattr(source, name)


def test_a_trial_record_does_not_load_rerun() -> None:
    # In a fresh process: the trial's record (and a campaign worker) imports the
    # recording package without Rerun, which only a run writing a recording needs.
    code = (
        "import sys, executive.trial.record, executive.campaign.worker; "
        "print('rerun' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "False"
