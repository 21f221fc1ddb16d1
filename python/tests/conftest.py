"""Shared by the Python tests: the real data folder, the a4d command, small synthetic recordings."""

import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("A4D_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def data_path(relative):
    """A file or folder of the real data (A4D_DATA_DIR, else ../shared/data beside the checkout);
    the test is skipped where it is absent — failed under CI=true, where it must be there."""
    folder = os.environ.get("A4D_DATA_DIR", os.path.join(SOURCE_DIR, "..", "shared", "data"))
    path = os.path.join(folder, relative)
    if not os.path.exists(path):
        message = f"real data not found: ../shared/data/{relative} (set A4D_DATA_DIR to the data folder)"
        if os.environ.get("CI") == "true":
            pytest.fail(message + " (CI=true: the data must be there)")
        pytest.skip(message)
    return path


def run_a4d(*arguments):
    """build/a4d with these arguments: its exit code and stdout."""
    command = os.environ.get("A4D_CLI", os.path.join(SOURCE_DIR, "build", "a4d"))
    done = subprocess.run([command, *arguments], capture_output=True, text=True, check=False)
    return done.returncode, done.stdout


def a4d_json(*arguments):
    code, out = run_a4d(*arguments)
    assert code == 0, out
    return json.loads(out)


@pytest.fixture(scope="session")
def static_walk(tmp_path_factory):
    """A 2 s static-walk recording at 480x270 with its truth (shared by the tests that read one)."""
    import attention4d

    folder = tmp_path_factory.mktemp("static_walk") / "recording"
    # mpeg4: no B-frames, whose last frames' times OpenCV gives as 0 until the reader takes the
    # container's timestamps.
    made = attention4d.synth(folder, scenario="static-walk", duration=2.0, size=(480, 270), codec="mpeg4")
    return folder, made
