"""A study from Python: study_run() processes it as `a4d study run` does, read_study() gives its
group tables, and the group summary equals what pandas computes from the recordings' own tables."""

import json

import numpy as np
import pandas as pd
import pytest

import attention4d


@pytest.fixture(scope="module")
def study(static_walk, tmp_path_factory):
    """Two participants: P01 with the shared static walk and a second walk (seed 2), P02 with a
    third (seed 3); conditions A and B."""
    first, made = static_walk
    root = tmp_path_factory.mktemp("study")
    recordings = [("P01", "s1", first, made["initial_pose"])]
    for participant, name, seed in (("P01", "s2", 2), ("P02", "s1", 3)):
        folder = root / f"walk{seed}"
        recordings.append((participant, name, folder,
                           attention4d.synth(folder, scenario="static-walk", duration=2.0, size=(480, 270), seed=seed)["initial_pose"]))
    participants = {}
    for participant, name, folder, pose in recordings:
        entry = participants.setdefault(participant, {"id": participant, "labels": {"condition": "A" if participant == "P01" else "B"},
                                                      "recordings": []})
        entry["recordings"].append({"id": name, "folder": str(folder), "initial_pose": pose})
    path = root / "study.json"
    path.write_text(json.dumps({"map": str(first / "map.glb"), "options": {"no-overlay": True},
                                "participants": list(participants.values())}))
    return path, root / "out"


def test_study_run_and_read_study(study):
    path, out = study
    result = attention4d.study_run(path, out)
    assert [(j["participant"], j["recording"], j["state"]) for j in result["jobs"]] == \
        [("P01", "s1", "finished"), ("P01", "s2", "finished"), ("P02", "s1", "finished")]
    assert result["aggregated"] and result["failed"] == 0
    again = attention4d.study_run(path, out, only="P02/s1")
    assert [j["state"] for j in again["jobs"]] == ["unchanged"] and not again["aggregated"]

    results = attention4d.read_study(out)
    assert list(results.recordings["state"]) == ["finished"] * 3
    assert list(results.recordings["condition"]) == ["A", "A", "B"]
    assert list(results.aoi_metrics.columns[:3]) == ["participant", "recording", "condition"]
    assert results.aoi_metrics["total_fixation_duration_ms"].dtype == np.float64

    # The long table is the recordings' own, the ids in front.
    for (participant, recording), rows in results.aoi_metrics.groupby(["participant", "recording"], sort=False):
        own = attention4d.read_aoi_metrics(out / "recordings" / participant / recording)
        pd.testing.assert_frame_equal(rows.drop(columns=["participant", "recording", "condition"]).reset_index(drop=True), own)

    # The summary, from the recordings' tables with pandas: per participant the mean over their
    # recordings (a missing AOI row counting 0), then across participants.
    long = results.aoi_metrics
    everyone = long[["object", "aoi"]].drop_duplicates()
    runs = long[["participant", "recording", "condition"]].drop_duplicates()
    full = runs.merge(everyone, how="cross").merge(long, how="left", on=["participant", "recording", "condition", "object", "aoi"])
    full["total_fixation_duration_ms"] = full["total_fixation_duration_ms"].fillna(0)
    full["fixation_count"] = full["fixation_count"].fillna(0).astype(float)
    per_participant = full.groupby(["condition", "participant", "object", "aoi"], as_index=False)[
        ["total_fixation_duration_ms", "fixation_count"]].mean()
    summary = results.aoi_metrics_summary
    for group_by, group, rows in [("all", None, per_participant)] + [("condition", c, per_participant[per_participant["condition"] == c])
                                                                      for c in ("A", "B")]:
        expected = rows.groupby(["object", "aoi"]).agg(n=("participant", "nunique"), dwell_mean=("total_fixation_duration_ms", "mean"),
                                                       dwell_sd=("total_fixation_duration_ms", "std"),
                                                       dwell_median=("total_fixation_duration_ms", "median"),
                                                       count_mean=("fixation_count", "mean"))
        got = summary[(summary["group_by"] == group_by) & (summary["group"].isna() if group is None else summary["group"] == group)]
        got = got.set_index(["object", "aoi"]).sort_index()
        expected = expected.sort_index()
        assert list(got.index) == list(expected.index)
        assert (got["participants"].to_numpy() == expected["n"].to_numpy()).all()
        np.testing.assert_allclose(got["total_fixation_duration_ms_mean"], expected["dwell_mean"], rtol=1e-8)
        np.testing.assert_allclose(got["total_fixation_duration_ms_sd"], expected["dwell_sd"], rtol=1e-8)  # both NaN with one participant
        np.testing.assert_allclose(got["total_fixation_duration_ms_median"], expected["dwell_median"], rtol=1e-8)
        np.testing.assert_allclose(got["fixation_count_mean"], expected["count_mean"], rtol=1e-8)
    assert set(summary.loc[summary["group_by"] == "all", "participants"]) == {2}

    hits = results.gaze_hits()
    assert len(hits) == results.gaze_hits_files["rows"].sum() == results.recordings["gaze_samples"].sum()
    assert list(hits.columns[:3]) == ["participant", "recording", "condition"]
    assert len(results.gaze_hits("P01")) == results.gaze_hits_files.loc[results.gaze_hits_files["participant"] == "P01", "rows"].sum()
    with pytest.raises(attention4d.Error, match="no gaze_hits.csv"):
        results.gaze_hits("P09")


def test_a_bad_study_file_raises_naming_the_key(tmp_path):
    path = tmp_path / "study.json"
    path.write_text(json.dumps({"map": "demo", "participants": [{"id": "P01", "recordings": [{"folder": "missing"}]}]}))
    with pytest.raises(attention4d.Error, match=r'participants\[0\] \("P01"\): recordings\[0\] \("missing"\): recording folder .* does not exist'):
        attention4d.study_run(path, tmp_path / "out")
    with pytest.raises(attention4d.Error, match="no such file"):
        attention4d.read_study(tmp_path)
