"""import attention4d: every public function on real data (../shared/data) and on a small
synthetic recording, checked against the command line it shares its library with."""

import gzip
import json
import os
import signal

import numpy as np
import pandas as pd
import pytest

import attention4d
from conftest import a4d_json, data_path, run_a4d
from png_pixels import read_rgba_png


@pytest.mark.parametrize("name", ["tobii-g3-real", "pupil-cloud-export", "tobii-g2-real", "pupil-player-export", "pupil-neon-native"])
def test_inspect_says_what_the_command_line_says(name):
    folder = data_path(name)
    assert attention4d.inspect(folder) == a4d_json("inspect", "--json", folder)


def test_inspect_counts_the_real_tobii_recording():
    info = attention4d.inspect(data_path("tobii-g3-real"))
    assert info["format"] == "tobii_g3"
    assert info["gaze_samples"] == 6547  # one gaze line each in gazedata.gz (zcat | wc -l)
    # The folder has no recording.g3: the nominal camera, and a warning that says so.
    assert info["camera"]["calibrated"] is False and info["camera"]["width"] == 1920
    assert any("recording.g3 missing" in warning for warning in info["warnings"])


def test_render_is_a4d_renders_ids_pixel_for_pixel(tmp_path):
    pose, intrinsics, size = "0.6 1.6 0.6 0 0 0 1", "400 400 159.5 119.5", (320, 240)
    code, out = run_a4d("render", "--map", "demo", "--pose", pose, "--intrinsics", intrinsics, "--size", "320x240", "--out", str(tmp_path))
    assert code == 0, out
    images = attention4d.render("demo", [float(v) for v in pose.split()], [float(v) for v in intrinsics.split()], size)
    for name in ("texel", "object", "primitive"):
        assert images[name].dtype == np.uint32 and images[name].shape == (240, 320)
        drawn = read_rgba_png(str(tmp_path / f"{name}_id.png"))[:, :, :3]
        assert np.array_equal(attention4d.id_colours(images[name]), drawn), name
    assert np.array_equal(images["colour"], read_rgba_png(str(tmp_path / "colour.png")))
    assert images["category"].dtype == np.uint8 and (images["category"] == 1).all()  # the map everywhere
    assert images["depth"].dtype == np.float32 and np.isfinite(images["depth"]).all() and (images["depth"] > 0).all()
    # A pose as a 4x4 matrix is the same pose.
    matrix = np.eye(4)
    matrix[:3, 3] = [0.6, 1.6, 0.6]
    again = attention4d.Renderer("demo").render(matrix, [400, 400, 159.5, 119.5], size, colour=False)
    assert np.array_equal(again["texel"], images["texel"]) and "colour" not in again


def test_a_real_model_renders():
    model = data_path("models/CesiumMan.glb")
    # From 3 m in front of the figure (glTF: y up; it faces +z, so the camera looks down -z, and
    # the picture is upside down): its body fills the middle of the view, the corners are empty.
    images = attention4d.render(model, [0, 0.7, 3.0, 0, 1, 0, 0], [300, 300, 159.5, 119.5], (320, 240))
    middle = images["object"][100:140, 140:180]
    assert (middle == 0).mean() > 0.3, "the model in the middle of the view"
    assert (images["object"][:10, :10] == 0xFFFFFFFF).all(), "nothing in the corner"
    assert np.isinf(images["depth"][:10, :10]).all()


def test_a_run_round_trips_through_dataframes(static_walk, tmp_path):
    recording, made = static_walk
    reports = []
    summary = attention4d.process(recording, recording / "map.glb", tmp_path / "out", initial_pose=made["initial_pose"],
                                  progress=lambda stage, done, total: reports.append((stage, done, total)), no_overlay=True)
    assert summary.state == "finished" and summary.accounted
    assert summary.gaze_samples == made["gaze_samples"] == summary["gaze_rows"]
    assert summary.frames == made["frames"] and summary.tracked_frames == made["frames"]
    assert not (tmp_path / "out" / "overlay.mp4").exists()  # no_overlay=True: the flag went through
    page = (tmp_path / "out" / "report.html").read_bytes()
    assert attention4d.write_report(tmp_path / "out") == os.fspath(tmp_path / "out" / "report.html")
    assert (tmp_path / "out" / "report.html").read_bytes() == page  # the page process() wrote
    assert {stage for stage, _, _ in reports} >= {"frames", "gaze"}
    last_frames = [r for r in reports if r[0] == "frames"][-1]
    assert last_frames[1] == last_frames[2] == made["frames"]

    hits = attention4d.read_gaze_hits(tmp_path / "out")
    assert len(hits) == made["gaze_samples"]
    assert hits["time_s"].dtype == np.float64 and hits["object_id"].dtype == pd.UInt32Dtype()
    assert isinstance(hits["status"].dtype, pd.CategoricalDtype)
    assert hits["status"].value_counts().to_dict() == {**{s: 0 for s in attention4d._attention4d.gaze_statuses()},
                                                       **summary.gaze_rows_by_status}
    assert hits.loc[hits["status"] != "hit", "object_id"].isna().all()
    assert (hits.loc[hits["status"] == "hit", "object"] == "map").all()
    assert hits["object_pose_source"].isna().all()  # the map is no object with a pose

    fixations = attention4d.read_fixations(tmp_path / "out")
    assert len(fixations) == summary.fixations > 0
    assert fixations["fixation_id"].tolist() == list(range(1, len(fixations) + 1))
    metrics = attention4d.read_aoi_metrics(tmp_path / "out")
    assert "map" in set(metrics["object"])
    trajectory = attention4d.read_trajectory(tmp_path / "out" / "trajectory.tum")
    assert len(trajectory) == summary.tracked_frames
    assert list(trajectory.columns) == ["time_s", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]
    truth = attention4d.read_trajectory(recording / "truth" / "camera.tum")
    error = np.linalg.norm(trajectory[["tx", "ty", "tz"]].to_numpy() - truth[["tx", "ty", "tz"]].to_numpy()[:len(trajectory)], axis=1)
    assert error.max() < 0.02, error.max()

    evaluation = attention4d.evaluate(tmp_path / "out", recording)
    assert evaluation == a4d_json("eval", "--result", str(tmp_path / "out"), "--truth", str(recording), "--json")
    assert evaluation["hit_accuracy"] >= 0.99


def test_gaze_hits_say_how_the_hit_objects_pose_was_known(tmp_path):
    # The writer's header (gaze/gaze_hits_writer.hpp): a board hit while its tags were unseen, the
    # map (no object pose), a miss.
    header = ("time_s,gaze_x_px,gaze_y_px,status,pose_source,object_id,object,category,aoi,part,primitive,source_triangle,texel,"
              "world_x_m,world_y_m,world_z_m,model_x_m,model_y_m,model_z_m,distance_m,object_pose_source\n")
    rows = ["0.01,320,180,hit,tracked,2,board,object,,0,5,5,17,0.1,1.2,2,0.01,0.02,0,2.1,predicted\n",
            "0.02,320,181,hit,tracked,0,map,map,,0,3,3,99,1,1,4,1,1,4,4.2,\n",
            "0.03,320,182,miss,tracked,,,,,,,,,,,,,,,,\n"]
    (tmp_path / "gaze_hits.csv").write_text(header + "".join(rows))
    hits = attention4d.read_gaze_hits(tmp_path)
    assert isinstance(hits["object_pose_source"].dtype, pd.CategoricalDtype)
    assert set(hits["object_pose_source"].cat.categories) == set(attention4d._attention4d.object_pose_sources())
    assert {"measured", "interpolated", "predicted", "stream", "fixed"} <= set(attention4d._attention4d.object_pose_sources())
    assert hits["object_pose_source"].iloc[0] == "predicted"
    assert hits["object_pose_source"].iloc[1:].isna().all()
    assert hits["object_id"].iloc[0] == 2 and pd.isna(hits["object_id"].iloc[2])


def test_gaze_hits_with_your_own_poses_give_the_floor(static_walk):
    recording, _ = static_walk
    truth = pd.read_csv(recording / "truth" / "gaze.csv")
    poses = attention4d.read_trajectory(recording / "truth" / "camera_at_gaze.tum")
    assert len(poses) == len(truth)
    camera = attention4d.inspect(recording)["camera"]
    pixels = truth[["written_x_px", "written_y_px"]].to_numpy()
    hits = attention4d.gaze_hits(recording / "map.glb", poses[["tx", "ty", "tz", "qx", "qy", "qz", "qw"]].to_numpy(), pixels, camera)
    hit = truth["floor_status"] == "hit"
    assert (hits["status"][hit] == "hit").all()
    floor = truth.loc[hit, ["floor_x_m", "floor_y_m", "floor_z_m"]].to_numpy()
    ours = hits.loc[hit, ["world_x_m", "world_y_m", "world_z_m"]].to_numpy()
    assert np.abs(ours - floor).max() < 1e-3
    no_gaze = attention4d.gaze_hits(recording / "map.glb", poses[["tx", "ty", "tz", "qx", "qy", "qz", "qw"]].to_numpy()[:1],
                                    [[np.nan, np.nan]], camera)
    assert no_gaze["status"][0] == "invalid_gaze" and pd.isna(no_gaze["object_id"][0])


def test_ctrl_c_ends_a_run_with_its_outputs(static_walk, tmp_path):
    recording, made = static_walk

    def interrupt(stage, done, total):
        os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C in a notebook

    with pytest.raises(KeyboardInterrupt):
        attention4d.process(recording, recording / "map.glb", tmp_path / "out", initial_pose=made["initial_pose"], progress=interrupt)
    summary = json.load(open(tmp_path / "out" / "summary.json"))
    assert summary["state"] == "interrupted" and summary["accounted"]


def test_bad_input_raises_with_the_librarys_message(tmp_path):
    with pytest.raises(attention4d.Error, match="not a folder"):
        attention4d.inspect(tmp_path / "missing")
    (tmp_path / "tobii").mkdir()
    (tmp_path / "tobii" / "recording.g3").write_text('{"scenecamera": {"camera-calibration": {"focal-length": [1, 1]}}}')
    with pytest.raises(attention4d.Error, match=r"recording\.g3: scenecamera\.camera-calibration: \"principal-point\" is missing"):
        attention4d.inspect(tmp_path / "tobii")
    # A damaged gaze stream: the file and the line.
    (tmp_path / "tobii" / "recording.g3").unlink()
    with gzip.open(tmp_path / "tobii" / "gazedata.gz", "wt") as gaze:
        gaze.write('{"type":"gaze","timestamp":0.01,"data":{"gaze2d":[0.5,0.5]}}\n{"type":"gaze","timestamp":\n')
    with pytest.raises(attention4d.Error, match=r"gazedata\.gz:2"):
        attention4d.inspect(tmp_path / "tobii")
    with pytest.raises(attention4d.Error, match="no_such_option|no-such-option"):
        attention4d.process(tmp_path, "demo", tmp_path / "out", no_such_option=1)
    with pytest.raises(attention4d.Error, match="unit"):
        attention4d.render("demo", [0, 0, 0, 0, 0, 0, 2], [100, 100, 49.5, 49.5], (100, 100))
    with pytest.raises(attention4d.Error, match="4x4"):
        attention4d.render("demo", [0, 0, 0], [100, 100, 49.5, 49.5], (100, 100))
    with pytest.raises(attention4d.Error, match="tum"):
        attention4d.read_trajectory(tmp_path / "missing.tum")


def test_real_trajectories_read():
    trajectory = attention4d.read_trajectory(data_path("euroc-v1-01-imu/groundtruth_200hz.tum"))
    assert len(trajectory) == 28712  # the C++ reader's count of the same file (TumTrajectory.RealTrajectoriesRead)
    assert trajectory["time_s"].is_monotonic_increasing
