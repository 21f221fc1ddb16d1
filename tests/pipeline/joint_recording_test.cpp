// The pieces of a joint recording (docs/study.md#joint-recordings) on inputs made here: a wearer's
// body from their scene camera, the social episodes by their definitions, the clocks met by an
// event, the study file's checks, and options given in files.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/objects/wearer_body.hpp"
#include "attention4d/pipeline/joint_clocks.hpp"
#include "attention4d/pipeline/process_arguments.hpp"
#include "attention4d/pipeline/social_metrics.hpp"
#include "attention4d/pipeline/study_file.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

using std::numbers::pi;

// The figure posed for a camera: its face just in front of the camera's axis, facing along it, its
// body upright below, for headings all round and the head pitched and rolled.
TEST(WearerBody, TheFaceIsAtTheCameraAndTheBodyHangsUprightBelow) {
    const SceneData figure = make_walking_figure();
    const Part* face = nullptr;
    for (const Part& part : figure.parts)
        if (figure.nodes[static_cast<std::size_t>(part.node)].name == "face") face = &part;
    ASSERT_NE(face, nullptr);
    const Eigen::Vector3d up(0, 1, 0);
    for (const double yaw : {0.0, 1.0, 2.5, -2.0}) {
        for (const double pitch : {-0.5, 0.0, 0.4}) {
            for (const double roll : {0.0, 0.2}) {
                const Eigen::Vector3d eye(1.0 + yaw, 1.58, 2.0);
                const Eigen::Vector3d forward(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
                Pose camera = look_at(eye, eye + forward, Eigen::Vector3d(0, -1, 0));
                camera.linear() = camera.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
                const JointSample body = wearer_body(0, camera, figure, WearerFigure{}, up);
                std::vector<Eigen::Matrix4d> locals = rest_locals(figure);
                const int head = 4;
                ASSERT_EQ(figure.nodes[head].name, "head");
                Eigen::Matrix4d local = locals[head];
                local.topLeftCorner<3, 3>() = body.rotations.at("head").toRotationMatrix();
                locals[head] = local;
                const auto posed = pose_model(figure, locals);
                Eigen::Vector3d centre = Eigen::Vector3d::Zero();
                for (std::uint32_t v = 0; v < face->vertex_count; ++v)
                    centre += (body.root * posed->positions[static_cast<std::size_t>(face->vertex_offset) + v].cast<double>()) / face->vertex_count;
                const Eigen::Vector3d in_camera = camera.inverse() * centre;
                // The face's centre: 1 cm below the eyes (camera y points down), 2.25 cm behind the camera.
                EXPECT_NEAR(in_camera.x(), 0.0, 1e-4) << yaw << " " << pitch << " " << roll;
                EXPECT_NEAR(in_camera.y(), 0.01, 1e-4);
                EXPECT_NEAR(in_camera.z(), -0.0225, 1e-3);
                EXPECT_NEAR(body.root.linear().col(1).dot(up), 1.0, 1e-9) << "the body stands upright";
                const Eigen::Vector3d heading = body.root.linear().col(2);
                EXPECT_GT(heading.dot(Eigen::Vector3d(forward.x(), 0, forward.z()).normalized()), 1 - 1e-9) << "and faces where the head does";
                // The feet as far below the neck as in the rest pose: the body hangs from it.
                double lowest = 1e9;
                for (const Eigen::Vector3f& p : posed->positions) lowest = std::min(lowest, (body.root * p.cast<double>()).y());
                const Eigen::Vector3d neck = body.root * Eigen::Vector3d(0, 1.55, 0);
                EXPECT_NEAR(neck.y() - lowest, 1.55, 0.01);
            }
        }
    }
    const std::string message = test::error_message([&] { wearer_body(0, Pose::Identity(), figure, WearerFigure{"Head", {}}, up); });
    EXPECT_NE(message.find("no joint named 'Head'"), std::string::npos) << message;
}

// A head alone (a model without a skin) is carried rigidly: its eyes at the camera, its +z along
// the camera's axis, its +y the camera's up.
TEST(WearerBody, AHeadAloneIsCarriedByTheCamera) {
    const Eigen::Vector3d eye(0.5, 1.7, -1.0);
    const Pose camera = look_at(eye, eye + Eigen::Vector3d(1, -0.3, 0.5), Eigen::Vector3d(0, -1, 0));
    WearerFigure figure;
    figure.eyes = Eigen::Vector3d(0, 0.1, 0.09);
    const Eigen::Isometry3d head = wearer_head_pose(camera, figure);
    EXPECT_LT((head * figure.eyes - eye).norm(), 1e-12);
    EXPECT_NEAR((head.linear() * Eigen::Vector3d::UnitZ()).dot(camera.linear().col(2)), 1.0, 1e-12);
    EXPECT_NEAR((head.linear() * Eigen::Vector3d::UnitY()).dot(-camera.linear().col(1)), 1.0, 1e-12);
}

// Samples at 100 Hz on a target over [from, to), nothing in between.
void look(WearerGaze& wearer, double from, double to, const std::string& object, const std::string& aoi) {
    for (double t = from; t < to - 1e-9; t += 0.01) wearer.samples.push_back({t, true, object, aoi});
}
void sort_samples(WearerGaze& wearer) {
    std::sort(wearer.samples.begin(), wearer.samples.end(), [](const WearerSample& a, const WearerSample& b) { return a.time < b.time; });
}

TEST(SocialMetrics, EpisodesFollowTheirDefinitions) {
    WearerGaze a{"A", {}}, b{"B", {}};
    look(a, 0.0, 1.0, "map", "wall");
    look(b, 0.0, 1.0, "map", "");
    // A looks at B's face 1.0–3.0 s but blinks 2.0–2.15 (bridged); B looks back 1.5–2.5 s.
    look(a, 1.0, 2.0, "B", "face");
    for (double t = 2.0; t < 2.15; t += 0.01) a.samples.push_back({t, false, "", ""});
    look(a, 2.15, 3.0, "B", "face");
    look(b, 1.0, 1.5, "map", "wall");
    look(b, 1.5, 2.5, "A", "face");
    look(b, 2.5, 4.0, "A", "body");
    // B to the poster at 4.0, A follows at 4.6: joint attention led by B, from 4.6 to 6.0.
    look(a, 3.0, 4.6, "map", "table");
    look(b, 4.0, 6.0, "map", "poster");
    look(a, 4.6, 6.5, "map", "poster");
    // The table 1.5 s apart (beyond the lag), and a wall without an AOI at once: neither is joint attention.
    look(a, 6.5, 8.0, "map", "table");
    look(b, 6.0, 8.0, "map", "");
    look(b, 8.0, 9.0, "map", "table");
    look(a, 8.0, 8.9, "map", "");
    // A glance too short to be a look (50 ms) at B's face; then both on a wall with an AOI at once.
    look(a, 8.9, 8.95, "B", "face");
    look(a, 8.95, 9.0, "map", "");
    look(a, 9.0, 10.0, "map", "wall");
    look(b, 9.0, 10.0, "map", "wall");
    sort_samples(a);
    sort_samples(b);
    const SocialMetrics m = social_metrics({a, b}, SocialSettings{});
    std::vector<SocialEpisode> mutual, joint;
    for (const SocialEpisode& e : m.episodes) (e.kind == "mutual_gaze" ? mutual : joint).push_back(e);
    ASSERT_EQ(mutual.size(), 1u);
    EXPECT_NEAR(mutual[0].start_s, 1.5, 1e-9);
    EXPECT_NEAR(mutual[0].end_s, 2.5, 1e-9);
    EXPECT_EQ(mutual[0].leader, "A") << "A's look began first";
    ASSERT_EQ(joint.size(), 2u) << "the poster; and the wall with an AOI, looked at together from 9.0 s";
    EXPECT_EQ(joint[0].aoi, "poster");
    EXPECT_EQ(joint[0].leader, "B");
    EXPECT_NEAR(joint[0].start_s, 4.6, 1e-9);
    EXPECT_NEAR(joint[0].end_s, 6.0, 1e-9);
    EXPECT_NEAR(joint[0].lag_s, 0.6, 1e-9);
    EXPECT_EQ(joint[1].aoi, "wall");
    EXPECT_EQ(joint[1].leader, "") << "arrived together";
    ASSERT_EQ(m.pairs.size(), 2u);
    const PairMetrics& ab = m.pairs[0];
    EXPECT_EQ(ab.looker, "A");
    EXPECT_EQ(ab.face_looks, 1u) << "the blink bridged, the 50 ms glance dropped";
    EXPECT_NEAR(ab.face_look_total_s, 2.0, 1e-9);
    EXPECT_NEAR(ab.time_to_first_face_look_s, 1.0, 1e-9);
    EXPECT_EQ(ab.mutual_gaze_initiated, 1u);
    EXPECT_EQ(ab.joint_attention_led, 0u);
    EXPECT_EQ(m.pairs[1].joint_attention_led, 1u);
    EXPECT_NEAR(m.pairs[1].face_look_total_s, 1.0, 1e-9);

    const std::string folder = test::temporary_folder("social_metrics");
    write_social_metrics(m, "pair", folder);
    const std::vector<SocialEpisode> back = read_social_episodes(folder + "/social_episodes.csv");
    ASSERT_EQ(back.size(), m.episodes.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
        EXPECT_EQ(back[i].kind, m.episodes[i].kind);
        EXPECT_EQ(back[i].leader, m.episodes[i].leader);
        EXPECT_NEAR(back[i].start_s, m.episodes[i].start_s, 1e-9);
        EXPECT_NEAR(back[i].lag_s, m.episodes[i].lag_s, 1e-9);
    }
}

// A run folder with the tables joint_clocks reads: tracking.csv at 25 fps, events.csv.
std::string run_folder(const std::string& name, const std::string& events) {
    const std::string folder = test::temporary_folder(name);
    std::string tracking = "frame,time_s,status,recovered,new_key_frame,final_nid,overlap,iterations,evaluations,tx,ty,tz,qx,qy,qz,qw,key_frame_due,"
                           "key_tx,key_ty,key_tz,key_qx,key_qy,key_qz,key_qw\n";
    for (int f = 0; f < 10; ++f) tracking += std::to_string(f) + "," + std::to_string(0.04 * f) + ",tracked,0,0,0.5,1,3,10,0,1.6,0,0,0,0,1,0,,,,,,,\n";
    test::write_text_file(folder + "/tracking.csv", tracking);
    test::write_text_file(folder + "/events.csv", "time_s,type,name,value,detail\n" + events);
    return folder;
}

TEST(JointClocks, AnEventMeetsTheClocksAndAGivenOffsetIsCheckedAgainstIt) {
    const std::string a = run_folder("clock_a", "0.5,syncport,out,1,\n1.2,event,clap,,\n"), b = run_folder("clock_b", "0.9,event,clap,,\n");
    JointRecording joint;
    joint.id = "pair";
    joint.sync_event = "clap";
    joint.wearers.resize(2);
    joint.wearers[0].name = "A";
    joint.wearers[1].name = "B";
    const std::vector<WearerTrajectory> tracks{read_wearer_trajectory(a + "/tracking.csv"), read_wearer_trajectory(b + "/tracking.csv")};
    EXPECT_NEAR(tracks[0].frame_period_s, 0.04, 1e-9);
    EXPECT_EQ(tracks[0].tracked.size(), 10u);
    std::vector<WearerClock> clocks = joint_clocks(joint, {a, b}, tracks);
    EXPECT_NEAR(clocks[1].offset_s, 0.3, 1e-9) << "B's clap at 0.9 s is A's at 1.2 s";
    EXPECT_EQ(clocks[1].source, "event");
    joint.wearers[1].offset_s = 0.33;  // within a frame (40 ms)
    clocks = joint_clocks(joint, {a, b}, tracks);
    EXPECT_EQ(clocks[1].source, "event and offset_s");
    EXPECT_NEAR(clocks[1].offset_s, 0.3, 1e-9);
    joint.wearers[1].offset_s = 0.36;
    std::string message = test::error_message([&] { joint_clocks(joint, {a, b}, tracks); });
    EXPECT_NE(message.find("disagree by 0.0600 s, more than a frame"), std::string::npos) << message;
    joint.sync_event = "start";
    message = test::error_message([&] { joint_clocks(joint, {a, b}, tracks); });
    EXPECT_NE(message.find("has no event named \"start\""), std::string::npos) << message;
    EXPECT_NE(message.find("wearer \"A\""), std::string::npos) << message;
    joint.sync_event.clear();
    clocks = joint_clocks(joint, {a, b}, tracks);
    EXPECT_NEAR(clocks[1].offset_s, 0.36, 1e-12);
    EXPECT_EQ(clocks[1].source, "offset_s");
}

TEST(StudyFile, AJointRecordingNamesItsWearersAndHowTheirClocksMeet) {
    const std::string folder = test::temporary_folder("joint_study_file");
    for (const char* name : {"rec_a", "rec_b"}) std::filesystem::create_directories(folder + "/" + name);
    test::write_text_file(folder + "/map.glb", "");
    const auto study_with = [&](const nlohmann::json& joint) {
        nlohmann::json study = {{"map", "map.glb"},
                                {"participants", {{{"id", "P1"}, {"recordings", {{{"id", "r"}, {"folder", "rec_a"}}}}},
                                                  {{"id", "P2"}, {"recordings", {{{"id", "r"}, {"folder", "rec_b"}}}}}}},
                                {"joint_recordings", {joint}}};
        test::write_text_file(folder + "/study.json", study.dump());
        return folder + "/study.json";
    };
    const Study study = read_study_file(
        study_with({{"id", "pair"}, {"sync_event", "clap"}, {"wearers", {{{"recording", "P1/r"}}, {{"recording", "P2/r"}, {"name", "learner"}, {"offset_s", 0.1}}}}}),
        false);
    ASSERT_EQ(study.joint_recordings.size(), 1u);
    const JointRecording& joint = study.joint_recordings[0];
    EXPECT_EQ(joint.wearers[0].name, "P1");
    EXPECT_EQ(joint.wearers[1].name, "learner");
    EXPECT_EQ(study.recordings[joint.wearers[1].recording].participant, "P2");
    EXPECT_DOUBLE_EQ(*joint.wearers[1].offset_s, 0.1);
    EXPECT_DOUBLE_EQ(joint.joint_attention_lag_s, 1.0);
    const auto error = [&](const nlohmann::json& j) { return test::error_message([&] { read_study_file(study_with(j), false); }); };
    std::string message = error({{"id", "pair"}, {"wearers", {{{"recording", "P1/r"}}, {{"recording", "P2/x"}}}}});
    EXPECT_NE(message.find("joint_recordings[0] (\"pair\"): wearers[1]: no recording \"P2/x\""), std::string::npos) << message;
    message = error({{"id", "pair"}, {"wearers", {{{"recording", "P1/r"}}, {{"recording", "P2/r"}}}}});
    EXPECT_NE(message.find("without \"sync_event\", every wearer after the first needs \"offset_s\""), std::string::npos) << message;
    message = error({{"id", "pair"}, {"sync_event", "clap"}, {"wearers", {{{"recording", "P1/r"}}}}});
    EXPECT_NE(message.find("\"wearers\" must be an array of two or more"), std::string::npos) << message;
    message = error({{"id", "pair"}, {"sync_event", "clap"}, {"wearers", {{{"recording", "P1/r"}}, {{"recording", "P1/r"}}}}});
    EXPECT_NE(message.find("is already a wearer"), std::string::npos) << message;
    message = error({{"id", "pair"}, {"sync_event", "clap"}, {"wearers", {{{"recording", "P1/r"}, {"model", "nobody.glb"}}, {{"recording", "P2/r"}}}}});
    EXPECT_NE(message.find("\"model\": " + folder + "/nobody.glb does not exist"), std::string::npos) << message;
}

// A flag set true in a study's or config file's options means what it means on the command line.
TEST(ProcessOptionsFromFiles, AFlagSetTrueDoesWhatTheFlagDoes) {
    const nlohmann::json run = {{"recording", "rec"}, {"map", "demo"}, {"out", "out"}};
    nlohmann::json flags = run;
    flags.update({{"no-imu", true}, {"no-overlay", true}, {"tracking-width", 400}});
    const ProcessOptions o = parse_process_options(flags, "test");
    EXPECT_FALSE(o.use_imu);
    EXPECT_FALSE(o.overlay);
    EXPECT_EQ(o.tracking_width, 400u);
    flags = run;
    flags["no-imu"] = false;
    const ProcessOptions kept = parse_process_options(flags, "test");
    EXPECT_TRUE(kept.use_imu);
    EXPECT_TRUE(kept.overlay);
}

}  // namespace
}  // namespace a4d
