"""attention4d from Python: map the gaze of eye-tracking glasses onto a changing 3D world.

The same C++ library as the `a4d` command line (nothing is re-implemented here: this package
converts arguments and results). What a researcher needs:

    inspect(folder)                         what a recording holds (a4d inspect --json's keys)
    process(recording, map, out, ...)       the whole pipeline in-process (a4d process)
    read_gaze_hits(out), read_fixations(out), read_aoi_metrics(out), read_trajectory(path)
                                            its tables as pandas DataFrames
    render(map, pose, intrinsics, size)     the ID pass headless: numpy arrays
    Renderer(map)                           the same, keeping the device and the map loaded
    gaze_hits(map, poses, pixels, camera)   gaze rays looked up in a map, for your own tracking
    synth(out, ...), evaluate(result, truth) recordings with known truth and their scores
    study_run(study, out), study_aggregate(study, out), read_study(out)
                                            a study of many participants (a4d study) and its
                                            group tables
    read_joint(OUT/joint/ID)                a joint recording's wearers, social tables, and each
                                            wearer's gaze and path on the joint clock
    write_report(out)                       report.html again (a4d report)

Errors of the library (a bad file: its name and line; a bad option) raise attention4d.Error.
docs/python.md has an example and the details.
"""

import os

import numpy as np
import pandas as pd

from . import _attention4d
from ._attention4d import Error, id_colours
from .study import JointResults, StudyResults, read_joint, read_study, study_aggregate, study_run, write_report
from .tables import read_aoi_metrics, read_fixations, read_gaze_hits, read_trajectory

__all__ = ["Error", "JointResults", "Renderer", "StudyResults", "Summary", "evaluate", "gaze_hits", "id_colours", "inspect", "process", "read_aoi_metrics",
           "read_fixations", "read_gaze_hits", "read_joint", "read_study", "read_trajectory", "render", "study_aggregate", "study_run", "synth",
           "write_report"]


class Summary(dict):
    """summary.json of a run (docs/outputs.md): a dict whose keys are also attributes
    (summary.tracked_frames, summary["gaze_rows_by_status"])."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def inspect(folder, camera=None):
    """What a recording folder holds: format, duration, scene frames, gaze samples by validity,
    IMU samples, the camera model, its files and warnings — the same keys and values as
    `a4d inspect --json [--camera FILE]`; `camera` is a scene camera calibration file (a JSON
    camera matrix and distortion, or Pupil's .intrinsics) in place of the folder's. Raises
    attention4d.Error naming the folder or file it cannot read."""
    return _attention4d.inspect(os.fspath(folder), "" if camera is None else os.fspath(camera))


def _pose_text(pose):
    if isinstance(pose, str):
        return pose
    return _attention4d.pose_text(np.asarray(pose, dtype=float))


def _option_arguments(options):
    arguments = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if isinstance(value, bool):
            if value:
                arguments.append(flag)  # a flag: --quiet, --no-imu, --no-overlay, --resume
            continue
        if isinstance(value, (list, tuple, np.ndarray)):
            value = " ".join(repr(float(v)) for v in value)  # --gravity [x, y, z]
        arguments += [flag, str(value)]
    return arguments


def process(recording, map, out, objects=None, initial_pose=None, progress=None, **options):
    """Runs the pipeline of `a4d process` in-process and returns its Summary (summary.json).

    recording    a Tobii Pro Glasses 3 folder or a Pupil Cloud export
    map          the map: a glTF file, or "demo" for the bundled room
    out          the output folder (gaze_hits.csv, fixations.csv, aoi_metrics.csv, trajectory.tum,
                 attention/, overlay.mp4, summary.json, …: docs/outputs.md)
    objects      objects.json: the objects and people in the scene
    initial_pose camera → world at the first frame: [tx, ty, tz, qx, qy, qz, qw], a 4x4 matrix or
                 "tx ty tz qx qy qz qw" (none: from anchor tags in `objects`)
    progress     called as progress(stage, done, total) while it runs ("frames": frames of the
                 video's count, "gaze": samples of an estimate), on the calling thread
    **options    every other option of `a4d process` under its long name, dashes as underscores:
                 tracking_width=320, localizer="features", no_imu=True, hint_radius=0.5,
                 gravity=[0, -9.81, 0], quiet=False (default True: no console output), …

    The GIL is released while it works. Ctrl-C (KeyboardInterrupt) stops it as on the command
    line — the outputs hold what was processed and summary.json says where it stopped — and is
    raised when they are written. Bad input raises attention4d.Error naming the file (and line)
    or the option; an unknown option names itself too.
    """
    options.setdefault("quiet", True)
    arguments = ["--recording", os.fspath(recording), "--map", os.fspath(map), "--out", os.fspath(out)]
    if objects is not None:
        arguments += ["--objects", os.fspath(objects)]
    if initial_pose is not None:
        arguments += ["--initial-pose", _pose_text(initial_pose)]
    arguments += _option_arguments(options)
    return Summary(_attention4d.process(arguments, progress))


class Renderer:
    """The ID pass on a map of its own, kept loaded between renders (see render())."""

    def __init__(self, map):
        self._renderer = _attention4d.Renderer(os.fspath(map))

    def render(self, pose, intrinsics, size, near=0.05, colour=True):
        """The map from `pose` (camera → world: [tx, ty, tz, qx, qy, qz, qw] or a 4x4 matrix, OpenCV
        camera axes) with pinhole `intrinsics` [fx, fy, cx, cy] at `size` (width, height): a dict of
        height × width numpy arrays — texel, object, primitive (uint32; 0xFFFFFFFF where nothing
        was drawn), category (uint8), depth (float32 camera-frame z in metres, inf where nothing),
        and with `colour` colour (uint8 RGBA, height × width × 4). The arrays own the memory the
        engine read back into (no copy)."""
        return self._renderer.render(np.asarray(pose, dtype=float), [float(k) for k in intrinsics], tuple(int(s) for s in size),
                                     float(near), bool(colour))

    def gaze_hits(self, poses, pixels, camera):
        """Looks up gaze rays: one per row of `poses` (N x 7 or N x 4 x 4, camera → world) and
        `pixels` (N x 2, in the distorted scene image; NaN: no gaze) through `camera` (a dict
        with fx, fy, cx, cy, width, height and optionally skew and distortion: inspect()'s
        "camera" is one). A DataFrame with a row per ray: status (categorical), object_id,
        category, part, primitive, source_triangle, texel, world_x_m … world_z_m, distance_m
        (ids and points only where the status is hit)."""
        columns = self._renderer.gaze_hits(np.asarray(poses, dtype=float), np.asarray(pixels, dtype=float), dict(camera))
        table = pd.DataFrame(columns)
        table["status"] = table["status"].astype(pd.CategoricalDtype(_attention4d.gaze_statuses()))
        hit = table["status"] == "hit"
        for name in ("object_id", "category", "part", "primitive", "source_triangle", "texel"):
            table[name] = table[name].astype("UInt32").where(hit)
        for name in ("world_x_m", "world_y_m", "world_z_m", "distance_m"):
            table[name] = table[name].where(hit)
        return table


def render(map, pose, intrinsics, size, near=0.05, colour=True):
    """The ID pass headless, once: Renderer(map).render(pose, intrinsics, size, near, colour)."""
    return Renderer(map).render(pose, intrinsics, size, near, colour)


def gaze_hits(map, poses, gaze_pixels, camera):
    """Gaze rays looked up in a map for your own tracking: Renderer(map).gaze_hits(...)."""
    return Renderer(map).gaze_hits(poses, gaze_pixels, camera)


def synth(out, scenario="walk", duration=10.0, size=(1920, 1080), seed=1, fps=25.0, gaze_hz=100.0, imu_hz=100.0, gaze_noise_deg=0.5,
          gaze_bias_deg=0.0, motion_blur_ms=8.0, person=None, codec="h264", b_frames=None, map_gap=False):
    """A synthetic recording with known truth, as `a4d synth` writes it (a Tobii Pro Glasses 3
    folder with map.glb, objects.json and truth/): scenario is one of static-walk,
    dynamic-still-1.0 … 2.5, dynamic-follow, walk, demo, tracking-loss, field, two-wearers (two
    recordings OUT/A and OUT/B of one world, OUT/study.json with their joint recording, the
    returned figures A's); person "figure" or a
    skinned glTF walking in the scene; codec "h264" (with b_frames B-frames, 3 unless given) or
    "mpeg4"; map_gap: map.glb as a scan of the world (truth/world.glb). Returns the counts and the
    first frame's pose."""
    return _attention4d.synth(os.fspath(out), scenario, float(duration), int(size[0]), int(size[1]), int(seed), float(fps), float(gaze_hz),
                              float(imu_hz), float(gaze_noise_deg), float(gaze_bias_deg), float(motion_blur_ms),
                              "" if person is None else os.fspath(person), codec, -1 if b_frames is None else int(b_frames), bool(map_gap))


def evaluate(result, truth):
    """A run's outputs (`result`, a4d process's out folder) against a synthetic recording's truth
    (`truth`, its folder): the dict `a4d eval --json` prints — gaze APE and ATE per object and
    against the floor, hit accuracy, camera ATE and RPE."""
    return _attention4d.evaluate(os.fspath(result), os.fspath(truth))
