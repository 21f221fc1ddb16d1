"""The output tables of a4d process as pandas DataFrames with documented dtypes.

Times and coordinates are float64; ids are nullable integers (pandas' UInt32/Int64: empty where
the row has none, e.g. a sample that hit nothing); statuses and categories are categoricals over
every value the library can write (so that counts include the zeros); names are strings.
The columns and their units are docs/outputs.md's.
"""

import os

import pandas as pd

from . import _attention4d


def _categorical(values):
    return pd.CategoricalDtype(categories=list(values), ordered=False)


def _gaze_hit_dtypes():
    ids = {name: "UInt32" for name in ("object_id", "part", "primitive", "source_triangle", "texel")}
    floats = {name: "float64" for name in ("time_s", "gaze_x_px", "gaze_y_px", "world_x_m", "world_y_m", "world_z_m",
                                             "model_x_m", "model_y_m", "model_z_m", "distance_m")}
    return {**ids, **floats,
            "status": _categorical(_attention4d.gaze_statuses()),
            "pose_source": _categorical(_attention4d.pose_sources()),
            "object_pose_source": _categorical(_attention4d.object_pose_sources()),
            "object": "string", "aoi": "string", "category": "string", "absent_wearers": "string"}


def _read(path, dtypes):
    if not os.path.isfile(path):
        raise _attention4d.Error(f"{path}: no such file (is it the output folder of a4d process?)")
    # Text first, then each column to its dtype: nullable integers need the empty cells kept empty.
    table = pd.read_csv(path, dtype=str, keep_default_na=False, na_values=[""])
    for column, dtype in dtypes.items():
        if column in table.columns:
            table[column] = pd.to_numeric(table[column]).astype(dtype) if dtype in ("UInt32", "Int64", "float64") \
                else table[column].astype(dtype)
    return table


def read_gaze_hits(out):
    """gaze_hits.csv of the output folder `out`: one row per gaze sample, in the stream's order.

    Columns: time_s, gaze_x_px, gaze_y_px (float64); status, pose_source (categorical); object_id,
    part, primitive, source_triangle, texel (UInt32, empty unless hit); object, category, aoi
    (string); world_x_m … model_z_m, distance_m (float64, NaN unless hit); object_pose_source
    (categorical: how the hit object's pose was known — measured, interpolated, held, predicted,
    stream, fixed, animation, joints; NaN unless an object was hit).
    """
    return _read(os.path.join(out, "gaze_hits.csv"), _gaze_hit_dtypes())


def read_fixations(out):
    """fixations.csv of `out`: one row per fixation (I-VT on world-frame gaze directions).

    Columns: fixation_id (Int64); start_s, end_s, duration_ms, dir_x … dir_z, dispersion_deg,
    point_x_m … point_z_m (float64); status (categorical: hit, miss); object_id (UInt32); object, aoi
    (string).
    """
    return _read(os.path.join(out, "fixations.csv"), _fixation_dtypes())


def _fixation_dtypes():
    floats = {name: "float64" for name in ("start_s", "end_s", "duration_ms", "dir_x", "dir_y", "dir_z", "dispersion_deg",
                                             "point_x_m", "point_y_m", "point_z_m")}
    return {**floats, "fixation_id": "Int64", "object_id": "UInt32", "status": _categorical(["hit", "miss"]), "object": "string",
            "aoi": "string"}


def read_aoi_metrics(out):
    """aoi_metrics.csv of `out`: per object and AOI ("*": the whole object), the AOI metrics.

    Columns: object_id (UInt32); object, aoi (string); time_to_first_fixation_ms,
    first_fixation_duration_ms, total_fixation_duration_ms, average_fixation_duration_ms,
    total_visit_duration_ms, percent_time_seen (float64, NaN where never fixated); fixation_count,
    visits, revisits (Int64).
    """
    return _read(os.path.join(out, "aoi_metrics.csv"), _aoi_metric_dtypes())


def _aoi_metric_dtypes():
    floats = {name: "float64" for name in ("time_to_first_fixation_ms", "first_fixation_duration_ms", "total_fixation_duration_ms",
                                             "average_fixation_duration_ms", "total_visit_duration_ms", "percent_time_seen")}
    counts = {name: "Int64" for name in ("fixation_count", "visits", "revisits")}
    return {**floats, **counts, "object_id": "UInt32", "object": "string", "aoi": "string"}


def read_trajectory(path):
    """A TUM trajectory (trajectory.tum, trajectory_imu.tum, a synth's truth): time_s and the
    camera → world pose tx, ty, tz (metres), qx, qy, qz, qw, all float64."""
    return pd.DataFrame(_attention4d.trajectory_columns(os.fspath(path)))
