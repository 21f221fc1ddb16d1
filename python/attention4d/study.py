"""A study (a4d study, docs/study.md) from Python: run it, and read its group outputs as pandas
DataFrames with a participant and a recording column (and one per label of the study file)."""

import json
import os

import pandas as pd

from . import _attention4d
from .tables import _aoi_metric_dtypes, _fixation_dtypes, _gaze_hit_dtypes, _read


def study_run(study, out, only=None, force=False, aggregate=True, quiet=True):
    """Runs `a4d study run STUDY --out OUT` in-process: every recording (or `only`:
    "PARTICIPANT" or "PARTICIPANT/RECORDING") through a4d process, a recording finished before
    with the same inputs and settings not done again, one stopped part-way resumed; then, unless
    `only` is given or `aggregate` is False, the group outputs. Returns a dict: jobs (one per
    recording: participant, recording, state — finished, unchanged, failed, interrupted, not_run —
    error, resumed), failed, interrupted, aggregated. A failing recording does not raise: its
    state says so. Ctrl-C ends the recording being processed as interrupted (resumable) and raises
    KeyboardInterrupt; a bad study file raises attention4d.Error naming the key and participant."""
    return _attention4d.study_run(os.fspath(study), os.fspath(out), only or "", bool(force), bool(aggregate), bool(quiet))


def write_report(out):
    """report.html again from an output folder of process() or study_run() (a4d report OUT):
    the results as one page a browser opens from disk (docs/report.md). Returns its path."""
    return _attention4d.write_report(os.fspath(out))


def study_aggregate(study, out, quiet=True):
    """Runs `a4d study aggregate STUDY --out OUT`: the group outputs from the recordings' outputs
    in OUT. Returns a dict: recordings, aggregated, participants, not_aggregated."""
    return _attention4d.study_aggregate(os.fspath(study), os.fspath(out), bool(quiet))


class StudyResults:
    """What read_study() returns: the group outputs of a study's output folder.

    summary              study_summary.json as a dict
    recordings           one row per recording of the study: participant, recording, state,
                         tracking_success_rate, frames, gaze_samples, wall_time_s, … and the labels
    aoi_metrics          every finished recording's aoi_metrics.csv, one long table
    aoi_metrics_summary  per label group and AOI: participants, mean, SD and median of each metric
    fixations            every finished recording's fixations.csv
    gaze_hits_files      where each recording's gaze_hits.csv is, and its rows
    gaze_hits()          those files read and concatenated (can be large: one recording's
                         gaze_hits(participant, recording))
    """

    def __init__(self, out):
        self.out = os.fspath(out)
        path = os.path.join(self.out, "study_summary.json")
        if not os.path.isfile(path):
            raise _attention4d.Error(f"{path}: no such file (is it the output folder of a4d study?)")
        with open(path, encoding="utf-8") as file:
            self.summary = json.load(file)
        labels = {key: "string" for key in self.summary.get("label_keys", [])}
        ids = {"participant": "string", "recording": "string", **labels}
        self._ids = ids
        self.aoi_metrics = _read(os.path.join(self.out, "aoi_metrics.csv"), {**ids, **_aoi_metric_dtypes()})
        counts = {name: "Int64" for name in ("participants", "recordings", "participants_fixated", "object_id")}
        summary_path = os.path.join(self.out, "aoi_metrics_summary.csv")
        statistics = {name: "float64" for name in pd.read_csv(summary_path, nrows=0).columns if name.endswith(("_mean", "_sd", "_median"))}
        self.aoi_metrics_summary = _read(summary_path, {"group_by": "string", "group": "string", "object": "string", "aoi": "string",
                                                        **counts, **statistics})
        self.fixations = _read(os.path.join(self.out, "fixations.csv"), {**ids, **_fixation_dtypes()})
        self.gaze_hits_files = _read(os.path.join(self.out, "gaze_hits_files.csv"), {**ids, "file": "string", "rows": "Int64"})
        rows = []
        for entry in self.summary.get("recordings", []):
            row = {key: value for key, value in entry.items() if key not in ("labels", "gaze_rows_by_status", "warnings")}
            row.update({key: entry.get("labels", {}).get(key) for key in labels})
            row["warnings"] = len(entry.get("warnings", []))
            rows.append(row)
        self.recordings = pd.DataFrame(rows)

    def gaze_hits(self, participant=None, recording=None):
        """gaze_hits.csv of the finished recordings (or of one participant, or one recording) in
        one DataFrame, the participant, recording and label columns first."""
        tables = []
        for _, entry in self.gaze_hits_files.iterrows():
            if participant is not None and entry["participant"] != participant:
                continue
            if recording is not None and entry["recording"] != recording:
                continue
            table = _read(os.path.join(self.out, entry["file"]), _gaze_hit_dtypes())
            for position, column in enumerate(self._ids):
                table.insert(position, column, pd.Series([entry[column]] * len(table), dtype="string"))
            tables.append(table)
        if not tables:
            raise _attention4d.Error(f"{self.out}: no gaze_hits.csv for participant={participant!r}, recording={recording!r}")
        return pd.concat(tables, ignore_index=True)

    def __repr__(self):
        return (f"StudyResults({self.out!r}: {self.summary.get('recordings_aggregated', 0)} of "
                f"{self.summary.get('recordings_total', 0)} recordings aggregated)")


def read_study(out):
    """The group outputs of `a4d study`'s output folder `out` as a StudyResults (its tables as
    DataFrames; docs/study.md lists every column)."""
    return StudyResults(out)
