"""The example in docs/wholebody.md runs and reaches its goal."""

from __future__ import annotations

import re
import subprocess
import sys

from common import REPO_ROOT


def test_wholebody_doc_example_runs() -> None:
    text = (REPO_ROOT / "docs" / "wholebody.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S)
    assert code is not None
    result = subprocess.run(
        [sys.executable, "-c", code.group(1)],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.count("succeeded") == 2, result.stdout
