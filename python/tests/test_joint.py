"""Two wearers in one world from Python: the two-wearers synth's study through study_run(), its
joint recording read back with read_joint() — every table's rows the files', each wearer's
gaze and path on the joint clock."""

import json

import numpy as np
import pandas as pd
import pytest

import attention4d


@pytest.fixture(scope="module")
def joint(tmp_path_factory):
    root = tmp_path_factory.mktemp("two_wearers")
    attention4d.synth(root / "synth", scenario="two-wearers", duration=13.0, size=(320, 180))
    result = attention4d.study_run(root / "synth" / "study.json", root / "out")
    return root, result


def test_study_run_maps_each_wearer_with_the_other_in_the_world(joint):
    root, result = joint
    assert [(j["participant"], j["state"]) for j in result["jobs"]] == [("A", "finished"), ("B", "finished")]
    assert [(j["id"], j["state"]) for j in result["joint_recordings"]] == [("pair", "finished")], result
    study = attention4d.read_study(root / "out")
    assert list(study.joint_recordings) == ["pair"]


def test_read_joint_gives_the_tables_on_the_joint_clock(joint):
    root, _ = joint
    folder = root / "out" / "joint" / "pair"
    j = attention4d.read_joint(folder)
    assert list(j.wearers["name"]) == ["A", "B"]
    offsets = dict(zip(j.wearers["name"], j.wearers["offset_s"]))
    truth = json.loads((root / "synth" / "truth" / "joint.json").read_text())
    assert abs(offsets["B"] - truth["offsets_s"]["B"]) <= 0.04  # within a frame
    assert list(j.social_metrics[["looker", "looked_at"]].itertuples(index=False, name=None)) == [("A", "B"), ("B", "A")]
    assert j.social_metrics["face_looks"].dtype == pd.Int64Dtype()
    assert j.social_metrics["face_look_total_ms"].dtype == np.float64
    assert set(j.social_episodes["kind"]) <= {"mutual_gaze", "joint_attention"}
    assert len(j.social_episodes) == json.loads((folder / "joint_summary.json").read_text())["episodes"]
    # Per ordered pair, the episodes table and the metrics agree.
    for _, row in j.social_metrics.iterrows():
        pair = j.social_episodes[((j.social_episodes["first"] == row["looker"]) & (j.social_episodes["second"] == row["looked_at"])) |
                                 ((j.social_episodes["first"] == row["looked_at"]) & (j.social_episodes["second"] == row["looker"]))]
        assert (pair["kind"] == "mutual_gaze").sum() == row["mutual_gaze_episodes"]
        assert (pair["kind"] == "joint_attention").sum() == row["joint_attention_episodes"]
    # Each wearer's gaze: the file's rows, the joint clock beside the wearer's own, the other named when hit.
    for name, other in (("A", "B"), ("B", "A")):
        hits = j.gaze_hits(name)
        own = pd.read_csv(folder / name / "gaze_hits.csv")
        assert len(hits) == len(own)
        np.testing.assert_allclose(hits["joint_time_s"] - hits["time_s"], offsets[name])
        assert "absent_wearers" in hits.columns and hits["absent_wearers"].dtype == pd.StringDtype()
        on_other = hits[hits["object"] == other]
        assert len(on_other) > 0 and set(on_other["category"]) == {"human"}
        assert set(on_other["aoi"]) <= {"face", "head_and_neck", "body"}
        path = j.trajectory(name)
        np.testing.assert_allclose(path["time_s"].iloc[0], attention4d.read_trajectory(folder / name / "trajectory.tum")["time_s"].iloc[0] + offsets[name])
    with pytest.raises(attention4d.Error, match="no wearer 'C'"):
        j.gaze_hits("C")
