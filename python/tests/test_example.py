"""The Dataset/collate example runs (plain numpy; torch only when installed)."""

import subprocess
import sys

from conftest import SOURCE_DIR


def test_dataset_collate_example_runs():
    result = subprocess.run([sys.executable, "python/examples/dataset_collate.py", "--n", "2",
                             "--batch", "2", "--max-examples", "3"], cwd=SOURCE_DIR,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    batches = [line for line in lines if line.startswith("batch ")]
    assert len(batches) == 2, result.stdout  # 3 examples in batches of 2
    # Recordings of 3 or 4 states: at most 2 augmentations x 3 transitions x 2 recordings.
    for line in batches:
        count = int(line.split("rope (")[1].split(",")[0])
        assert 0 <= count <= 12, line
        assert f"rope ({count}, 25, 3), action ({count}, 2, 3), next_rope ({count}, 25, 3)" in line
        assert f"joints ({count}, 14)" in line
