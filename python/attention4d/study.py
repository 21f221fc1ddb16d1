"""A study (a4d study, docs/study.md) from Python: run it, and read its group outputs as pandas
DataFrames with a participant and a recording column (and one per label of the study file)."""

import json
import os

import pandas as pd

from . import _attention4d
from .tables import _aoi_metric_dtypes, _fixation_dtypes, _gaze_hit_dtypes, _read, read_trajectory


def study_run(study, out, only=None, force=False, aggregate=True, quiet=True):
    """Runs `a4d study run STUDY --out OUT` in-process: every recording (or `only`:
    "PARTICIPANT" or "PARTICIPANT/RECORDING") through a4d process, a recording finished before
    with the same inputs and settings not done again, one stopped part-way resumed; then, unless
    `only` is given or `aggregate` is False, the group outputs. Returns a dict: jobs (one per
    recording: participant, recording, state — finished, unchanged, failed, interrupted, not_run —
    error, resumed), failed, interrupted, aggregated. A failing recording does not raise: its
    state says so. joint_recordings: one per joint recording of the study file (id, state —
    finished, unchanged, failed, interrupted — error), each wearer's gaze mapped with the others in
    the world (read_joint). Ctrl-C ends the recording being processed as interrupted (resumable) and raises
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
    joint_recordings     {id: JointResults} of the joint recordings in OUT/joint/ (read_joint)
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
        joint = os.path.join(self.out, "joint")
        self.joint_recordings = {name: JointResults(os.path.join(joint, name)) for name in sorted(os.listdir(joint))
                                 if os.path.isfile(os.path.join(joint, name, "joint_summary.json"))} if os.path.isdir(joint) else {}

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


class JointResults:
    """What read_joint() returns: a joint recording's outputs (OUT/joint/ID of a4d study).

    summary          joint_summary.json as a dict (the wearers, their clocks, the settings)
    wearers          one row per wearer: name, recording, offset_s (joint clock = theirs + it), clock
                     (how it was found), tracked_frames
    social_metrics   per ordered pair (looker, looked_at): face looks, mutual gaze, joint attention
    social_episodes  every mutual gaze and joint attention episode: kind, first, second, leader,
                     object, aoi, start_s, end_s (joint clock), duration_ms, lag_ms
    gaze_hits(name)  that wearer's gaze_hits.csv with the others in the world, a joint_time_s
                     column beside its own time_s
    trajectory(name) that wearer's tracked head path, its time on the joint clock
    """

    def __init__(self, folder):
        self.folder = os.fspath(folder)
        path = os.path.join(self.folder, "joint_summary.json")
        if not os.path.isfile(path):
            raise _attention4d.Error(f"{path}: no such file (is it a joint recording's folder, OUT/joint/ID of a4d study?)")
        with open(path, encoding="utf-8") as file:
            self.summary = json.load(file)
        if self.summary.get("state") != "finished":
            raise _attention4d.Error(f"{path}: the joint recording is {self.summary.get('state')}: {self.summary.get('error', '')}")
        self.wearers = pd.DataFrame([{key: w.get(key) for key in ("name", "recording", "offset_s", "clock", "tracked_frames")}
                                     for w in self.summary["wearers"]])
        counts = {name: "Int64" for name in ("face_looks", "mutual_gaze_episodes", "mutual_gaze_initiated", "joint_attention_episodes",
                                             "joint_attention_led")}
        times = {name: "float64" for name in ("face_look_total_ms", "face_look_mean_ms", "time_to_first_face_look_ms", "mutual_gaze_total_ms",
                                              "joint_attention_total_ms")}
        self.social_metrics = _read(os.path.join(self.folder, "social_metrics.csv"),
                                    {"joint_recording": "string", "looker": "string", "looked_at": "string", **counts, **times})
        self.social_episodes = _read(os.path.join(self.folder, "social_episodes.csv"),
                                     {"joint_recording": "string", "kind": "string", "first": "string", "second": "string", "leader": "string",
                                      "object": "string", "aoi": "string", "start_s": "float64", "end_s": "float64", "duration_ms": "float64",
                                      "lag_ms": "float64"})

    def _offset(self, name):
        for w in self.summary["wearers"]:
            if w["name"] == name:
                return w["offset_s"]
        raise _attention4d.Error(f"{self.folder}: no wearer {name!r} (its wearers: {', '.join(w['name'] for w in self.summary['wearers'])})")

    def gaze_hits(self, name):
        offset = self._offset(name)
        table = _read(os.path.join(self.folder, name, "gaze_hits.csv"), _gaze_hit_dtypes())
        table.insert(1, "joint_time_s", table["time_s"] + offset)
        return table

    def trajectory(self, name):
        offset = self._offset(name)
        table = read_trajectory(os.path.join(self.folder, name, "trajectory.tum"))
        table["time_s"] = table["time_s"] + offset
        return table

    def __repr__(self):
        return f"JointResults({self.folder!r}: {len(self.summary['wearers'])} wearers, {len(self.social_episodes)} episodes)"


def read_joint(folder):
    """A joint recording's outputs (a4d study's OUT/joint/ID) as a JointResults: its social
    tables as DataFrames, each wearer's gaze and path on the joint clock (docs/study.md)."""
    return JointResults(folder)


def read_study(out):
    """The group outputs of `a4d study`'s output folder `out` as a StudyResults (its tables as
    DataFrames; docs/study.md lists every column)."""
    return StudyResults(out)
